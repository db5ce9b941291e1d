#pragma once
// Precise GNSS orbits and clocks (SP3 positions/velocities and clock
// column; RINEX clock AS records), merged across files: a sample at an
// epoch already held for that satellite (the overlap of consecutive daily
// files) is not stored and is counted. Read back as the core types
// PreciseOrbit / PreciseClock / PreciseEphemeris for a window, with the
// files they came from.
//
// Also the reference ("truth") orbits of our own satellites (SP3 LEO ids
// such as GRACE-A's L09, GNV1B, the truth CSV): TruthStore.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/frames/state.h"
#include "core/gnss/precise_clock.h"
#include "core/gnss/precise_ephemeris.h"
#include "core/gnss/precise_orbit.h"
#include "storage/database.h"

namespace ogns::storage {

enum class ClockSource { kSp3, kClockFile };
const char* clockSourceName(ClockSource s);  // "sp3" | "clock"

struct PreciseFileInfo {
  double interval_s = 0.0;  // nominal sample interval [s]
  std::string coordinate_system, agency;
};

struct PreciseWindow {
  PreciseOrbit orbit;
  PreciseClock sp3_clock;                 // the SP3 clock column
  std::optional<PreciseClock> clock_file; // RINEX clock samples, when the window has any
  std::set<std::int64_t> file_ids;
  // PreciseEphemeris over the window (RINEX clocks when present, else SP3's).
  PreciseEphemeris ephemeris() const;
};

class PreciseStore {
 public:
  explicit PreciseStore(Database& db) : db_(db) {}

  // --- writing (inside the ingest transaction); false = duplicate, not stored --
  bool insertOrbit(std::int64_t file_id, const SatelliteId& sat, const TimedStateItrf& sample);
  bool insertClock(std::int64_t file_id, ClockSource source, const SatelliteId& sat, const ClockSample& sample);
  void setFileInfo(std::int64_t file_id, const PreciseFileInfo& info);

  // --- reading --------------------------------------------------------------------
  // Samples with t0 <= t <= t1 (widen the window by the interpolation
  // half-width, ~5 samples, to interpolate up to its edges).
  PreciseWindow loadWindow(const Instant& t0, const Instant& t1, const OrbitInterpolationOptions& orbit_options = {},
                           const ClockInterpolationOptions& clock_options = {}) const;
  std::int64_t orbitCount() const;
  std::int64_t clockCount(ClockSource source) const;

 private:
  Database& db_;
  Statement orbit_, clock_;
};

class TruthStore {
 public:
  explicit TruthStore(Database& db) : db_(db) {}
  bool insert(std::int64_t satellite_id, std::int64_t file_id, const TimedStateItrf& state);

  struct Window {
    std::vector<TimedStateItrf> states;  // time order
    std::set<std::int64_t> file_ids;
  };
  Window loadWindow(std::int64_t satellite_id, const Instant& t0, const Instant& t1) const;
  std::int64_t count(std::int64_t satellite_id) const;

 private:
  Database& db_;
  Statement insert_;
};

}  // namespace ogns::storage
