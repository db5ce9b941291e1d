#include "api/service.h"

#include <algorithm>

#include "api/error_mapping.h"
#include "storage/audit_log.h"
#include "storage/token_store.h"

namespace ogns::api {

Service::Service(ServiceConfig config, storage::Database db, std::chrono::system_clock::time_point started_at)
    : ctx_(std::make_unique<ServiceContext>()) {
  ctx_->config = std::move(config);
  ctx_->db = std::make_unique<DatabaseHandle>(std::move(db));
  ctx_->db->openReadPool(static_cast<std::size_t>(std::max(0, ctx_->config.read_connections)));
  ctx_->started_at = started_at;
  addSystemRoutes(router_, *ctx_);
  addSatelliteRoutes(router_, *ctx_);
  addTargetRoutes(router_, *ctx_);
  addGroundStationRoutes(router_, *ctx_);
  addJobRoutes(router_, *ctx_);
  addTokenRoutes(router_, *ctx_);
  addFileRoutes(router_, *ctx_);
  addOdRunRoutes(router_, *ctx_);
  addFlybyRoutes(router_, *ctx_);
  addScheduleRoutes(router_, *ctx_);
  addAttitudeRunRoutes(router_, *ctx_);
  addReprocessingRoutes(router_, *ctx_);
  addDashboardRoutes(router_, *ctx_);
  addSourceRoutes(router_, *ctx_);
  addAdcsRoutes(router_, *ctx_);
}

namespace {

// "Bearer <secret>" -> secret, or empty.
std::string bearerSecret(const Request& req) {
  const std::string* h = req.header("authorization");
  if (!h) return {};
  constexpr std::string_view kPrefix = "Bearer ";
  if (h->size() <= kPrefix.size() || h->compare(0, kPrefix.size(), kPrefix) != 0) return {};
  return h->substr(kPrefix.size());
}

}  // namespace

Response Service::handle(Request req) const {
  try {
    Router::Match m = router_.find(req.method, req.path);
    if (!m.handler) return router_.dispatch(req);  // 404 / 405 with the JSON body
    if (m.info->min_role) {
      const std::string secret = bearerSecret(req);
      if (secret.empty()) {
        return errorResponse(Error(ErrorCode::kUnauthorized,
                                   "this route needs a bearer token: send 'Authorization: Bearer <token>' "
                                   "(create one with 'ogns token create --role viewer')"));
      }
      auto token = ctx_->db->read([&](storage::Database& db) { return storage::TokenStore(db).verify(secret); });
      if (!token) return errorResponse(Error(ErrorCode::kUnauthorized, "unknown or revoked token"));
      req.principal = Principal{token->id, token->name, token->role};
      if (static_cast<int>(token->role) < static_cast<int>(*m.info->min_role)) {
        return errorResponse(Error(ErrorCode::kForbidden,
                                   std::string("this route needs the '") + storage::roleName(*m.info->min_role) +
                                       "' role; token '" + token->name + "' has '" + storage::roleName(token->role) + "'",
                                   {.expected = storage::roleName(*m.info->min_role), .got = storage::roleName(token->role)}));
      }
    }
    // Cacheable GETs: the same path and query on the same database content
    // give the same answer (the role was checked above; answers do not
    // depend on who asks).
    std::string cache_key;
    storage::ChangeToken token;
    if (m.info->cacheable && req.method == "GET") {
      cache_key = req.path;
      for (const auto& [k, v] : req.query) cache_key += '\n' + k + '=' + v;
      token = ctx_->db->changeToken();
      if (auto hit = ctx_->cache.find(cache_key, token)) return std::move(*hit);
    }
    Response resp;
    try {
      resp = (*m.handler)(req, m.params);
    } catch (const Error& e) {
      resp = errorResponse(e);
    }
    if (!cache_key.empty() && resp.status == 200) ctx_->cache.put(cache_key, token, resp);
    if (m.info->mutating && req.principal) {
      storage::AuditEntry a;
      a.token_id = req.principal->token_id;
      a.actor = req.principal->name;
      a.action = req.method + " " + m.info->pattern;
      a.object = req.path;
      a.status = resp.status;
      ctx_->db->with([&](storage::Database& db) { storage::AuditLog(db).append(a); });
    }
    return resp;
  } catch (const Error& e) {
    return errorResponse(e);
  } catch (const std::exception& e) {
    return internalErrorResponse(e);
  }
}

void Service::recordRequest(const std::string& method, const std::string& path, int status, double seconds) const {
  const Router::Match m = router_.find(method, path);
  ctx_->metrics.recordRequest(method, m.info ? m.info->pattern : "(unmatched)", status, seconds);
}

}  // namespace ogns::api
