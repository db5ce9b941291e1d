#include "storage/schedule_store.h"

#include <map>

#include "core/error.h"

namespace ogns::storage {

namespace {

constexpr const char* kCols =
    "id, satellite_id, run_id, start_gps, stop_gps, buffer_s, ttff_s, min_off_gap_s, receiver_power_w, "
    "ephemeris_epoch_gps, ephemeris_source, on_seconds, duty_cycle, energy_wh, status, created_by, created_at, "
    "approved_by, approved_at, uploaded_by, uploaded_at, superseded_by, superseded_at";

ScheduleRecord read(const Statement& q) {
  ScheduleRecord s;
  s.id = q.int64(0);
  s.satellite_id = q.int64(1);
  s.run_id = q.int64(2);
  s.start = Instant::fromGpsSeconds(q.real(3));
  s.stop = Instant::fromGpsSeconds(q.real(4));
  s.buffer_s = q.real(5);
  s.ttff_s = q.real(6);
  s.min_off_gap_s = q.real(7);
  s.receiver_power_w = q.real(8);
  s.ephemeris_epoch = Instant::fromGpsSeconds(q.real(9));
  s.ephemeris_source = q.text(10);
  s.on_seconds = q.real(11);
  s.duty_cycle = q.real(12);
  s.energy_wh = q.real(13);
  s.status = parseScheduleStatus(q.text(14)).value_or(ScheduleStatus::kDraft);
  s.created_by = q.text(15);
  s.created_at = q.text(16);
  s.approved_by = q.optText(17);
  s.approved_at = q.optText(18);
  s.uploaded_by = q.optText(19);
  s.uploaded_at = q.optText(20);
  s.superseded_by = q.optInt64(21);
  s.superseded_at = q.optText(22);
  return s;
}

std::optional<ReceiverCommand> parseCommand(const std::string& s) {
  for (ReceiverCommand c : {ReceiverCommand::kGpsOn, ReceiverCommand::kOdsFine, ReceiverCommand::kOdsCoarse,
                            ReceiverCommand::kGpsOff})
    if (s == receiverCommandName(c)) return c;
  return std::nullopt;
}

}  // namespace

const char* scheduleStatusName(ScheduleStatus s) {
  switch (s) {
    case ScheduleStatus::kDraft: return "draft";
    case ScheduleStatus::kApproved: return "approved";
    case ScheduleStatus::kUploaded: return "uploaded";
    case ScheduleStatus::kSuperseded: return "superseded";
  }
  return "draft";
}

std::optional<ScheduleStatus> parseScheduleStatus(const std::string& s) {
  for (ScheduleStatus x : {ScheduleStatus::kDraft, ScheduleStatus::kApproved, ScheduleStatus::kUploaded,
                           ScheduleStatus::kSuperseded})
    if (s == scheduleStatusName(x)) return x;
  return std::nullopt;
}

ScheduleRecord ScheduleStore::createDraft(std::int64_t satellite_id, std::int64_t run_id, const DutyCycleSchedule& s,
                                          const std::vector<std::vector<std::int64_t>>& flyby_ids,
                                          const std::string& created_by) {
  if (!flyby_ids.empty() && flyby_ids.size() != s.windows.size()) {
    throw Error(ErrorCode::kInvalidArgument, "flyby ids must be given for every window or for none",
                {.field = "flyby_ids", .expected = std::to_string(s.windows.size()),
                 .got = std::to_string(flyby_ids.size())});
  }
  return db_.transaction([&] {
    Statement q = db_.prepare(
        "INSERT INTO schedules(satellite_id, run_id, start_gps, stop_gps, buffer_s, ttff_s, min_off_gap_s, "
        "receiver_power_w, ephemeris_epoch_gps, ephemeris_source, on_seconds, duty_cycle, energy_wh, created_by) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
    const ScheduleParameters& p = s.parameters;
    q.bind(1, satellite_id).bind(2, run_id).bind(3, s.start.gpsSeconds()).bind(4, s.stop.gpsSeconds());
    q.bind(5, p.buffer_s).bind(6, p.ttff_s).bind(7, p.min_off_gap_s).bind(8, p.receiver_power_w);
    q.bind(9, p.ephemeris_epoch.gpsSeconds()).bind(10, p.ephemeris_source).bind(11, s.on_seconds);
    q.bind(12, s.duty_cycle).bind(13, s.energy_wh).bind(14, created_by);
    q.step();
    const std::int64_t id = q.int64(0);
    Statement w = db_.prepare(
        "INSERT INTO schedule_windows(schedule_id, idx, gps_on_gps, fine_start_gps, fine_end_gps, gps_off_gps) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    Statement wf = db_.prepare(
        "INSERT INTO schedule_window_flybys(schedule_id, window_idx, flyby_id, margin_s) VALUES (?, ?, ?, ?)");
    for (std::size_t i = 0; i < s.windows.size(); ++i) {
      const ReceiverWindow& win = s.windows[i];
      w.reset();
      w.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind(3, win.gps_on.gpsSeconds());
      w.bind(4, win.fine_start.gpsSeconds()).bind(5, win.fine_end.gpsSeconds()).bind(6, win.gps_off.gpsSeconds());
      w.run();
      if (flyby_ids.empty()) continue;
      if (flyby_ids[i].size() != win.reasons.size()) {
        throw Error(ErrorCode::kInvalidArgument, "window " + std::to_string(i) + " has " +
                                                     std::to_string(win.reasons.size()) + " reasons but " +
                                                     std::to_string(flyby_ids[i].size()) + " flyby ids",
                    {.field = "flyby_ids"});
      }
      for (std::size_t r = 0; r < win.reasons.size(); ++r) {
        wf.reset();
        wf.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind(3, flyby_ids[i][r]).bind(4, win.reasons[r].margin_s);
        wf.run();
      }
    }
    Statement c = db_.prepare(
        "INSERT INTO schedule_commands(schedule_id, seq, t_gps, command, window_idx) VALUES (?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < s.commands.size(); ++i) {
      c.reset();
      c.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind(3, s.commands[i].t.gpsSeconds());
      c.bind(4, receiverCommandName(s.commands[i].command)).bind(5, static_cast<std::int64_t>(s.commands[i].window));
      c.run();
    }
    return require(id);
  });
}

ScheduleRecord ScheduleStore::require(std::int64_t id) const {
  auto s = get(id);
  if (!s) throw Error(ErrorCode::kNotFound, "no schedule with this id", {.field = "id", .got = std::to_string(id)});
  return *s;
}

ScheduleRecord ScheduleStore::approve(std::int64_t id, const std::string& who) {
  return db_.transaction([&] {
    const ScheduleRecord s = require(id);
    if (s.status != ScheduleStatus::kDraft) {
      throw Error(ErrorCode::kConflict, std::string("only a draft can be approved; schedule ") + std::to_string(id) +
                                            " is " + scheduleStatusName(s.status),
                  {.field = "status", .expected = "draft", .got = scheduleStatusName(s.status)});
    }
    Statement q = db_.prepare(
        "UPDATE schedules SET status = 'approved', approved_by = ?, approved_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
        "WHERE id = ?");
    q.bind(1, who).bind(2, id);
    q.run();
    return require(id);
  });
}

ScheduleRecord ScheduleStore::markUploaded(std::int64_t id, const std::string& who) {
  return db_.transaction([&] {
    const ScheduleRecord s = require(id);
    if (s.status != ScheduleStatus::kApproved) {
      throw Error(ErrorCode::kConflict, std::string("only an approved schedule can be uploaded; schedule ") +
                                            std::to_string(id) + " is " + scheduleStatusName(s.status),
                  {.field = "status", .expected = "approved", .got = scheduleStatusName(s.status)});
    }
    Statement sup = db_.prepare(
        "UPDATE schedules SET status = 'superseded', superseded_by = ?, "
        "superseded_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
        "WHERE satellite_id = ? AND status = 'uploaded' AND id != ? AND start_gps < ? AND stop_gps > ?");
    sup.bind(1, id).bind(2, s.satellite_id).bind(3, id).bind(4, s.stop.gpsSeconds()).bind(5, s.start.gpsSeconds());
    sup.run();
    Statement q = db_.prepare(
        "UPDATE schedules SET status = 'uploaded', uploaded_by = ?, uploaded_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
        "WHERE id = ?");
    q.bind(1, who).bind(2, id);
    q.run();
    return require(id);
  });
}

std::optional<ScheduleRecord> ScheduleStore::get(std::int64_t id) const {
  Statement q = db_.prepare(std::string("SELECT ") + kCols + " FROM schedules WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read(q);
}

Page<ScheduleRecord> ScheduleStore::list(const PageRequest& page, std::optional<std::int64_t> satellite_id) const {
  const int limit = clampLimit(page.limit);
  Statement q = db_.prepare(std::string("SELECT ") + kCols +
                            " FROM schedules WHERE id > ? AND (? IS NULL OR satellite_id = ?) ORDER BY id LIMIT ?");
  q.bind(1, page.after_id).bind(2, satellite_id).bind(3, satellite_id).bind(4, limit + 1);
  Page<ScheduleRecord> out;
  while (q.step()) out.items.push_back(read(q));
  if (static_cast<int>(out.items.size()) > limit) {
    out.items.pop_back();
    out.next_after_id = out.items.back().id;
  }
  return out;
}

std::vector<TimedCommand> ScheduleStore::commands(std::int64_t id) const {
  Statement q = db_.prepare("SELECT t_gps, command, window_idx FROM schedule_commands WHERE schedule_id = ? ORDER BY seq");
  q.bind(1, id);
  std::vector<TimedCommand> out;
  while (q.step()) {
    const auto c = parseCommand(q.text(1));
    if (!c) throw Error(ErrorCode::kDatabase, "stored command '" + q.text(1) + "' is unknown (run 'ogns db check')");
    out.push_back({Instant::fromGpsSeconds(q.real(0)), *c, static_cast<std::size_t>(q.int64(2))});
  }
  return out;
}

std::vector<StoredWindow> ScheduleStore::windows(std::int64_t id) const {
  Statement q = db_.prepare(
      "SELECT idx, gps_on_gps, fine_start_gps, fine_end_gps, gps_off_gps FROM schedule_windows "
      "WHERE schedule_id = ? ORDER BY idx");
  q.bind(1, id);
  std::vector<StoredWindow> out;
  while (q.step()) {
    StoredWindow w;
    w.window.gps_on = Instant::fromGpsSeconds(q.real(1));
    w.window.fine_start = Instant::fromGpsSeconds(q.real(2));
    w.window.fine_end = Instant::fromGpsSeconds(q.real(3));
    w.window.gps_off = Instant::fromGpsSeconds(q.real(4));
    out.push_back(w);
  }
  Statement f = db_.prepare(
      "SELECT swf.window_idx, swf.flyby_id, swf.margin_s, f.target_id, f.rise_gps, f.set_gps, f.max_elevation_rad "
      "FROM schedule_window_flybys swf JOIN flybys f ON f.id = swf.flyby_id WHERE swf.schedule_id = ? "
      "ORDER BY swf.window_idx, f.rise_gps");
  f.bind(1, id);
  while (f.step()) {
    const auto idx = static_cast<std::size_t>(f.int64(0));
    if (idx >= out.size()) continue;
    WindowReason r;
    r.target = static_cast<std::size_t>(f.int64(3));
    r.rise = Instant::fromGpsSeconds(f.real(4));
    r.set = Instant::fromGpsSeconds(f.real(5));
    r.max_elevation_rad = f.real(6);
    r.margin_s = f.real(2);
    out[idx].window.reasons.push_back(r);
    out[idx].flyby_ids.push_back(f.int64(1));
  }
  return out;
}

}  // namespace ogns::storage
