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
//   GET  /v1/schedules/{id}/commands   ?format=json|csv

#include <cstdio>

#include "api/json_io.h"
#include "api/planning_service.h"
#include "api/resolve_service.h"
#include "api/service.h"
#include "core/error.h"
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
      {"run", {{"type", "integer"}, {"minimum", 1}}}}}};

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
    auto p = ctx.db->with([&](storage::Database& db) {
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
    return ctx.db->with([&](storage::Database& db) { return jsonResponse(scheduleDetail(db, id)); });
  });

  RouteInfo diff{"GET", "/v1/schedules/{id}/diff", "Windows added, removed and moved against the last approved schedule"};
  diff.cacheable = true;
  diff.tag = "schedules";
  r.add(diff, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return ctx.db->with([&](storage::Database& db) { return jsonResponse(scheduleDiff(db, id)); });
  });

  struct Step {
    const char* path;
    const char* summary;
    storage::ScheduleRecord (*apply)(storage::ScheduleStore&, std::int64_t, const std::string&);
  };
  static const Step kSteps[] = {
      {"/v1/schedules/{id}/approve", "Approve a draft schedule (operator): draft -> approved",
       [](storage::ScheduleStore& s, std::int64_t id, const std::string& w) { return s.approve(id, w); }},
      {"/v1/schedules/{id}/uploaded", "Mark an approved schedule as uploaded (operator); overlapping uploaded ones are superseded",
       [](storage::ScheduleStore& s, std::int64_t id, const std::string& w) { return s.markUploaded(id, w); }},
      {"/v1/schedules/{id}/supersede", "Mark an uploaded schedule as superseded (operator)",
       [](storage::ScheduleStore& s, std::int64_t id, const std::string& w) { return s.supersede(id, w); }},
  };
  for (const Step& step : kSteps) {
    RouteInfo info{"POST", step.path, step.summary};
    info.min_role = storage::Role::kOperator;
    info.mutating = true;
    info.tag = "schedules";
    auto apply = step.apply;
    r.add(info, [&ctx, apply](const Request& req, const PathParams& pp) {
      const std::int64_t id = pathId(pp.at("id"), "id");
      return ctx.db->with([&](storage::Database& db) {
        storage::ScheduleStore store(db);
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
    return ctx.db->with([&](storage::Database& db) {
      storage::ScheduleStore store(db);
      const auto s = store.get(id);
      if (!s) throw Error(ErrorCode::kNotFound, "no schedule with this id", {.field = "id", .got = pp.at("id")});
      const std::vector<TimedCommand> cmds = store.commands(id);
      if (format == "csv") {
        std::string out = "# ogns schedule " + std::to_string(id) + " (" + storage::scheduleStatusName(s->status) +
                          "), satellite " + std::to_string(s->satellite_id) + "; time UTC and GPS seconds\n"
                          "time_utc,t_gps_s,command,window\n";
        char line[160];
        for (const TimedCommand& c : cmds) {
          const int n = std::snprintf(line, sizeof line, "%s,%.3f,%s,%zu\n", c.t.toIso8601(3).c_str(), c.t.gpsSeconds(),
                                      receiverCommandName(c.command), c.window);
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
      return jsonResponse(Json{{"schedule_id", id}, {"status", storage::scheduleStatusName(s->status)},
                               {"count", items.size()}, {"items", items}});
    });
  });
}

}  // namespace ogns::api
