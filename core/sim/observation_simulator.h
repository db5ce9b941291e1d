#pragma once
// Simulated GPS observations of a LEO receiver (receiver_model.h gives the
// measurement model and every parameter).
//
// Per receiver epoch (time tags t_tag on a regular grid of receiver time):
//  1. receiver clock: b, f advanced by the two-state model; with
//     ClockSteering::kMillisecondJumps a whole-millisecond step whenever
//     |b| > 0.5 ms. GPS time of reception t_rx = t_tag - b.
//  2. receiver power: off outside the on windows; no observations during
//     the TTFF after each switch-on (tracking lost, new arcs afterwards).
//  3. per GPS satellite: the transmission time by light-time iteration,
//     tau = |Rz(omega_e tau) r_sat(t_rx - tau) - r_ant(t_rx)| / c (ECEF; the
//     satellite at transmission rotated into the axes of reception, thesis
//     Eq. 3.2), to 1e-14 s; visibility: elevation above the antenna horizon
//     (zenith-pointing antenna, boresight along the geocentric radial) at
//     least the mask, the line of sight clearing the Earth (WGS-84
//     equatorial radius, a sphere) by the clearance, C/N0 above the tracking
//     threshold; channels: tracked satellites keep their channel while
//     visible, free channels go to the highest new satellites.
//  4. observables of the tracked satellites as receiver_model.h writes
//     them, values rounded to the RINEX resolution (1 mm, 0.001 cycle,
//     0.001 Hz, 0.001 dB-Hz) so that the file and the memory agree exactly.
// Randomness: one SimRandom stream per process and satellite (sim_random.h).
// Time-correlated errors (multipath, signal-in-space) advance every epoch
// whether the satellite is tracked or not.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/gnss/ephemeris_source.h"
#include "core/gnss/observation.h"
#include "core/sim/receiver_model.h"
#include "core/sim/sim_random.h"
#include "core/sim/truth_orbit.h"

namespace ogns::sim {

// What was put into one observation.
struct InjectedErrors {
  double iono_l1_m = 0.0;        // L1 group delay I1 [m] (phase advance -I1)
  double signal_in_space_m = 0.0;
  double multipath_l1_m = 0.0, multipath_l2_m = 0.0;
  double code_noise_l1_m = 0.0, code_noise_l2_m = 0.0;
  double phase_noise_l1_m = 0.0, phase_noise_l2_m = 0.0;
  double doppler_noise_hz = 0.0;
  double sigma_code_l1_m = 0.0, sigma_code_l2_m = 0.0;  // standard deviations used [m]
  double sigma_phase_l1_m = 0.0, sigma_multipath_m = 0.0;
  // Everything on C1C beyond rho + c (b - dt_sv,L1) [m] (before rounding).
  double codeL1() const { return iono_l1_m + signal_in_space_m + multipath_l1_m + code_noise_l1_m; }
};

struct SimulatedObservation {
  SatelliteId sat{};
  double elevation_rad = 0.0;   // above the antenna horizon
  double azimuth_rad = 0.0;     // in the local ENU frame of the antenna (geocentric vertical)
  double cn0_l1_dbhz = 0.0;
  double geometric_range_m = 0.0;  // rho
  Instant t_tx{};                  // GPS time of transmission
  Eigen::Vector3d r_sat_m = Eigen::Vector3d::Zero();  // GPS satellite at t_tx, ECEF axes of t_rx [m]
  double sat_clock_l1_s = 0.0;     // dt_sv,L1 in the code [s]
  bool new_arc = false;            // first epoch of a tracking arc (LLI bit 0 on the phases)
  bool cycle_slip = false;
  InjectedErrors errors;
};

struct EpochTruth {
  Instant t_tag{};        // receiver time tag
  Instant t_rx{};         // GPS time of reception
  double clock_bias_s = 0.0;
  double clock_drift_sps = 0.0;
  bool clock_jump = false;  // a millisecond step before this epoch
  Eigen::Vector3d r_antenna_itrf_m = Eigen::Vector3d::Zero();  // at t_rx, axes of t_rx
  std::vector<SimulatedObservation> observations;               // in the order of the epoch's satellites
};

// The receiver clock at one epoch (for the SP3 clock column).
struct ClockSample {
  Instant t_rx;           // GPS time
  double bias_s = 0.0;    // b
  double drift_sps = 0.0; // f
};

struct ObservationSimStats {
  std::int64_t epochs = 0;             // receiver epochs in the span
  std::int64_t epochs_written = 0;     // with observations
  std::int64_t epochs_off = 0;         // receiver off
  std::int64_t epochs_ttff = 0;        // waiting for the first fix after a switch-on
  std::int64_t epochs_empty = 0;       // on and fixed but no satellite tracked
  std::int64_t observations = 0;       // satellite-epochs written
  std::int64_t below_mask = 0;         // satellite-epochs below the antenna mask
  std::int64_t earth_blocked = 0;      // ... line of sight through the Earth + clearance
  std::int64_t weak_signal = 0;        // ... C/N0 below the tracking threshold
  std::int64_t no_channel = 0;         // ... visible but every channel busy
  std::int64_t no_ephemeris = 0;       // ... the navigation data cannot give the satellite
  std::int64_t arcs = 0;               // tracking arcs started
  std::int64_t cycle_slips = 0;
  std::int64_t clock_jumps = 0;
  int min_satellites = 0, max_satellites = 0;
  double mean_satellites = 0.0;        // over written epochs
  double max_abs_clock_bias_s = 0.0;
};

// Slots of the observation types in every epoch (ObservationEpoch::at).
struct ObservationSlots {
  int c1c = -1, l1c = -1, d1c = -1, s1c = -1, c2w = -1, l2w = -1, s2w = -1;
};

class ObservationSimulator {
 public:
  // `truth` and `gps` must outlive the simulator. Throws
  // Error(kInvalidArgument) for an unusable receiver model (interval <= 0,
  // channels < 1, mask outside [-90, 90) deg, on windows unsorted).
  ObservationSimulator(const TruthOrbit& truth, const EphemerisSource& gps, const ReceiverModel& rx, std::uint64_t seed);

  // The GPS observation types of the epochs, in slot order.
  const ObsTypeList& types() const { return types_; }
  const ObservationSlots& slots() const { return slots_; }

  using Sink = std::function<void(const ObservationEpoch&, const EpochTruth&)>;
  // Simulates every receiver epoch t_tag = start + k interval <= stop and
  // calls `sink` for each epoch with observations (in time order). The span
  // must lie inside the truth orbit (with 1 s of margin for the receiver
  // clock); Error(kOutOfRange) otherwise. Call once.
  void run(const Instant& start, const Instant& stop, const Sink& sink,
           const std::function<void(double)>& progress = {});

  const ObservationSimStats& stats() const { return stats_; }
  const std::vector<ClockSample>& clock() const { return clock_; }

 private:
  struct SatState;
  struct Geometry;
  bool lightTime(const SatelliteId& sat, const Instant& t_rx, const Eigen::Vector3d& r_ant, double tau0,
                 Geometry& g) const;
  Eigen::Vector3d antennaAt(const Instant& t_rx) const;

  const TruthOrbit& truth_;
  const EphemerisSource& gps_;
  ReceiverModel rx_;
  std::uint64_t seed_;
  ObsTypeList types_;
  ObservationSlots slots_;
  std::vector<SatelliteId> sats_;
  ObservationSimStats stats_;
  std::vector<ClockSample> clock_;
};

// The signal model's C/N0 [dB-Hz] for elevation E above the antenna horizon
// and range R, and the thermal noise it implies (receiver_model.h).
double carrierToNoise(const SignalModel& m, double elevation_rad, double range_m);
double dllNoiseM(const SignalModel& m, double cn0_dbhz, double chip_m);
double pllNoiseM(const SignalModel& m, double cn0_dbhz, double wavelength_m);
double multipathSigmaM(const MultipathModel& m, double elevation_rad);
// RINEX signal strength indicator 1..9 for a C/N0 (RINEX 3.05 Sec. 5.7:
// 1 < 12 dB-Hz, ..., 5 = 30-35, ..., 9 >= 54).
int signalStrengthIndicator(double cn0_dbhz);

}  // namespace ogns::sim
