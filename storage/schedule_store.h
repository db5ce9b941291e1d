#pragma once
// Receiver duty-cycle schedules (core/ogns/duty_cycle_schedule.h) and their
// time-tagged commands, with the operator life cycle
//   draft -> approved -> uploaded -> superseded
// recorded with who and when at each step. Only forward steps exist (a
// trigger refuses anything else); windows and commands are fixed once a
// schedule leaves draft, so what was approved is what is uploaded. Uploading
// a schedule supersedes the satellite's earlier uploaded schedules whose
// horizon overlaps it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/ogns/duty_cycle_schedule.h"
#include "storage/database.h"
#include "storage/paging.h"

namespace ogns::storage {

enum class ScheduleStatus { kDraft, kApproved, kUploaded, kSuperseded };
const char* scheduleStatusName(ScheduleStatus s);
std::optional<ScheduleStatus> parseScheduleStatus(const std::string& s);

struct ScheduleRecord {
  std::int64_t id = 0;
  std::int64_t satellite_id = 0;
  std::int64_t run_id = 0;  // the run whose flybys the schedule serves
  Instant start, stop;
  double buffer_s = 0, ttff_s = 0, min_off_gap_s = 0, receiver_power_w = 0;
  Instant ephemeris_epoch;
  std::string ephemeris_source;
  double on_seconds = 0, duty_cycle = 0, energy_wh = 0;
  ScheduleStatus status = ScheduleStatus::kDraft;
  std::string created_by, created_at;
  std::optional<std::string> approved_by, approved_at, uploaded_by, uploaded_at, superseded_at;
  std::optional<std::int64_t> superseded_by;
};

struct StoredWindow {
  ReceiverWindow window;                 // reasons: `target` holds the targets-table id, no name
  std::vector<std::int64_t> flyby_ids;   // the flybys this window serves
};

class ScheduleStore {
 public:
  explicit ScheduleStore(Database& db) : db_(db) {}

  // Stores a draft. `flyby_ids[w][r]` is the flybys-table id behind reason r
  // of window w (may be empty: then the windows carry no flyby links).
  ScheduleRecord createDraft(std::int64_t satellite_id, std::int64_t run_id, const DutyCycleSchedule& schedule,
                             const std::vector<std::vector<std::int64_t>>& flyby_ids, const std::string& created_by);
  // draft -> approved. Throws Error(kConflict) from any other status.
  ScheduleRecord approve(std::int64_t id, const std::string& who);
  // approved -> uploaded; earlier uploaded schedules of the satellite whose
  // horizon overlaps become superseded by this one.
  ScheduleRecord markUploaded(std::int64_t id, const std::string& who);

  std::optional<ScheduleRecord> get(std::int64_t id) const;
  Page<ScheduleRecord> list(const PageRequest& page, std::optional<std::int64_t> satellite_id = std::nullopt) const;
  std::vector<TimedCommand> commands(std::int64_t id) const;
  std::vector<StoredWindow> windows(std::int64_t id) const;

 private:
  ScheduleRecord require(std::int64_t id) const;
  Database& db_;
};

}  // namespace ogns::storage
