// /v1/targets: ground targets for flyby prediction and planning.

#include "api/codecs.h"
#include "api/json_io.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/target_store.h"

namespace ogns::api {

namespace {

const Json kTargetSchema = {
    {"type", "object"},
    {"required", Json::array({"name", "lat_deg", "lon_deg"})},
    {"additionalProperties", false},
    {"properties",
     {{"name", {{"type", "string"}, {"maxLength", 100}}},
      {"lat_deg", {{"type", "number"}, {"minimum", -90}, {"maximum", 90}}},
      {"lon_deg", {{"type", "number"}, {"minimum", -180}, {"maximum", 180}}},
      {"height_m", {{"type", "number"}, {"minimum", -500}, {"maximum", 9000}}},
      {"min_elevation_deg", {{"type", "number"}, {"minimum", 0}, {"maximum", 90}}},
      {"min_sun_elevation_deg", {{"type", "number"}, {"minimum", -90}, {"maximum", 90}, {"nullable", true}}}}}};

double normaliseLon(double lon) { return lon <= -180.0 ? lon + 360.0 : lon; }

void applyFields(const Json& j, storage::TargetRecord& t, bool create) {
  rejectUnknownFields(j, {"name", "lat_deg", "lon_deg", "height_m", "min_elevation_deg", "min_sun_elevation_deg"});
  if (create) {
    t.name = requireString(j, "name", 100);
    t.lat_deg = requireNumber(j, "lat_deg", -90, 90);
    t.lon_deg = normaliseLon(requireNumber(j, "lon_deg", -180, 180));
  } else {
    if (auto v = optionalString(j, "name", 100)) t.name = *v;
    if (auto v = optionalNumber(j, "lat_deg", -90, 90)) t.lat_deg = *v;
    if (auto v = optionalNumber(j, "lon_deg", -180, 180)) t.lon_deg = normaliseLon(*v);
  }
  if (auto v = optionalNumber(j, "height_m", -500, 9000)) t.height_m = *v;
  if (auto v = optionalNumber(j, "min_elevation_deg", 0, 90)) t.min_elevation_deg = *v;
  if (j.contains("min_sun_elevation_deg")) {
    t.min_sun_elevation_deg =
        explicitNull(j, "min_sun_elevation_deg") ? std::nullopt : optionalNumber(j, "min_sun_elevation_deg", -90, 90);
  }
}

storage::TargetRecord mustGet(storage::Database& db, std::int64_t id, const std::string& text) {
  auto t = storage::TargetStore(db).get(id);
  if (!t) throw Error(ErrorCode::kNotFound, "no target with this id", {.field = "id", .got = text});
  return *t;
}

}  // namespace

void addTargetRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/targets", "Create a target (operator)"};
  create.min_role = storage::Role::kOperator;
  create.mutating = true;
  create.tag = "targets";
  create.request_schema = kTargetSchema;
  create.success_status = 201;
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json j = parseJsonObject(req);
    storage::TargetRecord t;
    applyFields(j, t, true);
    auto out = ctx.db->with([&](storage::Database& db) { return storage::TargetStore(db).create(t); });
    return jsonResponse(toJson(out), 201);
  });

  RouteInfo list{"GET", "/v1/targets", "List targets"};
  list.tag = "targets";
  list.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    auto p = ctx.db->read([&](storage::Database& db) { return storage::TargetStore(db).list({pp.after_id, pp.limit}); });
    Json items = Json::array();
    for (const auto& t : p.items) items.push_back(toJson(t));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/targets/{id}", "Show a target"};
  show.tag = "targets";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return jsonResponse(toJson(ctx.db->read([&](storage::Database& db) { return mustGet(db, id, pp.at("id")); })));
  });

  RouteInfo update{"PATCH", "/v1/targets/{id}", "Update a target (operator)"};
  update.min_role = storage::Role::kOperator;
  update.mutating = true;
  update.tag = "targets";
  Json patch_schema = kTargetSchema;
  patch_schema.erase("required");
  update.request_schema = patch_schema;
  r.add(update, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const Json j = parseJsonObject(req);
    auto out = ctx.db->with([&](storage::Database& db) {
      return db.transaction([&] {
        storage::TargetRecord t = mustGet(db, id, pp.at("id"));
        applyFields(j, t, false);
        return storage::TargetStore(db).update(t);
      });
    });
    return jsonResponse(toJson(out));
  });

  RouteInfo remove{"DELETE", "/v1/targets/{id}", "Delete a target (operator)"};
  remove.min_role = storage::Role::kOperator;
  remove.mutating = true;
  remove.tag = "targets";
  remove.success_status = 204;
  r.add(remove, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    ctx.db->with([&](storage::Database& db) { storage::TargetStore(db).remove(id); });
    Response resp;
    resp.status = 204;
    resp.content_type = "application/json";
    return resp;
  });
}

}  // namespace ogns::api
