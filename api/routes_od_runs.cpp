// /v1/od-runs: orbit determination runs (SPS, RDEKF, SGP4) as jobs, their
// provenance and their states; and the satellite's best state at a time and
// its TLE history (/v1/satellites/{id}/state, /tles), which read runs and
// element sets.
//
//   POST /v1/od-runs                 {satellite, method, window {start, end}, configuration {...}}
//                                    -> 202 {"job": {...}}; the job's result names the run
//   GET  /v1/od-runs                 paged; ?satellite=
//   GET  /v1/od-runs/{id}            the run with its inputs (name, SHA-256, role) and metrics
//   GET  /v1/od-runs/{id}/states     ?format=json|csv|oem (CCSDS OEM 2.0 KVN) &start=&end=
//   GET  /v1/satellites/{id}/state   ?at=ISO: OD states covering t (rdekf, else sps), else SGP4
//   GET  /v1/satellites/{id}/tles    paged element-set history

#include <cmath>
#include <cstdio>

#include "api/codecs.h"
#include "api/json_io.h"
#include "api/od_run_service.h"
#include "api/resolve_service.h"
#include "api/service.h"
#include "api/system_time.h"
#include "api/earth_orientation_source.h"
#include "core/error.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/gnss/precise_orbit.h"
#include "ogns_version.h"
#include "storage/element_set_store.h"
#include "storage/job_store.h"
#include "storage/provenance.h"

namespace ogns::api {

namespace {

const Json kOdRunSchema = {
    {"type", "object"},
    {"required", Json::array({"satellite", "method", "window"})},
    {"additionalProperties", false},
    {"properties",
     {{"satellite", {{"description", "satellite id (integer), name or NORAD id"}}},
      {"method", {{"type", "string"}, {"enum", Json::array({"sps", "rdekf", "sgp4"})}}},
      {"window",
       {{"type", "object"},
        {"required", Json::array({"start", "end"})},
        {"properties", {{"start", {{"type", "string"}, {"format", "date-time"}}}, {"end", {{"type", "string"}, {"format", "date-time"}}}}}}},
      {"configuration", {{"type", "object"}, {"description", "method options (api/od_run_service.h); defaults are stored"}}}}}};

storage::OdRunRecord requireRun(storage::Database& db, const std::string& id_text) {
  const std::int64_t id = pathId(id_text, "id");
  auto r = storage::OdRunStore(db).get(id);
  if (!r) throw Error(ErrorCode::kNotFound, "no OD run with this id", {.field = "id", .got = id_text});
  return *r;
}

Json inputsJson(const std::vector<storage::TracedInput>& inputs) {
  Json a = Json::array();
  for (const auto& i : inputs) {
    a.push_back({{"file_id", i.file_id},
                 {"role", i.role},
                 {"original_name", i.original_name},
                 {"sha256", storage::toHex(i.sha256)},
                 {"format", i.format}});
  }
  return a;
}

// A calendar reading rounded to the millisecond in `scale`.
std::string calendarText(const Instant& t, TimeScale scale) {
  const Instant r = Instant::fromGpsSeconds(std::round(t.gpsSeconds() * 1000.0) / 1000.0);
  const CalendarTime c = r.calendar(scale);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%06.3f", c.year, c.month, c.day, c.hour, c.minute, c.second);
  return buf;
}

std::string statesCsv(const std::vector<storage::OdState>& states, const storage::OdRunRecord& run) {
  std::string out = "# ogns od-run " + std::to_string(run.id) + " (" + run.method + "), " + run.software_version +
                    "; frame ITRF; time GPS; units in the column names; empty = no value\n"
                    "time_utc,gps_week,gps_tow_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,clock_bias_s,sigma_position_m,"
                    "satellites_used,protection_level_m\n";
  char line[400];
  for (const storage::OdState& s : states) {
    const GpsWeekTow wt = s.t.gpsWeekTow();
    int n = std::snprintf(line, sizeof line, "%sZ,%d,%.3f,%.4f,%.4f,%.4f", calendarText(s.t, TimeScale::kUtc).c_str(),
                          wt.week, wt.tow, s.r_itrf_m.x(), s.r_itrf_m.y(), s.r_itrf_m.z());
    const std::size_t cap = sizeof line;
    auto room = [&] { return cap - static_cast<std::size_t>(n); };
    if (s.v_itrf_mps) {
      n += std::snprintf(line + n, room(), ",%.6f,%.6f,%.6f", s.v_itrf_mps->x(), s.v_itrf_mps->y(), s.v_itrf_mps->z());
    } else {
      n += std::snprintf(line + n, room(), ",,,");
    }
    n += s.clock_bias_s ? std::snprintf(line + n, room(), ",%.12e", *s.clock_bias_s) : std::snprintf(line + n, room(), ",");
    n += s.sigma_position_m ? std::snprintf(line + n, room(), ",%.4f", *s.sigma_position_m)
                            : std::snprintf(line + n, room(), ",");
    n += s.satellites_used ? std::snprintf(line + n, room(), ",%d", *s.satellites_used) : std::snprintf(line + n, room(), ",");
    n += s.protection_level_m ? std::snprintf(line + n, room(), ",%.2f", *s.protection_level_m)
                              : std::snprintf(line + n, room(), ",");
    out.append(line, static_cast<std::size_t>(n));
    out += '\n';
  }
  return out;
}

// CCSDS 502.0-B-2 (Orbit Data Messages, 2009) section 5: OEM in KVN, one
// metadata block, data lines "epoch x y z vx vy vz" in km and km/s.
// States without a velocity cannot be written (the OEM data line needs
// six values) and are left out with a COMMENT saying how many.
std::string statesOem(const std::vector<storage::OdState>& states, const storage::OdRunRecord& run,
                      const storage::SatelliteRecord* sat, const Request& req) {
  std::size_t with_v = 0;
  for (const auto& s : states) with_v += s.v_itrf_mps ? 1 : 0;
  if (with_v == 0) {
    throw Error(ErrorCode::kUnprocessable,
                "no state of this run in the window has a velocity, and an OEM needs one: use format=csv or json",
                {.field = "format", .got = "oem"});
  }
  const auto now = req.received_at == std::chrono::system_clock::time_point{} ? std::chrono::system_clock::now()
                                                                               : req.received_at;
  const Instant created = instantFromSystemClock(now);
  std::string o;
  o += "CCSDS_OEM_VERS = 2.0\n";
  o += "COMMENT ogns od-run " + std::to_string(run.id) + " (" + run.method + "), " + run.software_version + "\n";
  o += "CREATION_DATE = " + calendarText(created, TimeScale::kUtc) + "\n";
  o += "ORIGINATOR = OGNS\n\n";
  o += "META_START\n";
  o += "OBJECT_NAME = " + (sat ? sat->name : std::string("UNKNOWN")) + "\n";
  o += "OBJECT_ID = " + (sat && sat->cospar_id ? *sat->cospar_id : std::string("UNKNOWN")) + "\n";
  o += "CENTER_NAME = EARTH\n";
  // The states are in the frame of the GPS ephemeris (WGS-84 G1150 for the
  // broadcast orbits, ITRF2000-aligned at the cm level; IGS precise orbits: ITRF2000/IGS05).
  o += "REF_FRAME = ITRF2000\n";
  o += "TIME_SYSTEM = GPS\n";
  const storage::OdState* first = nullptr;
  const storage::OdState* last = nullptr;
  for (const auto& s : states) {
    if (!s.v_itrf_mps) continue;
    if (!first) first = &s;
    last = &s;
  }
  o += "START_TIME = " + calendarText(first->t, TimeScale::kGps) + "\n";
  o += "STOP_TIME = " + calendarText(last->t, TimeScale::kGps) + "\n";
  o += "META_STOP\n\n";
  if (with_v < states.size()) {
    o += "COMMENT " + std::to_string(states.size() - with_v) + " position-only states left out (no velocity)\n";
  }
  char line[300];
  for (const auto& s : states) {
    if (!s.v_itrf_mps) continue;
    const int n = std::snprintf(line, sizeof line, "%s %.6f %.6f %.6f %.9f %.9f %.9f\n",
                                calendarText(s.t, TimeScale::kGps).c_str(), s.r_itrf_m.x() / 1e3, s.r_itrf_m.y() / 1e3,
                                s.r_itrf_m.z() / 1e3, s.v_itrf_mps->x() / 1e3, s.v_itrf_mps->y() / 1e3,
                                s.v_itrf_mps->z() / 1e3);
    o.append(line, static_cast<std::size_t>(n));
  }
  return o;
}

Json elementSetJson(const storage::StoredElementSet& e) {
  Json j{{"id", e.id},
         {"file_id", e.file_id},
         {"norad_id", e.elements.catalog_number},
         {"object_name", e.elements.object_name},
         {"epoch", e.elements.epoch().toIso8601(6)},
         {"mean_motion_rev_per_day", e.elements.mean_motion_rev_per_day},
         {"eccentricity", e.elements.eccentricity},
         {"inclination_deg", e.elements.inclination_deg},
         {"bstar_per_earth_radius", e.elements.bstar_per_earth_radius},
         {"syntax", e.syntax}};
  j["line1"] = e.line1 ? Json(*e.line1) : Json(nullptr);
  j["line2"] = e.line2 ? Json(*e.line2) : Json(nullptr);
  return j;
}

}  // namespace

void addOdRunRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/od-runs", "Start an OD run (operator): SPS, RDEKF or SGP4 over a window, as a job"};
  create.min_role = storage::Role::kOperator;
  create.mutating = true;
  create.tag = "od-runs";
  create.request_schema = kOdRunSchema;
  create.success_status = 202;
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json body = parseJsonObject(req);
    const std::string who = req.principal ? req.principal->name : "api";
    auto job = ctx.db->with([&](storage::Database& db) {
      const OdRunRequest odr = parseOdRunRequest(db, body, who);
      return storage::JobStore(db).enqueue("od_run", odRunJobParams(odr).dump(), who);
    });
    Response resp = jsonResponse(Json{{"job", toJson(job)},
                                      {"links", {{"job", "/v1/jobs/" + std::to_string(job.id)}}},
                                      {"message", "queued: the job's result names the run (GET /v1/jobs/" +
                                                      std::to_string(job.id) + ")"}},
                                 202);
    resp.headers.emplace_back("Location", "/v1/jobs/" + std::to_string(job.id));
    return resp;
  });

  RouteInfo list{"GET", "/v1/od-runs", "List OD runs (also flyby predictions), optionally of one satellite"};
  list.tag = "od-runs";
  list.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"},
                {"satellite", "satellite id, name or NORAD id"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    auto p = ctx.db->read([&](storage::Database& db) {
      std::optional<std::int64_t> sat;
      if (const std::string* s = req.param("satellite")) sat = resolveSatelliteText(db, *s, "satellite").id;
      return storage::OdRunStore(db).list({pp.after_id, pp.limit}, sat);
    });
    Json items = Json::array();
    for (const auto& run : p.items) items.push_back(toJson(run));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/od-runs/{id}", "Show an OD run: configuration, inputs (provenance), metrics, status"};
  show.tag = "od-runs";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    return ctx.db->read([&](storage::Database& db) {
      const storage::OdRunRecord run = requireRun(db, pp.at("id"));
      Json j = toJson(run);
      j["inputs"] = inputsJson(storage::runInputs(db, run.id));
      j["state_count"] = storage::OdRunStore(db).stateCount(run.id);
      j["links"] = {{"states", "/v1/od-runs/" + std::to_string(run.id) + "/states"}};
      return jsonResponse(j);
    });
  });

  RouteInfo states{"GET", "/v1/od-runs/{id}/states", "States of an OD run (ITRF): JSON, CSV or CCSDS OEM 2.0"};
  states.tag = "od-runs";
  states.query = {{"format", "json (default) | csv | oem"},
                  {"start", "ISO 8601 UTC (default: the run's window)"},
                  {"end", "ISO 8601 UTC (default: the run's window)"}};
  r.add(states, [&ctx](const Request& req, const PathParams& pp) {
    const std::string format = req.param("format") ? *req.param("format") : "json";
    if (format != "json" && format != "csv" && format != "oem") {
      throw Error(ErrorCode::kInvalidArgument, "unknown format", {.field = "format", .expected = "json | csv | oem", .got = format});
    }
    return ctx.db->read([&](storage::Database& db) {
      const storage::OdRunRecord run = requireRun(db, pp.at("id"));
      const Instant t0 = queryTime(req, "start").value_or(Instant::fromGpsSeconds(run.window_start_gps.value_or(0.0)));
      const Instant t1 = queryTime(req, "end").value_or(Instant::fromGpsSeconds(run.window_end_gps.value_or(4e9)));
      if (t1 < t0) {
        throw Error(ErrorCode::kInvalidArgument, "end before start", {.field = "end", .got = t1.toIso8601(0)});
      }
      const std::vector<storage::OdState> st = storage::OdRunStore(db).states(run.id, t0, t1);
      if (format == "csv") {
        Response resp;
        resp.content_type = "text/csv";
        resp.body = statesCsv(st, run);
        return resp;
      }
      if (format == "oem") {
        std::optional<storage::SatelliteRecord> sat;
        if (run.satellite_id) sat = storage::SatelliteStore(db).get(*run.satellite_id);
        Response resp;
        resp.content_type = "text/plain";
        resp.body = statesOem(st, run, sat ? &*sat : nullptr, req);
        return resp;
      }
      Json items = Json::array();
      for (const auto& s : st) items.push_back(toJson(s));
      return jsonResponse(Json{{"run_id", run.id}, {"frame", "ITRF"}, {"count", st.size()}, {"items", items}});
    });
  });

  RouteInfo state{"GET", "/v1/satellites/{id}/state",
                  "Best available state of a satellite at a time: OD run states covering it, else SGP4 from the latest TLE"};
  state.tag = "satellites";
  state.query = {{"at", "ISO 8601 UTC", "string", true}};
  r.add(state, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const std::optional<Instant> at = queryTime(req, "at");
    if (!at) throw Error(ErrorCode::kInvalidArgument, "missing ?at=ISO time", {.field = "at"});
    return ctx.db->read([&](storage::Database& db) {
      auto sat = storage::SatelliteStore(db).get(id);
      if (!sat) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "id", .got = pp.at("id")});
      storage::OdRunStore runs(db);
      // The best orbit first: RDEKF, then SPS (then an SGP4 run's stored states).
      if (auto run = runs.latestCovering(id, *at, *at, {"rdekf", "sps", "sgp4"})) {
        const auto st = runs.states(run->id, *at - Duration::seconds(300), *at + Duration::seconds(300));
        std::vector<TimedStateItrf> samples;
        std::optional<double> sigma;
        for (const auto& s : st) {
          TimedStateItrf x;
          x.t = s.t;
          x.s.r_m = s.r_itrf_m;
          x.has_velocity = s.v_itrf_mps.has_value();
          if (s.v_itrf_mps) x.s.v_mps = *s.v_itrf_mps;
          samples.push_back(x);
          if (s.sigma_position_m && std::abs((s.t - *at).toSeconds()) < 60) sigma = *s.sigma_position_m;
        }
        for (const auto& s : samples) {
          if (!s.has_velocity) {
            for (auto& x : samples) x.has_velocity = false;
            break;
          }
        }
        OrbitInterpolationOptions o;
        o.order = std::min<int>(3, static_cast<int>(samples.size()) - 1);
        o.max_gap_s = 120.0;
        StateItrf out;
        if (samples.size() >= 2 && o.order >= 1 &&
            interpolateOrbit(samples, smallestSpacing(samples), *at, o, out) == EphemerisStatus::kOk) {
          Json j{{"satellite_id", id},
                 {"t", at->toIso8601(3)},
                 {"source", "od_run"},
                 {"run_id", run->id},
                 {"method", run->method},
                 {"accuracy_class", accuracyClass(run->method)},
                 {"frame", "ITRF"},
                 {"r_itrf_m", {out.r_m.x(), out.r_m.y(), out.r_m.z()}},
                 {"v_itrf_mps", {out.v_mps.x(), out.v_mps.y(), out.v_mps.z()}}};
          j["sigma_position_m"] = sigma ? Json(*sigma) : Json(nullptr);
          return jsonResponse(j);
        }
      }
      if (!sat->norad_id) {
        throw Error(ErrorCode::kUnprocessable,
                    "no OD run covers this time and the satellite has no NORAD id for SGP4: run an OD run "
                    "(POST /v1/od-runs) or set its NORAD id and upload a TLE",
                    {.field = "at", .got = at->toIso8601(0)});
      }
      auto el = storage::ElementSetStore(db).latestBefore(*sat->norad_id, *at);
      if (!el) {
        throw Error(ErrorCode::kUnprocessable,
                    "no OD run covers this time and no element set of NORAD " + std::to_string(*sat->norad_id) +
                        " precedes it: upload a TLE/OMM (POST /v1/files) or run an OD run",
                    {.field = "at", .got = at->toIso8601(0)});
      }
      const EopUse eop = EopSource::newestStored(db).at(*at);
      const Sgp4Ephemeris eph(el->elements, *at - Duration::seconds(1), *at + Duration::seconds(1), eop.eop);
      const StateItrf s = eph.stateAt(*at);
      return jsonResponse(Json{{"satellite_id", id},
                               {"t", at->toIso8601(3)},
                               {"source", "sgp4"},
                               {"element_set_id", el->id},
                               {"element_set_epoch", el->elements.epoch().toIso8601(3)},
                               {"element_set_age_days", (*at - el->elements.epoch()).toDays()},
                               {"accuracy_class", accuracyClass("sgp4")},
                               {"frame", "ITRF"},
                               {"r_itrf_m", {s.r_m.x(), s.r_m.y(), s.r_m.z()}},
                               {"v_itrf_mps", {s.v_mps.x(), s.v_mps.y(), s.v_mps.z()}},
                               {"sigma_position_m", nullptr},
                               {"eop", eop.toJson()}});
    });
  });

  RouteInfo tles{"GET", "/v1/satellites/{id}/tles", "TLE/OMM history of a satellite (by its NORAD id), paged"};
  tles.tag = "satellites";
  tles.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"}};
  r.add(tles, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const PageParams page = pageParams(req);
    return ctx.db->read([&](storage::Database& db) {
      auto sat = storage::SatelliteStore(db).get(id);
      if (!sat) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "id", .got = pp.at("id")});
      if (!sat->norad_id) {
        throw Error(ErrorCode::kUnprocessable, "the satellite has no NORAD id: set it (PATCH /v1/satellites/{id})",
                    {.field = "norad_id"});
      }
      auto p = storage::ElementSetStore(db).list(*sat->norad_id, {page.after_id, page.limit});
      Json items = Json::array();
      for (const auto& e : p.items) items.push_back(elementSetJson(e));
      return pageResponse(std::move(items), p.next_after_id);
    });
  });
}

}  // namespace ogns::api
