// Routes the operator dashboard (web/, issue 17) needs beyond the others;
// like every route they are plain /v1 API, in the OpenAPI document.
//
//   GET /v1/whoami                    the caller's token: id, name, role (what the pages may offer)
//   GET /v1/satellites/{id}/track     ?start=&end=&step_s=: sub-satellite points (geodetic, WGS-84)
//                                     from SGP4 on the latest element set before start
//   GET /v1/od-runs/{id}/errors       ?max_points=: the run's position/velocity error against the
//                                     satellite's stored truth orbit, per state (decimated)

#include <algorithm>
#include <cmath>
#include <numbers>

#include "api/earth_orientation_source.h"
#include "api/json_io.h"
#include "api/service.h"
#include "core/error.h"
#include "core/eval/trajectory_error.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/frames/geodetic.h"
#include "storage/element_set_store.h"
#include "storage/od_run_store.h"
#include "storage/precise_store.h"
#include "storage/satellite_store.h"

namespace ogns::api {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::int64_t kMaxTrackPoints = 20000;

}  // namespace

void addDashboardRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo whoami{"GET", "/v1/whoami", "The caller's token: id, name and role (viewer < operator < admin)"};
  whoami.tag = "tokens";
  whoami.response_schema = {{"type", "object"},
                            {"required", Json::array({"token_id", "name", "role"})},
                            {"properties",
                             {{"token_id", {{"type", "integer"}}},
                              {"name", {{"type", "string"}}},
                              {"role", {{"type", "string"}, {"enum", Json::array({"viewer", "operator", "admin"})}}}}}};
  r.add(whoami, [](const Request& req, const PathParams&) {
    if (!req.principal) throw Error(ErrorCode::kUnauthorized, "no token");
    return jsonResponse(Json{{"token_id", req.principal->token_id},
                             {"name", req.principal->name},
                             {"role", storage::roleName(req.principal->role)}});
  });

  RouteInfo track{"GET", "/v1/satellites/{id}/track",
                  "Ground track: sub-satellite latitude, longitude (deg, WGS-84) and height (m) over a window, "
                  "SGP4 on the latest element set before its start"};
  track.tag = "satellites";
  track.cacheable = true;
  track.query = {{"start", "ISO 8601 UTC", "string", true},
                 {"end", "ISO 8601 UTC (at most 3 days after start)", "string", true},
                 {"step_s", "sample spacing in s, 1..600 (default 30)", "integer"}};
  r.add(track, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const std::optional<Instant> t0 = queryTime(req, "start");
    const std::optional<Instant> t1 = queryTime(req, "end");
    if (!t0 || !t1)
      throw Error(ErrorCode::kInvalidArgument, "start and end are required", {.field = !t0 ? "start" : "end"});
    if (!(*t0 < *t1) || (*t1 - *t0).toDays() > 3.0) {
      throw Error(ErrorCode::kInvalidArgument, "end must be after start and at most 3 days later",
                  {.field = "end", .got = t1->toIso8601(0)});
    }
    const std::int64_t step = queryInteger(req, "step_s", 1, 600).value_or(30);
    const double span_s = (*t1 - *t0).toSeconds();
    if (span_s / static_cast<double>(step) > static_cast<double>(kMaxTrackPoints)) {
      throw Error(ErrorCode::kInvalidArgument, "too many points: use a larger step_s",
                  {.field = "step_s", .expected = "at most " + std::to_string(kMaxTrackPoints) + " points"});
    }
    return ctx.db->read([&](storage::Database& db) {
      auto sat = storage::SatelliteStore(db).get(id);
      if (!sat) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "id", .got = pp.at("id")});
      if (!sat->norad_id) {
        throw Error(ErrorCode::kUnprocessable,
                    "the satellite has no NORAD id for SGP4: set it (PATCH /v1/satellites/{id})",
                    {.field = "norad_id"});
      }
      auto el = storage::ElementSetStore(db).latestBefore(*sat->norad_id, *t0);
      if (!el) {
        throw Error(ErrorCode::kUnprocessable,
                    "no element set of NORAD " + std::to_string(*sat->norad_id) +
                        " precedes the start: upload a TLE/OMM (POST /v1/files)",
                    {.field = "start", .got = t0->toIso8601(0)});
      }
      // One Earth orientation for the window (UT1-UTC moves by ~1 ms a day:
      // ~0.5 m on the ground, far below a map pixel).
      const EopUse eop = EopSource::newestStored(db).at(*t0);
      const Sgp4Ephemeris eph(el->elements, *t0, *t1 + Duration::seconds(1), eop.eop);
      Json items = Json::array();
      for (double s = 0.0; s <= span_s + 1e-6; s += static_cast<double>(step)) {
        const Instant t = *t0 + Duration::seconds(s);
        const Geodetic g = itrfToGeodetic(eph.stateAt(t).r_m);
        items.push_back({{"t", t.toIso8601(0)},
                         {"lat_deg", std::round(g.lat_rad * kRadToDeg * 1e4) / 1e4},
                         {"lon_deg", std::round(g.lon_rad * kRadToDeg * 1e4) / 1e4},
                         {"height_m", std::round(g.height_m)}});
      }
      return jsonResponse(Json{{"satellite_id", id},
                               {"source", "sgp4"},
                               {"ephemeris", eph.describe()},
                               {"element_set_id", el->id},
                               {"step_s", step},
                               {"count", items.size()},
                               {"items", items},
                               {"eop", eop.toJson()}});
    });
  });

  RouteInfo errors{"GET", "/v1/od-runs/{id}/errors",
                   "An OD run's position and velocity error against the satellite's stored truth orbit, per state "
                   "(decimated to max_points); empty when no truth covers the run"};
  errors.tag = "od-runs";
  errors.cacheable = true;
  errors.query = {{"max_points", "1..20000 (default 2000): every k-th evaluated state", "integer"}};
  r.add(errors, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const std::int64_t max_points = queryInteger(req, "max_points", 1, 20000).value_or(2000);
    return ctx.db->read([&](storage::Database& db) {
      storage::OdRunStore runs(db);
      const auto run = runs.get(id);
      if (!run) throw Error(ErrorCode::kNotFound, "no OD run with this id", {.field = "id", .got = pp.at("id")});
      Json out{{"run_id", id}, {"method", run->method}, {"truth", false}, {"count", 0}, {"items", Json::array()}};
      if (!run->satellite_id || !run->window_start_gps || !run->window_end_gps) {
        out["note"] = "the run has no satellite or window";
        return jsonResponse(out);
      }
      const Instant w0 = Instant::fromGpsSeconds(*run->window_start_gps);
      const Instant w1 = Instant::fromGpsSeconds(*run->window_end_gps);
      const std::vector<storage::OdState> st = runs.states(id, w0, w1);
      const storage::TruthStore::Window truth = storage::TruthStore(db).loadWindow(
          *run->satellite_id, w0 - Duration::minutes(10), w1 + Duration::minutes(10));
      if (truth.states.size() < 10 || st.empty()) {
        out["note"] = "no truth orbit of this satellite covers the run (ingest an SP3 / GNV1B truth file)";
        return jsonResponse(out);
      }
      std::vector<eval::SolutionSample> sol;
      sol.reserve(st.size());
      const bool truth_v = truth.states.front().has_velocity;
      for (const storage::OdState& s : st) {
        eval::SolutionSample x;
        x.t = s.t;
        x.has_position = true;
        x.r_itrf_m = s.r_itrf_m;
        if (s.v_itrf_mps && truth_v) {
          x.has_velocity = true;
          x.v_itrf_mps = *s.v_itrf_mps;
        }
        sol.push_back(x);
      }
      const eval::EvalReport rep = eval::evaluateTrajectory(truth.states, sol);
      const std::size_t evaluated = rep.position.count;
      const std::size_t k = std::max<std::size_t>(
          1, (evaluated + static_cast<std::size_t>(max_points) - 1) / static_cast<std::size_t>(max_points));
      Json items = Json::array();
      std::size_t n = 0;
      for (std::size_t i = 0; i < st.size(); ++i) {
        const double e = rep.position_error_m[i];
        if (!std::isfinite(e)) continue;
        if (n++ % k != 0) continue;
        Json row{{"t", st[i].t.toIso8601(3)}, {"position_error_m", e}};
        const double ve = i < rep.velocity_error_mps.size() ? rep.velocity_error_mps[i] : NAN;
        row["velocity_error_mps"] = std::isfinite(ve) ? Json(ve) : Json(nullptr);
        row["sigma_position_m"] = st[i].sigma_position_m ? Json(*st[i].sigma_position_m) : Json(nullptr);
        items.push_back(std::move(row));
      }
      out["truth"] = true;
      out["every"] = k;
      out["evaluated"] = evaluated;
      out["position_rmse_m"] = rep.position.rmse;
      out["position_p95_m"] = rep.position.p95;
      out["position_max_m"] = rep.position.max;
      out["count"] = items.size();
      out["items"] = std::move(items);
      return jsonResponse(out);
    });
  });
}

}  // namespace ogns::api
