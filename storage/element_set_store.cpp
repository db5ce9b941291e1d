#include "storage/element_set_store.h"

#include "core/error.h"
#include "storage/queries.h"

namespace ogns::storage {

namespace {

// Column order of queries::kLatestElementSetBefore / kElementSetHistory.
StoredElementSet read(const Statement& q) {
  StoredElementSet s;
  sgp4::MeanElements& e = s.elements;
  s.id = q.int64(0);
  s.file_id = q.int64(1);
  e.catalog_number = q.int64(2);
  e.epoch_jd = q.real(3);
  e.epoch_jd_frac = q.real(4);
  const std::string cls = q.text(5);
  e.classification = cls.empty() ? 'U' : cls[0];
  e.international_designator = q.text(6);
  e.object_name = q.text(7);
  e.mean_motion_rev_per_day = q.real(8);
  e.eccentricity = q.real(9);
  e.inclination_deg = q.real(10);
  e.raan_deg = q.real(11);
  e.arg_perigee_deg = q.real(12);
  e.mean_anomaly_deg = q.real(13);
  e.bstar_per_earth_radius = q.real(14);
  e.mean_motion_dot = q.real(15);
  e.mean_motion_ddot = q.real(16);
  e.ephemeris_type = static_cast<int>(q.int64(17));
  e.element_set_number = static_cast<int>(q.int64(18));
  e.revolution_number = q.int64(19);
  s.syntax = q.text(20);
  s.line1 = q.optText(21);
  s.line2 = q.optText(22);
  return s;
}

}  // namespace

bool ElementSetStore::insert(std::int64_t file_id, const sgp4::MeanElements& e, const char* syntax,
                             const std::string* line1, const std::string* line2) {
  if (!insert_.prepared()) {
    insert_ = db_.prepare(
        "INSERT INTO element_sets(file_id, norad_id, epoch_gps, epoch_jd, epoch_jd_frac, classification, "
        "international_designator, object_name, mean_motion_rev_per_day, eccentricity, inclination_deg, raan_deg, "
        "arg_perigee_deg, mean_anomaly_deg, bstar_per_earth_radius, mean_motion_dot, mean_motion_ddot, "
        "ephemeris_type, element_set_number, revolution_number, syntax, line1, line2) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
        "ON CONFLICT(norad_id, epoch_gps) DO NOTHING");
  }
  insert_.reset();
  int c = 0;
  auto b = [&](auto v) { insert_.bind(++c, v); };
  b(file_id), b(e.catalog_number), b(e.epoch().gpsSeconds()), b(e.epoch_jd), b(e.epoch_jd_frac);
  b(std::string(1, e.classification)), b(e.international_designator), b(e.object_name);
  b(e.mean_motion_rev_per_day), b(e.eccentricity), b(e.inclination_deg), b(e.raan_deg), b(e.arg_perigee_deg);
  b(e.mean_anomaly_deg), b(e.bstar_per_earth_radius), b(e.mean_motion_dot), b(e.mean_motion_ddot);
  b(e.ephemeris_type), b(e.element_set_number), b(e.revolution_number), b(syntax);
  b(line1 ? std::optional<std::string>(*line1) : std::nullopt);
  b(line2 ? std::optional<std::string>(*line2) : std::nullopt);
  insert_.run();
  return db_.changes() == 1;
}

std::optional<StoredElementSet> ElementSetStore::latestBefore(std::int64_t norad_id, const Instant& t) const {
  Statement q = db_.prepare(queries::kLatestElementSetBefore);
  q.bind(1, norad_id).bind(2, t.gpsSeconds());
  if (!q.step()) return std::nullopt;
  return read(q);
}

std::optional<StoredElementSet> ElementSetStore::latestForSatellite(std::int64_t satellite_id, const Instant& t) const {
  Statement s = db_.prepare("SELECT norad_id FROM satellites WHERE id = ?");
  s.bind(1, satellite_id);
  if (!s.step()) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "satellite_id"});
  if (s.isNull(0)) {
    throw Error(ErrorCode::kUnprocessable, "the satellite has no NORAD id, so no element set can be found for it "
                                           "(set norad_id with PATCH /v1/satellites/{id})", {.field = "norad_id"});
  }
  return latestBefore(s.int64(0), t);
}

std::vector<StoredElementSet> ElementSetStore::history(std::int64_t norad_id, const Instant& t0,
                                                       const Instant& t1) const {
  Statement q = db_.prepare(queries::kElementSetHistory);
  q.bind(1, norad_id).bind(2, t0.gpsSeconds()).bind(3, t1.gpsSeconds());
  std::vector<StoredElementSet> out;
  while (q.step()) out.push_back(read(q));
  return out;
}

Page<StoredElementSet> ElementSetStore::list(std::int64_t norad_id, const PageRequest& page) const {
  const int limit = clampLimit(page.limit);
  Statement q = db_.prepare(queries::kElementSetsOfObject);
  q.bind(1, norad_id).bind(2, page.after_id).bind(3, limit + 1);
  Page<StoredElementSet> out;
  while (q.step()) out.items.push_back(read(q));
  if (static_cast<int>(out.items.size()) > limit) {
    out.items.pop_back();
    out.next_after_id = out.items.back().id;
  }
  return out;
}

std::int64_t ElementSetStore::count() const {
  Statement q = db_.prepare("SELECT count(*) FROM element_sets");
  q.step();
  return q.int64(0);
}

}  // namespace ogns::storage
