#pragma once
// Accuracy of a trajectory (SPS fixes, filter states, an external solver's
// output) against a truth orbit, as every accuracy figure of ogns is stated.
//
// Truth: time-ordered ITRF samples (SP3, GNV1B, truth CSV) interpolated to
// each solution epoch with the Lagrange/Neville interpolation of
// core/gnss/precise_orbit.h (order 9 by default: 10 samples; for GRACE's
// 60 s SP3 the interpolation error is < 1 mm); the truth velocity is the
// interpolated velocity when every sample of the window has one, else the
// analytic derivative of the position polynomial. Solution epochs outside
// the truth's span or in its gaps are counted and not evaluated.
// Errors: 3D position |r - r_truth| [m] and 3D velocity |v - v_truth| [m/s].
// Statistics over all evaluated epochs ("raw"): count, RMSE, mean, 95th
// percentile, max. Percentiles follow MATLAB's prctile (the i-th of n sorted
// values is the 100 (i - 0.5) / n percentile, linear in between), so that the
// thesis-style figure can be reproduced: MATLAB isoutlier(...,'percentiles',
// [0 99.95]) marks values above the 99.95th percentile; thesis section 3.5.2
// removed epochs whose position OR velocity error is an outlier. That
// "outliers removed" figure is reported beside the raw one, never instead.
// `threshold_m` counts epochs above a fixed position error as well.

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "core/frames/state.h"
#include "core/gnss/precise_orbit.h"
#include "core/time/instant.h"

namespace ogns::eval {

struct SolutionSample {
  Instant t{};  // GPS time the state refers to
  bool has_position = false;
  Eigen::Vector3d r_itrf_m = Eigen::Vector3d::Zero();
  bool has_velocity = false;
  Eigen::Vector3d v_itrf_mps = Eigen::Vector3d::Zero();
};

struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0, mean = 0.0, p95 = 0.0, max = 0.0;
  Instant max_at{};  // epoch of the largest error
};

struct EvalOptions {
  OrbitInterpolationOptions interpolation{};
  double outlier_percentile = 99.95;  // thesis-style cut
  double threshold_m = 30.0;          // count of epochs with a position error above this
};

struct EvalReport {
  std::size_t epochs = 0;            // solution rows offered
  std::size_t with_position = 0;
  std::size_t with_velocity = 0;
  std::size_t outside_truth = 0;     // rows with a state but no truth at their time
  ErrorStatistics position;          // raw, every evaluated epoch [m]
  ErrorStatistics velocity;          // raw [m/s]
  std::size_t outliers = 0;          // epochs above the outlier percentile (position or velocity)
  double outlier_limit_position_m = 0.0;   // the percentile values used for the cut
  double outlier_limit_velocity_mps = 0.0;
  ErrorStatistics position_outliers_removed;
  ErrorStatistics velocity_outliers_removed;
  std::size_t above_threshold = 0;   // position error > threshold_m
  // Per evaluated epoch (same order as the input; NaN where not evaluated).
  std::vector<double> position_error_m;
  std::vector<double> velocity_error_mps;
};

// MATLAB prctile of unsorted values (p in [0, 100]); 0 for an empty set.
double percentile(std::vector<double> values, double p);

ErrorStatistics statistics(std::span<const double> errors, std::span<const Instant> times);

EvalReport evaluateTrajectory(std::span<const TimedStateItrf> truth, std::span<const SolutionSample> solution,
                              const EvalOptions& options = {});

}  // namespace ogns::eval
