#include "storage/satellite_store.h"

#include "core/error.h"

namespace ogns::storage {

namespace {
constexpr const char* kCols =
    "id, norad_id, name, cospar_id, ttff_s, receiver_power_w, antenna, created_at, updated_at";

SatelliteRecord read(const Statement& q) {
  SatelliteRecord s;
  s.id = q.int64(0);
  s.norad_id = q.optInt64(1);
  s.name = q.text(2);
  s.cospar_id = q.optText(3);
  s.ttff_s = q.real(4);
  s.receiver_power_w = q.real(5);
  s.antenna = q.text(6);
  s.created_at = q.text(7);
  s.updated_at = q.text(8);
  return s;
}

// Maps UNIQUE/CHECK failures to user-facing errors.
template <class F>
auto mapConstraint(F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string& m = e.message();
    if (m.find("UNIQUE constraint failed: satellites.name") != std::string::npos)
      throw Error(ErrorCode::kConflict, "a satellite with this name exists", {.field = "name"});
    if (m.find("UNIQUE constraint failed: satellites.norad_id") != std::string::npos)
      throw Error(ErrorCode::kConflict, "a satellite with this NORAD id exists", {.field = "norad_id"});
    if (m.find("CHECK constraint failed") != std::string::npos)
      throw Error(ErrorCode::kInvalidArgument, "satellite field out of range: " + m);
    throw;
  }
}

Statement selectWhere(Database& db, const char* where) {
  return db.prepare(std::string("SELECT ") + kCols + " FROM satellites WHERE " + where);  // sql-constant: callers pass literal WHERE clauses
}
}  // namespace

SatelliteRecord SatelliteStore::create(const SatelliteRecord& s) {
  return mapConstraint([&] {
    Statement q = db_.prepare(std::string("INSERT INTO satellites(norad_id, name, cospar_id, ttff_s, receiver_power_w, "
                                          "antenna) VALUES (?, ?, ?, ?, ?, ?) RETURNING ") + kCols);
    q.bind(1, s.norad_id).bind(2, s.name).bind(3, s.cospar_id).bind(4, s.ttff_s).bind(5, s.receiver_power_w)
        .bind(6, s.antenna);
    q.step();
    return read(q);
  });
}

std::optional<SatelliteRecord> SatelliteStore::get(std::int64_t id) const {
  Statement q = selectWhere(db_, "id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read(q);
}

std::optional<SatelliteRecord> SatelliteStore::findByNorad(std::int64_t norad_id) const {
  Statement q = selectWhere(db_, "norad_id = ?");
  q.bind(1, norad_id);
  if (!q.step()) return std::nullopt;
  return read(q);
}

std::optional<SatelliteRecord> SatelliteStore::findByName(const std::string& name) const {
  Statement q = selectWhere(db_, "name = ?");
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  return read(q);
}

Page<SatelliteRecord> SatelliteStore::list(const PageRequest& page) const {
  const int limit = clampLimit(page.limit);
  Statement q = selectWhere(db_, "id > ? ORDER BY id LIMIT ?");
  q.bind(1, page.after_id).bind(2, limit + 1);
  Page<SatelliteRecord> out;
  while (q.step()) out.items.push_back(read(q));
  if (static_cast<int>(out.items.size()) > limit) {
    out.items.pop_back();
    out.next_after_id = out.items.back().id;
  }
  return out;
}

SatelliteRecord SatelliteStore::update(const SatelliteRecord& s) {
  return mapConstraint([&] {
    Statement q = db_.prepare(std::string("UPDATE satellites SET norad_id = ?, name = ?, cospar_id = ?, ttff_s = ?, "
                                          "receiver_power_w = ?, antenna = ?, updated_at = "
                                          "strftime('%Y-%m-%dT%H:%M:%fZ','now') WHERE id = ? RETURNING ") + kCols);
    q.bind(1, s.norad_id).bind(2, s.name).bind(3, s.cospar_id).bind(4, s.ttff_s).bind(5, s.receiver_power_w)
        .bind(6, s.antenna).bind(7, s.id);
    if (!q.step()) throw Error(ErrorCode::kNotFound, "no satellite with this id", {.field = "id", .got = std::to_string(s.id)});
    return read(q);
  });
}

}  // namespace ogns::storage
