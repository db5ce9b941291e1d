#include "storage/precise_store.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "storage/queries.h"

namespace ogns::storage {

namespace {

void bindState(Statement& q, int c, const TimedStateItrf& s) {
  q.bind(c, s.s.r_m.x()).bind(c + 1, s.s.r_m.y()).bind(c + 2, s.s.r_m.z());
  if (s.has_velocity) {
    q.bind(c + 3, s.s.v_mps.x()).bind(c + 4, s.s.v_mps.y()).bind(c + 5, s.s.v_mps.z());
  } else {
    q.bindNull(c + 3).bindNull(c + 4).bindNull(c + 5);
  }
}

TimedStateItrf readState(const Statement& q, int ct, int c) {
  TimedStateItrf s;
  s.t = Instant::fromGpsSeconds(q.real(ct));
  s.s.r_m = {q.real(c), q.real(c + 1), q.real(c + 2)};
  s.has_velocity = !q.isNull(c + 3);
  if (s.has_velocity) s.s.v_mps = {q.real(c + 3), q.real(c + 4), q.real(c + 5)};
  return s;
}

SatelliteId parseSat(const std::string& text) {
  SatelliteId id;
  if (!SatelliteId::parse(text, &id)) {
    throw Error(ErrorCode::kDatabase, "stored satellite id '" + text + "' is not valid (run 'ogns db check')");
  }
  return id;
}

}  // namespace

const char* clockSourceName(ClockSource s) { return s == ClockSource::kSp3 ? "sp3" : "clock"; }

PreciseEphemeris PreciseWindow::ephemeris() const { return PreciseEphemeris(orbit, sp3_clock, clock_file); }

bool PreciseStore::insertOrbit(std::int64_t file_id, const SatelliteId& sat, const TimedStateItrf& s) {
  if (!orbit_.prepared()) {
    orbit_ = db_.prepare(
        "INSERT INTO precise_orbit_samples(file_id, sat, t_gps, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(sat, t_gps) DO NOTHING");
  }
  orbit_.reset();
  orbit_.bind(1, file_id).bind(2, sat.toString()).bind(3, s.t.gpsSeconds());
  bindState(orbit_, 4, s);
  orbit_.run();
  return db_.changes() == 1;
}

bool PreciseStore::insertClock(std::int64_t file_id, ClockSource source, const SatelliteId& sat,
                               const ClockSample& c) {
  if (!clock_.prepared()) {
    clock_ = db_.prepare(
        "INSERT INTO precise_clock_samples(file_id, source, sat, t_gps, bias_s, drift_sps) VALUES (?, ?, ?, ?, ?, ?) "
        "ON CONFLICT(source, sat, t_gps) DO NOTHING");
  }
  clock_.reset();
  clock_.bind(1, file_id).bind(2, clockSourceName(source)).bind(3, sat.toString()).bind(4, c.t.gpsSeconds());
  clock_.bind(5, c.bias_s);
  if (c.has_drift) clock_.bind(6, c.drift_sps); else clock_.bindNull(6);
  clock_.run();
  return db_.changes() == 1;
}

void PreciseStore::setFileInfo(std::int64_t file_id, const PreciseFileInfo& info) {
  Statement q = db_.prepare(
      "INSERT INTO precise_file_info(file_id, interval_s, coordinate_system, agency) VALUES (?, ?, ?, ?)");
  q.bind(1, file_id).bind(2, info.interval_s).bind(3, info.coordinate_system).bind(4, info.agency);
  q.run();
}

PreciseWindow PreciseStore::loadWindow(const Instant& t0, const Instant& t1, const OrbitInterpolationOptions& oo,
                                       const ClockInterpolationOptions& co) const {
  PreciseWindow w{PreciseOrbit(oo), PreciseClock(co), std::nullopt, {}};
  {
    Statement q = db_.prepare(queries::kPreciseOrbitInWindow);
    q.bind(1, t0.gpsSeconds()).bind(2, t1.gpsSeconds());
    std::string last_text;
    SatelliteId sat;
    while (q.step()) {
      const std::string text = q.text(1);
      if (text != last_text) {
        sat = parseSat(text);
        last_text = text;
      }
      w.orbit.add(sat, readState(q, 2, 3));
      w.file_ids.insert(q.int64(0));
    }
  }
  for (ClockSource source : {ClockSource::kSp3, ClockSource::kClockFile}) {
    Statement q = db_.prepare(queries::kPreciseClockInWindow);
    q.bind(1, clockSourceName(source)).bind(2, t0.gpsSeconds()).bind(3, t1.gpsSeconds());
    PreciseClock clock(co);
    bool any = false;
    while (q.step()) {
      ClockSample c;
      c.t = Instant::fromGpsSeconds(q.real(2));
      c.bias_s = q.real(3);
      c.has_drift = !q.isNull(4);
      if (c.has_drift) c.drift_sps = q.real(4);
      clock.add(parseSat(q.text(1)), c);
      w.file_ids.insert(q.int64(0));
      any = true;
    }
    if (source == ClockSource::kSp3) {
      w.sp3_clock = std::move(clock);
    } else if (any) {
      w.clock_file = std::move(clock);
    }
  }
  // Nominal intervals: the shortest declared by the files used (SP3 header
  // epoch interval; RINEX clock: the AS sample spacing recorded at ingest).
  // Without one the core classes use the smallest spacing.
  auto minInterval = [&](const char* sql) {
    Statement q = db_.prepare(sql);  // sql-constant: the literals below
    q.bind(1, t0.gpsSeconds()).bind(2, t1.gpsSeconds());
    return q.step() && !q.isNull(0) ? q.real(0) : 0.0;
  };
  if (!w.file_ids.empty()) {
    const double orbit_interval = minInterval(
        "SELECT min(interval_s) FROM precise_file_info WHERE interval_s > 0 AND file_id IN "
        "(SELECT DISTINCT file_id FROM precise_orbit_samples WHERE t_gps >= ? AND t_gps <= ?)");
    if (orbit_interval > 0) {
      w.orbit.setNominalInterval(orbit_interval);
      w.sp3_clock.setNominalInterval(orbit_interval);
    }
    const double clock_interval = minInterval(
        "SELECT min(interval_s) FROM precise_file_info WHERE interval_s > 0 AND file_id IN "
        "(SELECT DISTINCT file_id FROM precise_clock_samples WHERE source = 'clock' AND t_gps >= ? AND t_gps <= ?)");
    if (w.clock_file && clock_interval > 0) w.clock_file->setNominalInterval(clock_interval);
  }
  return w;
}

std::int64_t PreciseStore::orbitCount() const {
  Statement q = db_.prepare("SELECT count(*) FROM precise_orbit_samples");
  q.step();
  return q.int64(0);
}

std::int64_t PreciseStore::clockCount(ClockSource source) const {
  Statement q = db_.prepare("SELECT count(*) FROM precise_clock_samples WHERE source = ?");
  q.bind(1, clockSourceName(source));
  q.step();
  return q.int64(0);
}

// --- TruthStore ----------------------------------------------------------------
bool TruthStore::insert(std::int64_t satellite_id, std::int64_t file_id, const TimedStateItrf& s) {
  if (!insert_.prepared()) {
    insert_ = db_.prepare(
        "INSERT INTO truth_states(satellite_id, file_id, t_gps, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(satellite_id, t_gps) DO NOTHING");
  }
  insert_.reset();
  insert_.bind(1, satellite_id).bind(2, file_id).bind(3, s.t.gpsSeconds());
  bindState(insert_, 4, s);
  insert_.run();
  return db_.changes() == 1;
}

TruthStore::Window TruthStore::loadWindow(std::int64_t satellite_id, const Instant& t0, const Instant& t1) const {
  Window w;
  Statement q = db_.prepare(queries::kTruthOfSatelliteInWindow);
  q.bind(1, satellite_id).bind(2, t0.gpsSeconds()).bind(3, t1.gpsSeconds());
  while (q.step()) {
    w.states.push_back(readState(q, 1, 2));
    w.file_ids.insert(q.int64(0));
  }
  return w;
}

std::int64_t TruthStore::count(std::int64_t satellite_id) const {
  Statement q = db_.prepare("SELECT count(*) FROM truth_states WHERE satellite_id = ?");
  q.bind(1, satellite_id);
  q.step();
  return q.int64(0);
}

}  // namespace ogns::storage
