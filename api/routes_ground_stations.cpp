// /v1/ground-stations: the sites schedules are uploaded from (issue 16),
// each with its elevation mask. Contacts (passes above the mask) come from
// the exact event search (core/flyby/exact_predictor.h); schedules with an
// `imaging` block name their stations and get an upload deadline.
//
//   POST   /v1/ground-stations        {name, lat_deg, lon_deg, height_m, min_elevation_deg} -> 201
//   GET    /v1/ground-stations        paged
//   GET    /v1/ground-stations/{id}
//   PATCH  /v1/ground-stations/{id}
//   DELETE /v1/ground-stations/{id}   409 while a schedule's uplink goes through it
//   GET    /v1/ground-stations/{id}/contacts?satellite=&start=&end=&source=sgp4|od&run=

#include "api/json_io.h"
#include "api/planning_service.h"
#include "api/resolve_service.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/ground_station_store.h"

namespace ogns::api {

namespace {

const Json kStationSchema = {
    {"type", "object"},
    {"required", Json::array({"name", "lat_deg", "lon_deg"})},
    {"additionalProperties", false},
    {"properties",
     {{"name", {{"type", "string"}, {"maxLength", 100}}},
      {"lat_deg", {{"type", "number"}, {"minimum", -90}, {"maximum", 90}}},
      {"lon_deg", {{"type", "number"}, {"minimum", -180}, {"maximum", 180}}},
      {"height_m", {{"type", "number"}, {"minimum", -500}, {"maximum", 9000}}},
      {"min_elevation_deg", {{"type", "number"}, {"minimum", 0}, {"maximum", 90},
                             {"description", "elevation mask of a contact [deg], default 5"}}}}}};

double normaliseLon(double lon) { return lon <= -180.0 ? lon + 360.0 : lon; }

void applyFields(const Json& j, storage::GroundStationRecord& s, bool create) {
  rejectUnknownFields(j, {"name", "lat_deg", "lon_deg", "height_m", "min_elevation_deg"});
  if (create) {
    s.name = requireString(j, "name", 100);
    s.lat_deg = requireNumber(j, "lat_deg", -90, 90);
    s.lon_deg = normaliseLon(requireNumber(j, "lon_deg", -180, 180));
  } else {
    if (auto v = optionalString(j, "name", 100)) s.name = *v;
    if (auto v = optionalNumber(j, "lat_deg", -90, 90)) s.lat_deg = *v;
    if (auto v = optionalNumber(j, "lon_deg", -180, 180)) s.lon_deg = normaliseLon(*v);
  }
  if (auto v = optionalNumber(j, "height_m", -500, 9000)) s.height_m = *v;
  if (auto v = optionalNumber(j, "min_elevation_deg", 0, 90)) s.min_elevation_deg = *v;
}

storage::GroundStationRecord mustGet(storage::Database& db, std::int64_t id, const std::string& text) {
  auto s = storage::GroundStationStore(db).get(id);
  if (!s) throw Error(ErrorCode::kNotFound, "no ground station with this id", {.field = "id", .got = text});
  return *s;
}

}  // namespace

void addGroundStationRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo create{"POST", "/v1/ground-stations", "Create a ground station (operator)"};
  create.min_role = storage::Role::kOperator;
  create.mutating = true;
  create.tag = "ground-stations";
  create.request_schema = kStationSchema;
  create.success_status = 201;
  r.add(create, [&ctx](const Request& req, const PathParams&) {
    const Json j = parseJsonObject(req);
    storage::GroundStationRecord s;
    applyFields(j, s, true);
    auto out = ctx.db->with([&](storage::Database& db) { return storage::GroundStationStore(db).create(s); });
    Response resp = jsonResponse(toJson(out), 201);
    resp.headers.emplace_back("Location", "/v1/ground-stations/" + std::to_string(out.id));
    return resp;
  });

  RouteInfo list{"GET", "/v1/ground-stations", "List ground stations"};
  list.tag = "ground-stations";
  list.query = {{"after", "page cursor", "integer"}, {"limit", "1..1000", "integer"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    auto p = ctx.db->read([&](storage::Database& db) { return storage::GroundStationStore(db).list({pp.after_id, pp.limit}); });
    Json items = Json::array();
    for (const auto& s : p.items) items.push_back(toJson(s));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/ground-stations/{id}", "Show a ground station"};
  show.tag = "ground-stations";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return jsonResponse(toJson(ctx.db->read([&](storage::Database& db) { return mustGet(db, id, pp.at("id")); })));
  });

  RouteInfo update{"PATCH", "/v1/ground-stations/{id}", "Update a ground station (operator)"};
  update.min_role = storage::Role::kOperator;
  update.mutating = true;
  update.tag = "ground-stations";
  Json patch_schema = kStationSchema;
  patch_schema.erase("required");
  update.request_schema = patch_schema;
  r.add(update, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    const Json j = parseJsonObject(req);
    auto out = ctx.db->with([&](storage::Database& db) {
      return db.transaction([&] {
        storage::GroundStationRecord s = mustGet(db, id, pp.at("id"));
        applyFields(j, s, false);
        return storage::GroundStationStore(db).update(s);
      });
    });
    return jsonResponse(toJson(out));
  });

  RouteInfo remove{"DELETE", "/v1/ground-stations/{id}", "Delete a ground station (operator)"};
  remove.min_role = storage::Role::kOperator;
  remove.mutating = true;
  remove.tag = "ground-stations";
  remove.success_status = 204;
  r.add(remove, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    ctx.db->with([&](storage::Database& db) { storage::GroundStationStore(db).remove(id); });
    Response resp;
    resp.status = 204;
    resp.content_type = "application/json";
    return resp;
  });

  RouteInfo contacts{"GET", "/v1/ground-stations/{id}/contacts",
                     "Contact windows of a satellite over the station (above its elevation mask)"};
  contacts.tag = "ground-stations";
  contacts.cacheable = true;
  contacts.query = {{"satellite", "satellite id, name or NORAD id"}, {"start", "ISO 8601 UTC"}, {"end", "ISO 8601 UTC"},
                    {"source", "sgp4 (default) | od"}, {"run", "OD run id", "integer"}};
  r.add(contacts, [&ctx](const Request& req, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    return ctx.db->read([&](storage::Database& db) {
      const storage::GroundStationRecord s = mustGet(db, id, pp.at("id"));
      std::map<std::string, std::string> q = req.query;
      return jsonResponse(stationContactsJson(db, s, q));
    });
  });
}

}  // namespace ogns::api
