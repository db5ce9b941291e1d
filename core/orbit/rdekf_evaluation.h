#pragma once
// Accuracy of an RDEKF (or any) state series against a truth orbit, as the
// thesis reports it (Sec. 3.5: 3D RMSE and maximum error of position and
// velocity; Sec. 3.5.3: convergence time of the initial-condition tests).
//
//   position error  e_r(t) = |r(t) - r_truth(t)|     (ITRF) [m]
//   velocity error  e_v(t) = |v(t) - v_truth(t)|     (ITRF, Earth-fixed) [m/s]
//   RMSE = sqrt(mean e^2) over the states with truth, max = max e.
//   radial / along-track / cross-track RMS of the position error in the
//   truth's RTN axes (inertial velocity), for diagnosis.
// Convergence time: the first time t_c after the start at which the 3D
// position error is below the threshold and stays below it for `hold_s`
// (or to the end of the series when shorter); also the first time below.

#include <functional>
#include <vector>

#include "core/frames/state.h"
#include "core/orbit/rdekf_run.h"

namespace ogns::orbit {

// Truth at t: fills `out` and returns true, or false when there is none
// (outside the truth's span, in a gap). `has_velocity` false: positions only.
using TruthFunction = std::function<bool(const Instant& t, StateItrf& out)>;

struct ErrorSummary {
  int samples = 0;               // states with truth
  int skipped = 0;               // states without truth
  double pos_rmse_m = 0.0;
  double pos_max_m = 0.0;
  double vel_rmse_mps = 0.0;
  double vel_max_mps = 0.0;
  double radial_rms_m = 0.0;
  double along_rms_m = 0.0;
  double cross_rms_m = 0.0;
  double radial_mean_m = 0.0;    // mean of the radial error (a bias: antenna offset, clock/radial coupling)
  double along_mean_m = 0.0;
  double cross_mean_m = 0.0;
  Instant pos_max_at;            // when the largest position error occurred
};

// Over the states with from <= t <= to (all when from == to == Instant()).
ErrorSummary summarizeErrors(const std::vector<RdekfOutputState>& states, const TruthFunction& truth,
                             const Instant& from = Instant(), const Instant& to = Instant());

struct ConvergenceTime {
  bool converged = false;
  double first_below_s = -1.0;  // first time below the threshold since the first state [s]; -1 = never
  double stays_below_s = -1.0;  // start of the first hold period below it [s]; -1 = never
  double threshold_m = 10.0;
  double hold_s = 3600.0;
};

ConvergenceTime convergenceTime(const std::vector<RdekfOutputState>& states, const TruthFunction& truth,
                                double threshold_m = 10.0, double hold_s = 3600.0);

}  // namespace ogns::orbit
