// /v1/attitude-runs: attitude determination runs (issue 14) as jobs, their
// provenance, accuracy and states.
//
//   POST /v1/attitude-runs              {satellite, telemetry_file | window {start, end}, method, smooth, truth_file}
//                                       -> 202 {"job": {...}}; the job's result names the run
//   GET  /v1/attitude-runs              paged, with accuracy; ?satellite=
//   GET  /v1/attitude-runs/{id}         the run with its inputs and accuracy
//   GET  /v1/attitude-runs/{id}/states  ?format=json|csv|aem &start=&end=

#include <sstream>

#include "api/attitude_run_service.h"
#include "api/codecs.h"
#include "api/json_io.h"
#include "api/od_run_service.h"
#include "api/resolve_service.h"
#include "api/service.h"
#include "core/error.h"
#include "ingest/attitude_states_csv.h"
#include "ingest/ccsds_aem.h"
#include "storage/job_store.h"
#include "storage/satellite_store.h"

namespace ogns::api {

namespace {

const Json kAttitudeRunSchema = {
    {"type", "object"},
    {"required", Json::array({"satellite"})},
    {"additionalProperties", false},
    {"properties",
     {{"satellite", {{"description", "satellite id (integer), name or NORAD id"}}},
      {"telemetry_file", {{"type", "integer"}, {"description", "an ingested attitude telemetry CSV (file id); else the files overlapping window"}}},
      {"window",
       {{"type", "object"},
        {"required", Json::array({"start", "end"})},
        {"properties", {{"start", {{"type", "string"}, {"format", "date-time"}}}, {"end", {{"type", "string"}, {"format", "date-time"}}}}}}},
      {"method", {{"type", "string"}, {"enum", Json::array({"triad", "qmethod", "quest", "svd", "foam", "equest", "ecf", "ekf", "mekf", "mekf+smoother"})}}},
      {"smooth", {{"type", "boolean"}, {"description", "RTS smoother over the MEKF"}}},
      {"truth_file", {{"type", "integer"}, {"description", "an ingested CCSDS AEM truth: accuracy per state and per run"}}}}}};

storage::AttitudeRunRecord requireRun(storage::Database& db, const std::string& id_text) {
  const std::int64_t id = pathId(id_text, "id");
  auto r = storage::AttitudeRunStore(db).get(id);
  if (!r) throw Error(ErrorCode::kNotFound, "no attitude run with this id", {.field = "id", .got = id_text});
  return *r;
}

}  // namespace

void addAttitudeRunRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/attitude-runs", "Start an attitude determination run (operator) over telemetry, as a job"};
  create.min_role = storage::Role::kOperator;
  create.mutating = true;
  create.tag = "attitude-runs";
  create.request_schema = kAttitudeRunSchema;
  create.success_status = 202;
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json body = parseJsonObject(req);
    const std::string who = req.principal ? req.principal->name : "api";
    auto job = ctx.db->with([&](storage::Database& db) {
      const AttitudeRunRequest ar = parseAttitudeRunRequest(db, body, who);
      return storage::JobStore(db).enqueue("attitude_run", attitudeRunJobParams(ar).dump(), who);
    });
    Response resp = jsonResponse(Json{{"job", toJson(job)},
                                      {"links", {{"job", "/v1/jobs/" + std::to_string(job.id)}}},
                                      {"message", "queued: the job's result names the attitude run (GET /v1/jobs/" +
                                                      std::to_string(job.id) + ")"}},
                                 202);
    resp.headers.emplace_back("Location", "/v1/jobs/" + std::to_string(job.id));
    return resp;
  });

  RouteInfo list{"GET", "/v1/attitude-runs", "List attitude runs with their accuracy against a truth, optionally of one satellite"};
  list.tag = "attitude-runs";
  list.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"}, {"satellite", "satellite id, name or NORAD id"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    auto p = ctx.db->read([&](storage::Database& db) {
      std::optional<std::int64_t> sat;
      if (const std::string* s = req.param("satellite")) sat = resolveSatelliteText(db, *s, "satellite").id;
      return storage::AttitudeRunStore(db).list({pp.after_id, pp.limit}, sat);
    });
    Json items = Json::array();
    for (const auto& run : p.items) items.push_back(toJson(run));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/attitude-runs/{id}", "Show an attitude run: configuration, inputs, orbit used, accuracy"};
  show.tag = "attitude-runs";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    return ctx.db->read([&](storage::Database& db) {
      const storage::AttitudeRunRecord run = requireRun(db, pp.at("id"));
      Json j = toJson(run);
      j["state_count"] = storage::AttitudeRunStore(db).stateCount(run.id);
      j["links"] = {{"states", "/v1/attitude-runs/" + std::to_string(run.id) + "/states"}};
      return jsonResponse(j);
    });
  });

  RouteInfo states{"GET", "/v1/attitude-runs/{id}/states",
                   "States of an attitude run (q_BN: GCRS -> body, scalar first): JSON, CSV or CCSDS AEM 1.0"};
  states.tag = "attitude-runs";
  states.query = {{"format", "json (default) | csv | aem"}, {"start", "ISO 8601 UTC"}, {"end", "ISO 8601 UTC"}};
  r.add(states, [&ctx](const Request& req, const PathParams& pp) {
    const std::string format = req.param("format") ? *req.param("format") : "json";
    if (format != "json" && format != "csv" && format != "aem")
      throw Error(ErrorCode::kInvalidArgument, "unknown format", {.field = "format", .expected = "json | csv | aem", .got = format});
    const std::optional<Instant> t0 = queryTime(req, "start"), t1 = queryTime(req, "end");
    if (t0 && t1 && *t1 < *t0) throw Error(ErrorCode::kInvalidArgument, "end before start", {.field = "end", .got = t1->toIso8601(0)});
    return ctx.db->read([&](storage::Database& db) {
      const storage::AttitudeRunRecord run = requireRun(db, pp.at("id"));
      const auto st = storage::AttitudeRunStore(db).states(run.id, t0, t1);
      if (format == "json") {
        Json items = Json::array();
        for (const auto& s : st) items.push_back(toJson(s));
        return jsonResponse(Json{{"run_id", run.id}, {"frame", "q_BN: GCRS -> SC body, scalar first"}, {"count", st.size()}, {"items", items}});
      }
      std::vector<attitude::AttitudeState> v;
      attitude::AttitudeAccuracy acc;
      bool any_error = false;
      for (const auto& s : st) {
        v.push_back(s.state);
        acc.error_deg.push_back(s.error_deg);
        any_error = any_error || s.error_deg.has_value();
      }
      std::ostringstream os;
      Response resp;
      if (format == "csv") {
        ingest::writeAttitudeStatesCsv(os, v, any_error ? &acc : nullptr);
        resp.content_type = "text/csv";
      } else {
        if (v.empty()) throw Error(ErrorCode::kNotFound, "no states in the requested span", {.field = "start"});
        ingest::AemWriteOptions w;
        if (auto sat = storage::SatelliteStore(db).get(run.satellite_id)) w.object_name = sat->name;
        w.creation_date = Instant::fromGpsSeconds(run.window_end_gps);
        w.comments = {"ogns attitude run " + std::to_string(run.id) + " (" + run.method + "), " + run.software_version};
        ingest::writeAem(os, w, v);
        resp.content_type = "text/plain";
      }
      resp.body = os.str();
      return resp;
    });
  });
}

}  // namespace ogns::api
