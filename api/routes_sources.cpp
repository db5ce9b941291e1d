// /v1/sources: the scheduled sources of automatic ingest (issue 20; the
// `sources` section of the daemon configuration, api/source_config.h).
//
//   GET  /v1/sources            every source: configuration (no secrets),
//                               last fetch, last success, last error,
//                               failures in a row, next run
//   GET  /v1/sources/{id}       one source and its 20 newest fetches
//   POST /v1/sources/{id}/run   (operator) run it now, as a job
//                               (kind source_fetch) -> 202 {"job": {...}}

#include <chrono>

#include "api/codecs.h"
#include "api/json_io.h"
#include "api/service.h"
#include "api/source_config.h"
#include "core/error.h"
#include "storage/job_store.h"
#include "storage/sha256.h"
#include "storage/source_fetch_store.h"

namespace ogns::api {

namespace {

double unixNow(const Request& req) {
  const auto t = req.received_at == std::chrono::system_clock::time_point{} ? std::chrono::system_clock::now() : req.received_at;
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

const SourceConfig& findSource(const ServiceContext& ctx, const std::string& id) {
  for (const auto& s : ctx.sources)
    if (s.name == id) return s;
  throw Error(ErrorCode::kNotFound, "no source with this id in the daemon's configuration (sources section)",
              {.field = "id", .got = id.substr(0, 64)});
}

const Json kFetchSchema = {
    {"type", "object"},
    {"nullable", true},
    {"properties",
     {{"id", {{"type", "integer"}}},
      {"url", {{"type", "string"}}},
      {"started_at", {{"type", "string"}, {"format", "date-time"}}},
      {"finished_at", {{"type", "string"}, {"format", "date-time"}}},
      {"attempts", {{"type", "integer"}}},
      {"http_status", {{"type", "integer"}, {"nullable", true}}},
      {"bytes", {{"type", "integer"}}},
      {"sha256", {{"type", "string"}}},
      {"outcome", {{"type", "string"}, {"enum", {"ingested", "already_ingested", "not_modified", "failed"}}}},
      {"error", {{"type", "string"}}},
      {"file_id", {{"type", "integer"}, {"nullable", true}}}}}};

const Json kSourceSchema = {
    {"type", "object"},
    {"properties",
     {{"id", {{"type", "string"}}},
      {"configuration", {{"type", "object"}, {"description", "as configured; credentials only as where they are read from"}}},
      {"last_fetch", kFetchSchema},
      {"last_success", kFetchSchema},
      {"last_error", {{"type", "object"}, {"nullable", true}}},
      {"consecutive_failures", {{"type", "integer"}}},
      {"fetches", {{"type", "object"}}},
      {"next_run", {{"type", "string"}, {"nullable", true}, {"description", "ISO 8601 UTC; null: not scheduled (enabled false)"}}},
      {"urls_now", {{"type", "array"}, {"items", {{"type", "string"}}}}}}}};

}  // namespace

void addSourceRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo list{"GET", "/v1/sources",
                 "Scheduled sources (IGS navigation, element sets, EOP): last success, next run, last error"};
  list.tag = "sources";
  list.response_schema = {{"type", "object"},
                          {"properties", {{"sources", {{"type", "array"}, {"items", kSourceSchema}}}}}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const double now = unixNow(req);
    Json items = Json::array();
    ctx.db->read([&](storage::Database& db) {
      for (const auto& s : ctx.sources) items.push_back(sourceStatusJson(db, s, now));
    });
    return jsonResponse(Json{{"sources", std::move(items)}});
  });

  RouteInfo show{"GET", "/v1/sources/{id}", "One scheduled source and its newest fetches"};
  show.tag = "sources";
  show.response_schema = kSourceSchema;
  r.add(show, [&ctx](const Request& req, const PathParams& pp) {
    const SourceConfig& s = findSource(ctx, pp.at("id"));
    Json j = ctx.db->read([&](storage::Database& db) {
      Json out = sourceStatusJson(db, s, unixNow(req));
      Json recent = Json::array();
      for (const auto& f : storage::SourceFetchStore(db).recent(s.name, 20)) {
        Json e = {{"id", f.id}, {"url", f.url}, {"started_at", f.started_at}, {"attempts", f.attempts},
                  {"http_status", f.http_status ? Json(*f.http_status) : Json(nullptr)}, {"bytes", f.bytes},
                  {"outcome", storage::fetchOutcomeName(f.outcome)},
                  {"file_id", f.file_id ? Json(*f.file_id) : Json(nullptr)}};
        if (f.sha256) e["sha256"] = storage::toHex(*f.sha256);
        if (f.error) e["error"] = *f.error;
        recent.push_back(std::move(e));
      }
      out["recent_fetches"] = std::move(recent);
      return out;
    });
    return jsonResponse(j);
  });

  RouteInfo run{"POST", "/v1/sources/{id}/run", "Fetch a source now (operator), as a job of kind source_fetch"};
  run.min_role = storage::Role::kOperator;
  run.mutating = true;
  run.tag = "sources";
  run.success_status = 202;
  r.add(run, [&ctx](const Request& req, const PathParams& pp) {
    const SourceConfig& s = findSource(ctx, pp.at("id"));
    const std::string who = req.principal ? req.principal->name : "api";
    auto job = ctx.db->with([&](storage::Database& db) {
      return storage::JobStore(db).enqueue("source_fetch", Json{{"source", s.name}}.dump(), who);
    });
    Response resp = jsonResponse(Json{{"job", toJson(job)},
                                      {"links", {{"job", "/v1/jobs/" + std::to_string(job.id)}, {"source", "/v1/sources/" + s.name}}}},
                                 202);
    resp.headers.emplace_back("Location", "/v1/jobs/" + std::to_string(job.id));
    return resp;
  });
}

}  // namespace ogns::api
