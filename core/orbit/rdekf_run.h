#pragma once
// One RDEKF run over an arc (thesis Sec. 3.4.4 and Figure 38): start from an
// initial condition, predict at the filter step (1 s), update at the
// measurement epochs the schedule allows, re-initialise from a kinematic fix
// when the divergence monitor fires, and write the state with its sigmas at
// every output step; optionally the RTS smoother over the whole run.
//
// Time grid: outputs at start + k * output_step (k >= 0) from the initial
// condition on; measurement epochs off the grid get their own (shorter)
// prediction step, so updates happen exactly at the epoch time tags.
// The epoch the initial condition came from is not used again.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/orbit/filter_carrier_smoothing.h"
#include "core/orbit/initial_conditions.h"
#include "core/orbit/measurement_schedule.h"
#include "core/orbit/rdekf.h"

namespace ogns::orbit {

// The filter's estimate at one output time.
struct RdekfOutputState {
  Instant t;                     // GPS time
  StateItrf s{};                 // ITRF position [m] and Earth-fixed velocity [m/s]
  double clock_bias_m = 0.0;     // c b [m]
  double clock_drift_mps = 0.0;  // c f [m/s]
  double drag_b_m2pkg = 0.0;     // B (estimated or fixed)
  Eigen::Vector3d a_emp_rtn_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_r_m = Eigen::Vector3d::Zero();    // per-axis std, ITRF [m]
  Eigen::Vector3d sigma_v_mps = Eigen::Vector3d::Zero();  // [m/s]
  double sigma_clock_m = 0.0;
  bool updated = false;          // a measurement update happened at t
};

// What happened at one receiver epoch.
struct RdekfEpochRecord {
  Instant t;
  bool scheduled = false;        // the schedule allowed it (unscheduled epochs are not processed)
  bool processed = false;        // given to the filter
  bool reinitialised = false;    // the filter was re-initialised at this epoch
  UpdateResult result;           // when processed (residuals only with store_residuals)
};

// Kinematic fixes to restart from after a divergence (SPS of each epoch).
class ReinitSource {
 public:
  virtual ~ReinitSource() = default;
  // An initial condition at the epoch's time, or nothing (no fix there).
  virtual std::optional<InitialCondition> at(const MeasurementEpoch& epoch) const = 0;
};

struct RdekfRunOptions {
  Instant start;                 // output grid origin; outputs from max(start, ic.t)
  Instant stop;                  // last output time (inclusive)
  double output_step_s = 1.0;    // [s]
  bool smooth = false;           // also run the RTS smoother (memory: smoother.h)
  bool store_residuals = false;  // keep per-satellite residuals in the epoch records
  bool reinitialise_on_divergence = true;
  // After a divergence with no fix to restart from (no ReinitSource, or no
  // fix at that epoch): keep the state and reset its covariance to these
  // sigmas, so that the next measurements can pull the filter back (counted
  // as a re-initialisation).
  double reset_sigma_r_m = 100.0;
  double reset_sigma_v_mps = 1.0;
  double reset_sigma_clock_m = 1000.0;
  double reset_sigma_drift_mps = 10.0;
  // Carrier-smooth the pseudoranges (Hatch filter, filter_carrier_smoothing.h)
  // over every epoch while the schedule says the receiver tracks
  // (MeasurementSchedule::receiverTracking); none when empty.
  std::optional<CarrierSmoothingConfig> carrier_smoothing;
  // Called with the fraction done (0..1) about every 1 % of the span.
  std::function<void(double)> progress;
};

struct RdekfRunResult {
  std::vector<RdekfOutputState> states;    // forward filter
  std::vector<RdekfOutputState> smoothed;  // RTS smoother (options.smooth)
  std::vector<RdekfEpochRecord> epochs;    // every epoch in [ic.t, stop]
  RdekfCounters counters;
  InitialCondition initial;
  double duty_cycle = 1.0;                 // of the schedule over [start, stop]
  std::string schedule;                    // MeasurementSchedule::describe()
  std::string config;                      // RdekfConfig::describe()
  std::int64_t epochs_available = 0;       // epochs in the span
  std::int64_t epochs_scheduled = 0;
  CarrierSmoothingStats smoothing;         // with options.carrier_smoothing
};

// Throws Error(kInvalidArgument) for stop < start, an initial condition after
// stop, or unsorted epochs.
RdekfRunResult runRdekf(const RdekfConfig& config, const ArcFrame& frame, const std::vector<MeasurementEpoch>& epochs,
                        const MeasurementSchedule& schedule, const InitialCondition& initial,
                        const RdekfRunOptions& options, const ReinitSource* reinit = nullptr);

}  // namespace ogns::orbit
