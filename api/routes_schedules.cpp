// /v1/schedules: GPS receiver duty-cycle schedules and their life cycle
//   draft -> approved -> uploaded -> superseded
// (operator role for every step; who and when stored on the schedule, each
// call audited; an illegal step is 409).
//
//   POST /v1/schedules                 {satellite, targets, horizon {start, end}, buffer_s, ttff_s,
//                                      mask_deg, source od|sgp4|thesis, run, min_off_gap_s} -> 201 draft
//   GET  /v1/schedules                 paged; ?satellite=
//   GET  /v1/schedules/{id}            windows, reasons and the provenance chain (runs and files)
//   GET  /v1/schedules/{id}/diff       against the satellite's last approved schedule
//   POST /v1/schedules/{id}/approve | /uploaded | /supersede
//   GET  /v1/schedules/{id}/commands   ?format=json|csv (receiver + attitude commands: the uplink package)
//   GET  /v1/schedules/{id}/attitude   the imaging plan's attitude profile, CCSDS AEM 1.0
// An `imaging` block (issue 16) adds the imaging plan, the stations'
// contacts and the upload deadline; approval refuses (422) a schedule that
// no contact can upload before its first command.

#include <cstdio>

#include "api/json_io.h"
#include "api/planning_service.h"
#include "api/resolve_service.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/ground_station_store.h"
#include "storage/schedule_store.h"

namespace ogns::api {

namespace {

const Json kScheduleSchema = {
    {"type", "object"},
    {"required", Json::array({"satellite", "targets", "horizon"})},
    {"additionalProperties", false},
    {"properties",
     {{"satellite", {{"description", "satellite id (integer), name or NORAD id"}}},
      {"targets", {{"type", "array"}, {"description", "target names or ids"}}},
      {"horizon",
       {{"type", "object"},
        {"required", Json::array({"start", "end"})},
        {"properties", {{"start", {{"type", "string"}, {"format", "date-time"}}}, {"end", {{"type", "string"}, {"format", "date-time"}}}}}}},
      {"buffer_s", {{"type", "number"}, {"minimum", 0}, {"maximum", 3600}}},
      {"ttff_s", {{"type", "number"}, {"minimum", 0}, {"maximum", 3600}}},
      {"min_off_gap_s", {{"type", "number"}, {"minimum", 0}, {"maximum", 86400}}},
      {"mask_deg", {{"type", "number"}, {"minimum", 0}, {"maximum", 90}}},
      {"source", {{"type", "string"}, {"enum", Json::array({"od", "sgp4", "thesis"})}}},
      {"run", {{"type", "integer"}, {"minimum", 1}}},
      {"imaging",
       {{"type", "object"},
        {"description", "imaging plan (issue 16): target-pointing attitudes, slews, contacts and the upload deadline"},
        {"required", Json::array({"stations", "inertia_kgm2", "wheel_momentum_nms", "wheel_torque_nm"})},
        {"properties",
         {{"stations", {{"type", "array"}, {"description", "ground station names or ids (uplink)"}}},
          {"inertia_kgm2", {{"type", "array"}, {"description", "[Ixx, Iyy, Izz] or a 3x3 array [kg m^2], positive definite"}}},
          {"wheel_momentum_nms", {{"type", "number"}, {"minimum", 0}}},
          {"wheel_torque_nm", {{"type", "number"}, {"minimum", 0}}},
          {"max_rate_deg_s", {{"type", "number"}, {"minimum", 0}}},
          {"max_accel_deg_s2", {{"type", "number"}, {"minimum", 0}}},
          {"boresight", {{"type", "array"}, {"description", "body axis, default [0, 0, 1]"}}},
          {"secondary_axis", {{"type", "array"}, {"description", "body axis, default [1, 0, 0]"}}},
          {"secondary", {{"type", "string"}, {"enum", Json::array({"velocity", "sun"})}}},
          {"max_off_nadir_deg", {{"type", "number"}, {"minimum", 0.1}, {"maximum", 89.9}}},
          {"image_duration_s", {{"type", "number"}, {"minimum", 0}}},
          {"min_image_s", {{"type", "number"}, {"minimum", 0}}},
          {"settle_s", {{"type", "number"}, {"minimum", 0}}},
          {"uplink_margin_s", {{"type", "number"}, {"minimum", 0}}},
          {"min_contact_s", {{"type", "number"}, {"minimum", 0}}},
          {"uplink_lookback_h", {{"type", "number"}, {"minimum", 0}, {"maximum", 72}}},
          {"aem_step_s", {{"type", "number"}, {"minimum", 1}}},
          {"flythrough",
           {{"type", "boolean"},
            {"description", "fly the plan through the reaction-wheel dynamics and report per flyby the share of the image "
                            "window with the boresight within 0.5 deg (default false; ~10 ms CPU per imageable flyby)"}}}}}}}}}};

std::string who(const Request& req) { return req.principal ? req.principal->name : "api"; }

}  // namespace

void addScheduleRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/schedules", "Plan a receiver duty-cycle schedule (operator): stored as a draft"};
  create.min_role = storage::Role::kOperator;
  create.mutating = true;
  create.tag = "schedules";
  create.request_schema = kScheduleSchema;
  create.success_status = 201;
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json body = parseJsonObject(req);
    return ctx.db->with([&](storage::Database& db) {
      const ScheduleRequest sr = parseScheduleRequest(db, body, who(req));
      const storage::ScheduleRecord s = createSchedule(db, sr);
      Response resp = jsonResponse(scheduleDetail(db, s.id), 201);
      resp.headers.emplace_back("Location", "/v1/schedules/" + std::to_string(s.id));
      return resp;
    });
  });

  RouteInfo list{"GET", "/v1/schedules", "List schedules, optionally of one satellite"};
  list.cacheable = true;
  list.tag = "schedules";
  list.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"},
                {"satellite", "satellite id, name or NORAD id"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    auto p = ctx.db->read([&](storage::Database& db) {
      std::optional<std::int64_t> sat;
      if (const std::string* s = req.param("satellite")) sat = resolveSatelliteText(db, *s, "satellite").id;
      return storage::ScheduleStore(db).list({pp.after_id, pp.limit}, sat);
    });
    Json items = Json::array();
    for (const auto& s : p.items) items.push_back(toJson(s));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/schedules/{id}", "Show a schedule: windows, reasons, status history and provenance"};
  show.cacheable = true;
  show.tag = "schedules";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return ctx.db->read([&](storage::Database& db) { return jsonResponse(scheduleDetail(db, id)); });
  });

  RouteInfo diff{"GET", "/v1/schedules/{id}/diff", "Windows added, removed and moved against the last approved schedule"};
  diff.cacheable = true;
  diff.tag = "schedules";
  r.add(diff, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return ctx.db->read([&](storage::Database& db) { return jsonResponse(scheduleDiff(db, id)); });
  });

  struct Step {
    const char* path;
    const char* summary;
    storage::ScheduleRecord (*apply)(storage::ScheduleStore&, std::int64_t, const std::string&);
    bool needs_uplink;  // approval: an imaging schedule must be uploadable in time
  };
  static const Step kSteps[] = {
      {"/v1/schedules/{id}/approve", "Approve a draft schedule (operator): draft -> approved",
       [](storage::ScheduleStore& s, std::int64_t id, const std::string& w) { return s.approve(id, w); }, true},
      {"/v1/schedules/{id}/uploaded", "Mark an approved schedule as uploaded (operator); overlapping uploaded ones are superseded",
       [](storage::ScheduleStore& s, std::int64_t id, const std::string& w) { return s.markUploaded(id, w); }, false},
      {"/v1/schedules/{id}/supersede", "Mark an uploaded schedule as superseded (operator)",
       [](storage::ScheduleStore& s, std::int64_t id, const std::string& w) { return s.supersede(id, w); }, false},
  };
  for (const Step& step : kSteps) {
    RouteInfo info{"POST", step.path, step.summary};
    info.min_role = storage::Role::kOperator;
    info.mutating = true;
    info.tag = "schedules";
    auto apply = step.apply;
    const bool needs_uplink = step.needs_uplink;
    r.add(info, [&ctx, apply, needs_uplink](const Request& req, const PathParams& pp) {
      const std::int64_t id = pathId(pp.at("id"), "id");
      return ctx.db->with([&](storage::Database& db) {
        storage::ScheduleStore store(db);
        if (needs_uplink && store.get(id)) requireUplinkInTime(db, id);
        return jsonResponse(toJson(apply(store, id, who(req))));
      });
    });
  }

  RouteInfo commands{"GET", "/v1/schedules/{id}/commands", "The schedule's time-tagged receiver commands: JSON or CSV"};
  commands.cacheable = true;
  commands.tag = "schedules";
  commands.query = {{"format", "json (default) | csv"}};
  r.add(commands, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const std::string format = req.param("format") ? *req.param("format") : "json";
    if (format != "json" && format != "csv") {
      throw Error(ErrorCode::kInvalidArgument, "unknown format", {.field = "format", .expected = "json | csv", .got = format});
    }
    return ctx.db->read([&](storage::Database& db) {
      storage::ScheduleStore store(db);
      const auto s = store.get(id);
      if (!s) throw Error(ErrorCode::kNotFound, "no schedule with this id", {.field = "id", .got = pp.at("id")});
      const std::vector<TimedCommand> cmds = store.commands(id);
      const std::vector<storage::AttitudeCommandRecord> att = storage::ScheduleImagingStore(db).commands(id);
      const bool imaging = storage::ScheduleImagingStore(db).get(id).has_value();
      if (format == "csv") {
        std::string out = "# ogns schedule " + std::to_string(id) + " (" + storage::scheduleStatusName(s->status) +
                          "), satellite " + std::to_string(s->satellite_id) + "; time UTC and GPS seconds" +
                          (imaging ? "; attitude q_BN scalar first (GCRS -> body), SLEW: the end attitude" : "") + "\n" +
                          (imaging ? "time_utc,t_gps_s,command,window,target_id,duration_s,q_w,q_x,q_y,q_z\n"
                                   : "time_utc,t_gps_s,command,window\n");
        // Both command streams, time-ordered (receiver first at equal times).
        std::size_t i = 0, k = 0;
        char line[256];
        while (i < cmds.size() || k < att.size()) {
          int n = 0;
          if (k >= att.size() || (i < cmds.size() && cmds[i].t.gpsSeconds() <= att[k].t_gps)) {
            const TimedCommand& c = cmds[i++];
            n = imaging ? std::snprintf(line, sizeof line, "%s,%.3f,%s,%zu,,,,,,\n", c.t.toIso8601(3).c_str(), c.t.gpsSeconds(),
                                        receiverCommandName(c.command), c.window)
                        : std::snprintf(line, sizeof line, "%s,%.3f,%s,%zu\n", c.t.toIso8601(3).c_str(), c.t.gpsSeconds(),
                                        receiverCommandName(c.command), c.window);
          } else {
            const storage::AttitudeCommandRecord& a = att[k++];
            const std::string tid = a.target_id ? std::to_string(*a.target_id) : std::string();
            n = std::snprintf(line, sizeof line, "%s,%.3f,%s,,%s,%.3f,%.9f,%.9f,%.9f,%.9f\n",
                              Instant::fromGpsSeconds(a.t_gps).toIso8601(3).c_str(), a.t_gps, a.command.c_str(), tid.c_str(),
                              a.duration_s, a.q_w, a.q_x, a.q_y, a.q_z);
          }
          out.append(line, static_cast<std::size_t>(n));
        }
        Response resp;
        resp.content_type = "text/csv";
        resp.body = std::move(out);
        return resp;
      }
      Json items = Json::array();
      for (const TimedCommand& c : cmds) {
        items.push_back({{"t", c.t.toIso8601(3)}, {"t_gps_s", c.t.gpsSeconds()},
                         {"command", receiverCommandName(c.command)}, {"window", c.window}});
      }
      Json body{{"schedule_id", id}, {"status", storage::scheduleStatusName(s->status)}, {"count", items.size()}, {"items", items}};
      if (imaging) {
        Json a = Json::array();
        for (const auto& c : att) {
          a.push_back({{"t", Instant::fromGpsSeconds(c.t_gps).toIso8601(3)}, {"t_gps_s", c.t_gps}, {"command", c.command},
                       {"target_id", c.target_id ? Json(*c.target_id) : Json(nullptr)}, {"duration_s", c.duration_s},
                       {"q_BN", Json::array({c.q_w, c.q_x, c.q_y, c.q_z})}});
        }
        body["attitude"] = {{"count", a.size()}, {"frame", "q_BN scalar first, GCRS -> body; SLEW: end attitude"}, {"items", a}};
      }
      return jsonResponse(body);
    });
  });

  RouteInfo aem{"GET", "/v1/schedules/{id}/attitude", "The imaging plan's attitude profile as CCSDS AEM 1.0 (q_BN, ICRF)"};
  aem.cacheable = true;
  aem.tag = "schedules";
  r.add(aem, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return ctx.db->read([&](storage::Database& db) {
      if (!storage::ScheduleStore(db).get(id)) {
        throw Error(ErrorCode::kNotFound, "no schedule with this id", {.field = "id", .got = pp.at("id")});
      }
      Response resp;
      resp.content_type = "text/plain";
      resp.body = scheduleAem(db, id);
      return resp;
    });
  });
}

}  // namespace ogns::api
