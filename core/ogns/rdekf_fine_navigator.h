#pragma once
// The fine navigator of the OGNS switching run (thesis Sec. 4.2, Figure 9):
// for each receiver window, the RDEKF (core/orbit/rdekf_run.h) started at
// the first fix from SPS (core/gnss/sps.h) and run at the filter step (1 s)
// with one GPS measurement epoch every `measurement_interval_s` (the thesis:
// 10 s) until the receiver is switched off.
//
// Per window, causally:
//   1. a fresh SPS solver is fed the receiver epochs from the first fix
//      (GPS_ON + TTFF) on, with the exclusion memory of the previous window
//      (`exclusion_memory_s`: the one thing carried across windows); the first epoch whose fix is validated (RAIM
//      passed, with or without exclusions) and carries a carrier-phase (or
//      Doppler) velocity gives the initial condition "SPS position + best
//      velocity" (orbit::initialFromSpsAndCarrierPhase). When no fix in the
//      first `max_ic_epochs` has a velocity, two validated fixes are
//      differenced (orbit::initialFromSps, thesis Algorithm 3.2's last lines).
//      The SPS position (at GPS time t_tag - b/c) is moved to the epoch's
//      time tag with its velocity, the time axis of the filter. The IC is
//      validated by the filter: when the RDEKF started from it rejects its
//      first measurement epoch (innovation / NIS test with the IC's
//      covariance), the IC is inconsistent with the measurements and the
//      next validated fix is tried (at most `max_ic_candidates`).
//   2. the RDEKF runs from that epoch to GPS_OFF on the receiver window
//      (MeasurementSchedule::windows: carrier smoothing, when configured,
//      restarts in every window), with the epochs decimated to one per
//      `measurement_interval_s` slot of the output grid.
// Output states at grid_start + k * step (the OgnsConfig's start).
// Pure: the caller reads the observation files (into parallel SpsEpoch and
// MeasurementEpoch lists) and the GPS ephemerides.

#include <optional>
#include <string>
#include <vector>

#include "core/gnss/ephemeris_source.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "core/ogns/ogns_simulation.h"
#include "core/orbit/arc_frame.h"
#include "core/orbit/filter_carrier_smoothing.h"
#include "core/orbit/initial_conditions.h"
#include "core/orbit/rdekf.h"
#include "core/orbit/rdekf_config.h"

namespace ogns {

struct RdekfFineNavigatorConfig {
  orbit::RdekfConfig filter;                   // force model, noise, observable sigma, antenna offset
  std::optional<orbit::CarrierSmoothingConfig> smoothing;  // RDEKF pseudorange smoothing in the window
  SpsOptions sps;                              // the first-fix solver (best mode by default)
  orbit::InitialConditionSigmas sigmas;        // of the initial condition
  double measurement_interval_s = 10.0;        // one measurement epoch per slot [s] (thesis: 10 s)
  int max_ic_epochs = 12;                      // epochs to wait for a fix with velocity before differencing
  int max_ic_candidates = 6;                   // ICs tried when the filter's first update rejects them (step 1)
  // Exclusion memory across receiver windows: the satellites the window's
  // SPS held out (excluded) at its last epoch are suspect in the next window's
  // fresh solver when it switches on within this time [s] (the receiver
  // keeps its almanac and its list of bad satellites while off); 0 = none.
  double exclusion_memory_s = 7200.0;
  Instant grid_start;                          // output grid origin (OgnsConfig::start)
  EarthOrientation eop;                        // of the filter's arc frames
};

class RdekfFineNavigator final : public FineNavigator {
 public:
  // `sps_epochs` and `epochs` are the same receiver file (SpsEpoch::t_tag ==
  // MeasurementEpoch::t), both time-sorted; they and `gps` must outlive the
  // navigator. Throws Error(kInvalidArgument) for unsorted epochs or a
  // non-positive measurement interval.
  RdekfFineNavigator(const EphemerisSource& gps, const std::vector<SpsEpoch>& sps_epochs,
                     const SpsAvailability& availability, const std::vector<orbit::MeasurementEpoch>& epochs,
                     RdekfFineNavigatorConfig config);

  FineArc run(const Instant& gps_on, const Instant& first_fix, const Instant& gps_off, double step_s) override;
  std::string describe() const override;

  // Per-window diagnostics of the last runs (one per run() call).
  struct WindowRecord {
    Instant gps_on, first_fix, gps_off;
    std::string initial_condition;  // orbit::InitialCondition::description, or why none
    double ic_delay_s = 0.0;        // initial condition time - first_fix [s]
    int sps_epochs = 0;             // epochs given to SPS before the initial condition
    int ic_rejected = 0;            // earlier candidate ICs the filter's first update rejected
    int suspects_in = 0;            // satellites carried over as suspect from the previous window
    int suspects_out = 0;           // satellites suspect at the end of this window
    // The fix the initial condition was taken from (diagnostics; all zero without one).
    Instant ic_t;
    Eigen::Vector3d ic_r_itrf_m = Eigen::Vector3d::Zero(), ic_v_itrf_mps = Eigen::Vector3d::Zero();
    int ic_satellites = 0;
    double ic_pdop = 0.0, ic_residual_rms_m = 0.0, ic_velocity_rms = 0.0;
    orbit::RdekfCounters counters;
  };
  const std::vector<WindowRecord>& windows() const { return records_; }

 private:
  const EphemerisSource& gps_;
  const std::vector<SpsEpoch>& sps_epochs_;
  SpsAvailability availability_;
  const std::vector<orbit::MeasurementEpoch>& epochs_;
  RdekfFineNavigatorConfig config_;
  std::vector<WindowRecord> records_;
  std::vector<SatelliteId> suspects_;  // exclusion memory at the end of the last window
  Instant suspects_t_;                 // its time (GPS_OFF of that window)
};

}  // namespace ogns
