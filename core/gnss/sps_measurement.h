#pragma once
// The GPS observables SPS uses, per satellite and epoch, independent of the
// file format: C/A, P1 and P2 code [m], L1 and L2 carrier phase [cycles],
// Doppler [Hz], L1 signal strength, and the loss-of-lock indicators.
//
// SpsMeasurementExtractor maps an ObservationEpoch (RINEX 2/3/4, CRINEX,
// GRACE GPS1B: core/gnss/observation.h) onto these by signal, not by file
// code: C1 = C1C; P1 = C1W/C1P/C1Y; P2 = C2W/C2P/C2Y; L1 = the L1 phase
// tracked with the P(Y) code when the file has one and an L2 phase (so the
// geometry-free and Melbourne-Wubbena combinations pair like-tracked
// phases, GRACE-B's L1/L2), else L1C; L2 = L2W/P/Y; D1 = D1C, else D1W;
// S1 = S1C, else S1W. Non-GPS satellites are skipped and counted (SPS is
// GPS-only). RINEX 2 codes were already mapped to these when the header was
// read (core/gnss/obs_code.h).

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/gnss/observation.h"
#include "core/gnss/satellite_id.h"
#include "core/time/instant.h"

namespace ogns {

struct SpsSatelliteObs {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SatelliteId sat{};
  double c1_m = kNaN;     // L1 C/A pseudorange [m]
  double p1_m = kNaN;     // L1 P(Y) pseudorange [m]
  double p2_m = kNaN;     // L2 P(Y) pseudorange [m]
  double l1_cyc = kNaN;   // L1 carrier phase [cycles]
  double l2_cyc = kNaN;   // L2 carrier phase [cycles]
  double d1_hz = kNaN;    // L1 Doppler [Hz] (positive when the satellite approaches)
  double s1 = kNaN;       // L1 signal strength as written (dB-Hz in RINEX 3; receiver units possible in RINEX 2)
  std::uint8_t lli1 = 0;  // loss-of-lock indicator of L1 (bit 0: lost lock / possible slip)
  std::uint8_t lli2 = 0;  // same for L2

  static bool has(double v) { return !std::isnan(v); }
};

struct SpsEpoch {
  Instant t_tag{};  // receiver time tag (receiver clock, GPS scale)
  int flag = kEpochOk;
  std::vector<SpsSatelliteObs> sats;  // GPS satellites with at least one observable
  int skipped_other_systems = 0;
};

// Which observables a file provides (from its header).
struct SpsAvailability {
  bool c1 = false, p1 = false, p2 = false, l1 = false, l2 = false, d1 = false, s1 = false;
};

class SpsMeasurementExtractor {
 public:
  explicit SpsMeasurementExtractor(const ObservationHeader& header);
  const SpsAvailability& availability() const { return avail_; }
  // Fills `out` (its vector capacity is kept between calls). Epochs without
  // observations (event records) give an empty list with their flag.
  void extract(const ObservationEpoch& epoch, SpsEpoch& out) const;

 private:
  int c1_ = -1, p1_ = -1, p2_ = -1, l1_ = -1, l2_ = -1, d1_ = -1, s1_ = -1;
  SpsAvailability avail_;
};

}  // namespace ogns
