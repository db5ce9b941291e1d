// System routes: health (public), version, OpenAPI document, Prometheus
// metrics, audit log.

#include "api/codecs.h"
#include "api/health.h"
#include "api/json_io.h"
#include "api/openapi.h"
#include "api/service.h"
#include "storage/audit_log.h"

namespace ogns::api {

void addSystemRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo health{"GET", "/v1/health", "Liveness, version, database path and schema version, uptime"};
  health.min_role = std::nullopt;
  health.tag = "system";
  health.response_schema = {{"type", "object"},
                            {"required", Json::array({"status", "version", "database", "uptime_s"})}};
  r.add(health, [&ctx](const Request& req, const PathParams&) {
    const int schema = ctx.db->read([](storage::Database& db) { return db.schemaVersion(); });
    return healthResponse(HealthInfo{ctx.db->path(), schema, ctx.started_at, req.received_at});
  });

  RouteInfo version{"GET", "/v1/version", "Software version and build"};
  version.tag = "system";
  r.add(version, [](const Request&, const PathParams&) { return versionResponse(); });

  RouteInfo openapi{"GET", "/v1/openapi.json", "This API as an OpenAPI 3 document"};
  openapi.tag = "system";
  r.add(openapi, [&r](const Request&, const PathParams&) { return jsonResponse(openApiDocument(r)); });

  RouteInfo metrics{"GET", "/metrics", "Prometheus metrics: requests, latencies, jobs, ingests"};
  metrics.tag = "system";
  metrics.response_content_type = "text/plain; version=0.0.4";
  r.add(metrics, [&ctx](const Request&, const PathParams&) {
    std::string extra = "# HELP ogns_jobs Jobs by status.\n# TYPE ogns_jobs gauge\n";
    ctx.db->read([&](storage::Database& db) {
      storage::Statement q = db.prepare("SELECT status, count(*) FROM jobs GROUP BY status ORDER BY status");
      while (q.step()) extra += "ogns_jobs{status=\"" + q.text(0) + "\"} " + std::to_string(q.int64(1)) + "\n";
      extra += sourceMetricsText(db, ctx.sources);  // per scheduled source (api/source_config.h)
    });
    // The GET response cache (api/response_cache.h).
    const ResponseCache::Stats cs = ctx.cache.stats();
    extra += "# HELP ogns_response_cache_requests_total Cacheable GETs by outcome (hit, miss, stale = recomputed after a write).\n"
             "# TYPE ogns_response_cache_requests_total counter\n";
    extra += "ogns_response_cache_requests_total{outcome=\"hit\"} " + std::to_string(cs.hits) + "\n";
    extra += "ogns_response_cache_requests_total{outcome=\"miss\"} " + std::to_string(cs.misses) + "\n";
    extra += "ogns_response_cache_requests_total{outcome=\"stale\"} " + std::to_string(cs.stale) + "\n";
    extra += "# HELP ogns_response_cache_entries Answers held.\n# TYPE ogns_response_cache_entries gauge\n";
    extra += "ogns_response_cache_entries " + std::to_string(cs.entries) + "\n";
    extra += "# HELP ogns_response_cache_bytes Bytes of bodies held.\n# TYPE ogns_response_cache_bytes gauge\n";
    extra += "ogns_response_cache_bytes " + std::to_string(cs.bytes) + "\n";
    Response resp;
    resp.content_type = "text/plain; version=0.0.4";
    resp.body = ctx.metrics.render(extra);
    return resp;
  });

  RouteInfo audit{"GET", "/v1/audit", "Audit log of mutating calls (admin)"};
  audit.min_role = storage::Role::kAdmin;
  audit.tag = "system";
  audit.query = {{"after", "page cursor (the previous page's 'next')", "integer"}, {"limit", "1..1000", "integer"}};
  r.add(audit, [&ctx](const Request& req, const PathParams&) {
    const storage::PageRequest page{queryInteger(req, "after", 0, INT64_MAX).value_or(0),
                                    static_cast<int>(queryInteger(req, "limit", 1, 1000).value_or(100))};
    auto p = ctx.db->read([&](storage::Database& db) { return storage::AuditLog(db).list(page); });
    Json items = Json::array();
    for (const auto& a : p.items) items.push_back(toJson(a));
    return pageResponse(std::move(items), p.next_after_id);
  });
}

}  // namespace ogns::api
