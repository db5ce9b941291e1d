#pragma once
// From receiver observation epochs (core/gnss/observation.h) to the RDEKF's
// measurement epochs: pick the pseudorange observable, run thesis
// Algorithm 3.1 (core/gnss/gps_sensor_model.h) for every GPS satellite, and
// keep the corrected pseudorange with the satellite position in the ITRF axes
// of the receiver time tag (flight time rho'/c, FlightTimeModel::
// kCorrectedPseudorange — the convention rdekf.h's measurement model uses).
//
// Observables:
//   kC1            L1 C/A code (the thesis's); satellite clock with -T_GD
//                  (IS-GPS-200N 20.3.3.3.3.2; C1 is treated as P1: the P1-C1
//                  code bias, a few dm, is not applied)
//   kP1            L1 P(Y) code, -T_GD
//   kIonoFreeP1P2  (gamma P1 - P2) / (gamma - 1), gamma = (77/60)^2: free of
//                  the first-order ionospheric delay (Misra & Enge 2011,
//                  Eq. 5.12); noise ~3x that of P1; no T_GD
//   kIonoFreeC1P2  the same with C1 for P1 (receivers without P1)
//   kGraphicC1     single frequency: the C1 code as for kC1, plus the GRAPHIC
//                  combination (C1 + lambda_1 L1) / 2 (Yunck 1993;
//                  Montenbruck & Gill 2000, Sec. 6.2.3) in graphic_m, free of
//                  the first-order ionosphere and ambiguous per arc: the
//                  RDEKF estimates the ambiguities (AmbiguityConfig). Needs
//                  the L1 carrier phase.
// Satellites missing the observable, without ephemeris, or with an absurd
// pseudorange are left out and counted by reason (MeasurementBuildStats).
// The carrier phase of the same combination (L1 for C1/P1, the L1/L2
// ionosphere-free phase for the combinations), the geometry-free phase and
// the loss-of-lock flag are attached when the file has them, for carrier
// smoothing (filter_carrier_smoothing.h).
// Pure: the caller reads the file and passes the epochs.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/gnss/ephemeris_source.h"
#include "core/gnss/gps_sensor_model.h"
#include "core/gnss/observation.h"
#include "core/orbit/rdekf.h"

namespace ogns::orbit {

enum class PseudorangeObservable { kC1, kP1, kIonoFreeP1P2, kIonoFreeC1P2, kGraphicC1 };
// "c1", "p1", "if-p1p2", "if-c1p2", "graphic".
const char* pseudorangeObservableName(PseudorangeObservable o);
// Parses the names above (also "if" = if-p1p2). Throws Error(kInvalidArgument).
PseudorangeObservable parsePseudorangeObservable(const std::string& name);

struct MeasurementBuildOptions {
  PseudorangeObservable observable = PseudorangeObservable::kC1;
  SensorModelOptions sensor{};  // signal and flight-time model are set from the observable
};

struct MeasurementBuildStats {
  std::int64_t epochs_in = 0;             // epochs given
  std::int64_t epochs_without_obs = 0;    // event / cycle-slip records (flags 2-6): no measurements
  std::int64_t epochs_out = 0;            // measurement epochs produced
  std::int64_t satellites_seen = 0;       // GPS satellite slots in observation epochs
  std::int64_t non_gps = 0;               // other systems (not used)
  std::int64_t missing_observable = 0;    // a needed code blank
  std::int64_t bad_pseudorange = 0;       // not finite / outside 1e6..1e8 m
  std::array<std::int64_t, kEphemerisStatusCount> no_ephemeris{};  // by EphemerisStatus
  std::int64_t usable = 0;                // pseudoranges in the output
};

class MeasurementBuilder {
 public:
  // Throws Error(kUnprocessable) when the header lacks the observable's codes
  // for GPS (e.g. P2 for an ionosphere-free combination), naming them.
  MeasurementBuilder(const ObservationHeader& header, const EphemerisSource& ephemeris,
                     MeasurementBuildOptions options = {});

  // One receiver epoch -> one measurement epoch. Returns false (and leaves
  // `out` empty) for records without observations.
  bool build(const ObservationEpoch& in, MeasurementEpoch& out);
  const MeasurementBuildStats& stats() const { return stats_; }
  const MeasurementBuildOptions& options() const { return options_; }

 private:
  const EphemerisSource& ephemeris_;
  MeasurementBuildOptions options_;
  int slot_a_ = -1;  // C1 or P1
  int slot_b_ = -1;  // P2 for the combinations
  int phase_a_ = -1;  // L1 carrier phase (C/A for C1, P/Z for P1 and the combinations), -1 = none
  int phase_b_ = -1;  // L2 carrier phase for the combinations
  MeasurementBuildStats stats_;
  std::vector<PseudorangeInput> in_;
  std::vector<GpsObservable> out_;
  struct Phase {
    double phase_m;
    double gf_m;
    bool slip;
  };
  std::vector<Phase> phase_;
};

}  // namespace ogns::orbit
