#pragma once
// Ground stations (issue 16): the sites schedules are uploaded from, each
// with its elevation mask (contact = the satellite above the mask).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.h"
#include "storage/paging.h"

namespace ogns::storage {

struct GroundStationRecord {
  std::int64_t id = 0;
  std::string name;
  double lat_deg = 0.0;            // geodetic latitude, WGS-84
  double lon_deg = 0.0;            // longitude, (-180, 180]
  double height_m = 0.0;           // above the ellipsoid
  double min_elevation_deg = 5.0;  // elevation mask of a contact
  std::string created_at, updated_at;
};

class GroundStationStore {
 public:
  explicit GroundStationStore(Database& db) : db_(db) {}
  GroundStationRecord create(const GroundStationRecord& s);  // kConflict on duplicate name
  std::optional<GroundStationRecord> get(std::int64_t id) const;
  std::optional<GroundStationRecord> findByName(const std::string& name) const;
  Page<GroundStationRecord> list(const PageRequest& page) const;
  GroundStationRecord update(const GroundStationRecord& s);
  void remove(std::int64_t id);  // kNotFound when absent; kConflict when a schedule uploads through it

 private:
  Database& db_;
};

// The imaging part of a schedule (migration 10): JSON text from api/.
struct ScheduleImagingRecord {
  std::int64_t schedule_id = 0;
  std::string config_json, plan_json, contacts_json;
  std::optional<double> first_command_gps;
  std::optional<double> uplink_deadline_gps;
  std::optional<std::int64_t> uplink_station_id;
  bool uplink_ok = false;
  std::string uplink_note;
  std::string aem_text;  // CCSDS AEM 1.0
};

struct AttitudeCommandRecord {
  double t_gps = 0.0;
  std::string command;              // REST | SLEW | HOLD | TRACK
  std::optional<std::int64_t> target_id;
  double duration_s = 0.0;
  double q_w = 1.0, q_x = 0.0, q_y = 0.0, q_z = 0.0;  // q_BN scalar first
};

class ScheduleImagingStore {
 public:
  explicit ScheduleImagingStore(Database& db) : db_(db) {}
  void insert(const ScheduleImagingRecord& r, const std::vector<AttitudeCommandRecord>& commands);
  std::optional<ScheduleImagingRecord> get(std::int64_t schedule_id) const;
  std::vector<AttitudeCommandRecord> commands(std::int64_t schedule_id) const;

 private:
  Database& db_;
};

}  // namespace ogns::storage
