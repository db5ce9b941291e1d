// /v1/satellites: the satellites operators manage.

#include "api/codecs.h"
#include "api/json_io.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/satellite_store.h"

namespace ogns::api {

namespace {

const Json kSatelliteSchema = {
    {"type", "object"},
    {"required", Json::array({"name"})},
    {"additionalProperties", false},
    {"properties",
     {{"name", {{"type", "string"}, {"maxLength", 100}}},
      {"norad_id", {{"type", "integer"}, {"minimum", 1}, {"maximum", 999999999}, {"nullable", true}}},
      {"cospar_id", {{"type", "string"}, {"maxLength", 20}, {"nullable", true}}},
      {"ttff_s", {{"type", "number"}, {"minimum", 0}, {"maximum", 3600}}},
      {"receiver_power_w", {{"type", "number"}, {"minimum", 0}, {"maximum", 100}}},
      {"antenna", {{"type", "string"}, {"maxLength", 100}}}}}};

void applyFields(const Json& j, storage::SatelliteRecord& s, bool create) {
  rejectUnknownFields(j, {"name", "norad_id", "cospar_id", "ttff_s", "receiver_power_w", "antenna"});
  if (create) {
    s.name = requireString(j, "name", 100);
  } else if (auto v = optionalString(j, "name", 100)) {
    s.name = *v;
  }
  if (j.contains("norad_id"))
    s.norad_id = explicitNull(j, "norad_id") ? std::nullopt : optionalInteger(j, "norad_id", 1, 999999999);
  if (j.contains("cospar_id"))
    s.cospar_id = explicitNull(j, "cospar_id") ? std::nullopt : optionalString(j, "cospar_id", 20);
  if (auto v = optionalNumber(j, "ttff_s", 0, 3600)) s.ttff_s = *v;
  if (auto v = optionalNumber(j, "receiver_power_w", 0, 100)) s.receiver_power_w = *v;
  if (auto v = optionalString(j, "antenna", 100)) s.antenna = *v;
}

}  // namespace

void addSatelliteRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/satellites", "Register a satellite (operator)"};
  create.min_role = storage::Role::kOperator;
  create.mutating = true;
  create.tag = "satellites";
  create.request_schema = kSatelliteSchema;
  create.success_status = 201;
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json j = parseJsonObject(req);
    storage::SatelliteRecord s;
    applyFields(j, s, true);
    auto out = ctx.db->with([&](storage::Database& db) { return storage::SatelliteStore(db).create(s); });
    return jsonResponse(toJson(out), 201);
  });

  RouteInfo list{"GET", "/v1/satellites", "List satellites"};
  list.tag = "satellites";
  list.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    auto p = ctx.db->read([&](storage::Database& db) { return storage::SatelliteStore(db).list({pp.after_id, pp.limit}); });
    Json items = Json::array();
    for (const auto& s : p.items) items.push_back(toJson(s));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/satellites/{id}", "Show a satellite"};
  show.tag = "satellites";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    auto s = ctx.db->read([&](storage::Database& db) { return storage::SatelliteStore(db).get(id); });
    if (!s) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "id", .got = pp.at("id")});
    return jsonResponse(toJson(*s));
  });

  RouteInfo update{"PATCH", "/v1/satellites/{id}", "Update a satellite's fields (operator)"};
  update.min_role = storage::Role::kOperator;
  update.mutating = true;
  update.tag = "satellites";
  Json patch_schema = kSatelliteSchema;
  patch_schema.erase("required");
  update.request_schema = patch_schema;
  r.add(update, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const Json j = parseJsonObject(req);
    auto out = ctx.db->with([&](storage::Database& db) {
      return db.transaction([&] {
        storage::SatelliteStore store(db);
        auto s = store.get(id);
        if (!s) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "id", .got = pp.at("id")});
        applyFields(j, *s, false);
        return store.update(*s);
      });
    });
    return jsonResponse(toJson(out));
  });
}

}  // namespace ogns::api
