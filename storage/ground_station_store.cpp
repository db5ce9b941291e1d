#include "storage/ground_station_store.h"

#include "core/error.h"

namespace ogns::storage {

namespace {
constexpr const char* kCols = "id, name, lat_deg, lon_deg, height_m, min_elevation_deg, created_at, updated_at";

GroundStationRecord read(const Statement& q) {
  GroundStationRecord s;
  s.id = q.int64(0);
  s.name = q.text(1);
  s.lat_deg = q.real(2);
  s.lon_deg = q.real(3);
  s.height_m = q.real(4);
  s.min_elevation_deg = q.real(5);
  s.created_at = q.text(6);
  s.updated_at = q.text(7);
  return s;
}

template <class F>
auto mapConstraint(F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string& m = e.message();
    if (m.find("UNIQUE constraint failed: ground_stations.name") != std::string::npos)
      throw Error(ErrorCode::kConflict, "a ground station with this name exists", {.field = "name"});
    if (m.find("CHECK constraint failed") != std::string::npos)
      throw Error(ErrorCode::kInvalidArgument, "ground station field out of range: " + m);
    if (m.find("FOREIGN KEY constraint failed") != std::string::npos)
      throw Error(ErrorCode::kConflict, "a schedule's uplink goes through this ground station");
    throw;
  }
}
}  // namespace

GroundStationRecord GroundStationStore::create(const GroundStationRecord& s) {
  return mapConstraint([&] {
    Statement q = db_.prepare(std::string("INSERT INTO ground_stations(name, lat_deg, lon_deg, height_m, min_elevation_deg) "
                                          "VALUES (?, ?, ?, ?, ?) RETURNING ") + kCols);
    q.bind(1, s.name).bind(2, s.lat_deg).bind(3, s.lon_deg).bind(4, s.height_m).bind(5, s.min_elevation_deg);
    q.step();
    return read(q);
  });
}

std::optional<GroundStationRecord> GroundStationStore::get(std::int64_t id) const {
  Statement q = db_.prepare(std::string("SELECT ") + kCols + " FROM ground_stations WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read(q);
}

std::optional<GroundStationRecord> GroundStationStore::findByName(const std::string& name) const {
  Statement q = db_.prepare(std::string("SELECT ") + kCols + " FROM ground_stations WHERE name = ?");
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  return read(q);
}

Page<GroundStationRecord> GroundStationStore::list(const PageRequest& page) const {
  const int limit = clampLimit(page.limit);
  Statement q = db_.prepare(std::string("SELECT ") + kCols + " FROM ground_stations WHERE id > ? ORDER BY id LIMIT ?");
  q.bind(1, page.after_id).bind(2, limit + 1);
  Page<GroundStationRecord> out;
  while (q.step()) out.items.push_back(read(q));
  if (static_cast<int>(out.items.size()) > limit) {
    out.items.pop_back();
    out.next_after_id = out.items.back().id;
  }
  return out;
}

GroundStationRecord GroundStationStore::update(const GroundStationRecord& s) {
  return mapConstraint([&] {
    Statement q = db_.prepare(std::string("UPDATE ground_stations SET name = ?, lat_deg = ?, lon_deg = ?, height_m = ?, "
                                          "min_elevation_deg = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
                                          "WHERE id = ? RETURNING ") + kCols);
    q.bind(1, s.name).bind(2, s.lat_deg).bind(3, s.lon_deg).bind(4, s.height_m).bind(5, s.min_elevation_deg).bind(6, s.id);
    if (!q.step()) throw Error(ErrorCode::kNotFound, "no ground station with this id", {.field = "id", .got = std::to_string(s.id)});
    return read(q);
  });
}

void GroundStationStore::remove(std::int64_t id) {
  mapConstraint([&] {
    db_.prepare("DELETE FROM ground_stations WHERE id = ?").bind(1, id).run();
    return 0;
  });
  if (db_.changes() == 0) throw Error(ErrorCode::kNotFound, "no ground station with this id", {.field = "id", .got = std::to_string(id)});
}

void ScheduleImagingStore::insert(const ScheduleImagingRecord& r, const std::vector<AttitudeCommandRecord>& commands) {
  Statement q = db_.prepare(
      "INSERT INTO schedule_imaging(schedule_id, config_json, plan_json, contacts_json, first_command_gps, "
      "uplink_deadline_gps, uplink_station_id, uplink_ok, uplink_note, aem_text) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  q.bind(1, r.schedule_id).bind(2, r.config_json).bind(3, r.plan_json).bind(4, r.contacts_json)
      .bind(5, r.first_command_gps).bind(6, r.uplink_deadline_gps).bind(7, r.uplink_station_id)
      .bind(8, static_cast<std::int64_t>(r.uplink_ok ? 1 : 0)).bind(9, r.uplink_note).bind(10, r.aem_text);
  q.run();
  Statement c = db_.prepare(
      "INSERT INTO schedule_attitude_commands(schedule_id, seq, t_gps, command, target_id, duration_s, q_w, q_x, q_y, q_z) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  std::int64_t seq = 0;
  for (const AttitudeCommandRecord& a : commands) {
    c.reset();
    c.bind(1, r.schedule_id).bind(2, seq++).bind(3, a.t_gps).bind(4, a.command).bind(5, a.target_id)
        .bind(6, a.duration_s).bind(7, a.q_w).bind(8, a.q_x).bind(9, a.q_y).bind(10, a.q_z);
    c.run();
  }
}

std::optional<ScheduleImagingRecord> ScheduleImagingStore::get(std::int64_t schedule_id) const {
  Statement q = db_.prepare(
      "SELECT schedule_id, config_json, plan_json, contacts_json, first_command_gps, uplink_deadline_gps, "
      "uplink_station_id, uplink_ok, uplink_note, aem_text FROM schedule_imaging WHERE schedule_id = ?");
  q.bind(1, schedule_id);
  if (!q.step()) return std::nullopt;
  ScheduleImagingRecord r;
  r.schedule_id = q.int64(0);
  r.config_json = q.text(1);
  r.plan_json = q.text(2);
  r.contacts_json = q.text(3);
  r.first_command_gps = q.optReal(4);
  r.uplink_deadline_gps = q.optReal(5);
  r.uplink_station_id = q.optInt64(6);
  r.uplink_ok = q.int64(7) != 0;
  r.uplink_note = q.text(8);
  r.aem_text = q.text(9);
  return r;
}

std::vector<AttitudeCommandRecord> ScheduleImagingStore::commands(std::int64_t schedule_id) const {
  Statement q = db_.prepare(
      "SELECT t_gps, command, target_id, duration_s, q_w, q_x, q_y, q_z FROM schedule_attitude_commands "
      "WHERE schedule_id = ? ORDER BY seq");
  q.bind(1, schedule_id);
  std::vector<AttitudeCommandRecord> out;
  while (q.step()) {
    AttitudeCommandRecord a;
    a.t_gps = q.real(0);
    a.command = q.text(1);
    a.target_id = q.optInt64(2);
    a.duration_s = q.real(3);
    a.q_w = q.real(4);
    a.q_x = q.real(5);
    a.q_y = q.real(6);
    a.q_z = q.real(7);
    out.push_back(a);
  }
  return out;
}

}  // namespace ogns::storage
