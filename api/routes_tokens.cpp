// /v1/tokens: API token administration (admin). The secret is returned once,
// at creation.

#include "api/codecs.h"
#include "api/json_io.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/token_store.h"

namespace ogns::api {

void addTokenRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/tokens", "Create an API token (admin); the secret is shown once"};
  create.min_role = storage::Role::kAdmin;
  create.mutating = true;
  create.tag = "tokens";
  create.success_status = 201;
  create.request_schema = {{"type", "object"},
                           {"required", Json::array({"name", "role"})},
                           {"additionalProperties", false},
                           {"properties",
                            {{"name", {{"type", "string"}, {"maxLength", 100}}},
                             {"role", {{"type", "string"}, {"enum", Json::array({"viewer", "operator", "admin"})}}}}}};
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json j = parseJsonObject(req);
    rejectUnknownFields(j, {"name", "role"});
    const std::string name = requireString(j, "name", 100);
    const std::string role_text = requireString(j, "role", 20);
    const auto role = storage::parseRole(role_text);
    if (!role) throw Error(ErrorCode::kInvalidArgument, "unknown role", {.field = "role", .expected = "viewer|operator|admin", .got = role_text});
    auto t = ctx.db->with([&](storage::Database& db) { return storage::TokenStore(db).create(name, *role); });
    Json out = toJson(t.record);
    out["token"] = t.secret;
    return jsonResponse(out, 201);
  });

  RouteInfo list{"GET", "/v1/tokens", "List API tokens (admin; secrets are never shown)"};
  list.min_role = storage::Role::kAdmin;
  list.tag = "tokens";
  r.add(list, [&ctx](const Request&, const PathParams&) {
    auto tokens = ctx.db->read([&](storage::Database& db) { return storage::TokenStore(db).list(); });
    Json items = Json::array();
    for (const auto& t : tokens) items.push_back(toJson(t));
    return pageResponse(std::move(items), std::nullopt);
  });

  RouteInfo revoke{"DELETE", "/v1/tokens/{id}", "Revoke an API token (admin)"};
  revoke.min_role = storage::Role::kAdmin;
  revoke.mutating = true;
  revoke.tag = "tokens";
  revoke.success_status = 204;
  r.add(revoke, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    ctx.db->with([&](storage::Database& db) { storage::TokenStore(db).revoke(id); });
    Response resp;
    resp.status = 204;
    return resp;
  });
}

}  // namespace ogns::api
