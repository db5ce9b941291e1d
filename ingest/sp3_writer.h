#pragma once
// SP3-c writer (NGS/IGS "The Extended Standard Product 3 Orbit Format
// (SP3-c)", Hilla 2010), streaming: header, then one call per epoch, then
// finish() writes EOF.
//
// Header: line 1 (#c, P/V flag, start epoch, number of epochs, data used,
// coordinate system, orbit type, agency), line 2 (GPS week, seconds of week,
// interval, MJD, fractional day), five '+' satellite-id lines and five '++'
// accuracy lines (17 entries each, unused entries "  0"), two %c lines
// (file type, time system), two %f and two %i lines, at least four /*
// comment lines (longer comments are wrapped, 77 characters each).
// Records: "*  yyyy mm dd hh mm ss.ssssssss", then per satellite
//   P<id> x y z [km, F14.6] clock [us, F14.6]
//   V<id> vx vy vz [dm/s, F14.6] clock rate [1e-4 us/s, F14.6]   (V flag only)
// with 999999.999999 for an unknown clock or rate (the format's bad-value
// marker). Resolution: 1 mm, 1 ps, 1e-5 m/s, 1e-16 s/s. Times on the GPS
// time scale (%c time system GPS). At most 85 satellites (five '+' lines).
// Errors: Error(kInvalidArgument) for a header the format cannot hold
// (no satellites, > 85, epoch count < 1, interval <= 0), epochs out of
// order or more epochs than announced; finish() throws when fewer were
// written than announced (the header would lie).

#include <Eigen/Core>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "core/gnss/satellite_id.h"
#include "core/time/instant.h"

namespace ogns::ingest {

struct Sp3WriteHeader {
  bool velocities = true;            // 'V' flag: write V records
  Instant start{};                   // first epoch (GPS)
  int epochs = 0;                    // number of epochs that will be written
  double interval_s = 0.0;           // epoch interval [s]
  std::string data_used = "ORBIT";   // A5
  std::string coordinate_system = "ITRF";  // A5 (e.g. IGS14, ITRF, WGS84)
  std::string orbit_type = "FIT";    // A3: FIT, EXT, BCT, HLM
  std::string agency = "OGNS";       // A4
  char file_type = 'L';              // %c: G GPS, M mixed, L LEO, ...
  std::vector<SatelliteId> satellites;
  std::vector<int> accuracy_exponents;  // per satellite, 2^n mm (0 = unknown); empty = all 0
  std::vector<std::string> comments;    // /* lines (at least four are written)
};

struct Sp3WriteRecord {
  SatelliteId sat{};
  Eigen::Vector3d r_m = Eigen::Vector3d::Zero();    // ITRF [m]
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();  // Earth-fixed velocity [m/s]
  std::optional<double> clock_s;                    // satellite / receiver clock offset [s]
  std::optional<double> clock_rate_sps;             // its rate [s/s]
};

class Sp3Writer {
 public:
  Sp3Writer(std::ostream& out, Sp3WriteHeader header);
  // One epoch with a record for some or all satellites of the header (in
  // any order; written in header order).
  void epoch(const Instant& t, std::span<const Sp3WriteRecord> records);
  // Writes EOF; throws Error(kInvalidArgument) if fewer epochs than announced.
  void finish();
  int epochsWritten() const { return written_; }

 private:
  std::ostream& out_;
  Sp3WriteHeader h_;
  int written_ = 0;
  bool finished_ = false;
  bool has_last_ = false;
  Instant last_{};
};

}  // namespace ogns::ingest
