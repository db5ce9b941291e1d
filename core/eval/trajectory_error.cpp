#include "core/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ogns::eval {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  // Position of p on the 1-based sorted index: p = 100 (i - 0.5) / n.
  const double pos = p / 100.0 * n + 0.5;
  if (pos <= 1.0) return v.front();
  if (pos >= n) return v.back();
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));  // 1-based lower index
  const double f = pos - static_cast<double>(i);
  return v[i - 1] + f * (v[i] - v[i - 1]);
}

ErrorStatistics statistics(std::span<const double> e, std::span<const Instant> t) {
  ErrorStatistics s;
  std::vector<double> vals;
  vals.reserve(e.size());
  double ss = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (std::isnan(e[i])) continue;
    vals.push_back(e[i]);
    ss += e[i] * e[i];
    sum += e[i];
    if (e[i] > s.max || s.count == 0) {
      s.max = e[i];
      if (i < t.size()) s.max_at = t[i];
    }
    ++s.count;
  }
  if (s.count == 0) return s;
  s.rmse = std::sqrt(ss / static_cast<double>(s.count));
  s.mean = sum / static_cast<double>(s.count);
  s.p95 = percentile(std::move(vals), 95.0);
  return s;
}

EvalReport evaluateTrajectory(std::span<const TimedStateItrf> truth, std::span<const SolutionSample> sol,
                              const EvalOptions& o) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EvalReport rep;
  rep.epochs = sol.size();
  rep.position_error_m.assign(sol.size(), kNaN);
  rep.velocity_error_mps.assign(sol.size(), kNaN);
  const double nominal = smallestSpacing(truth);
  std::vector<Instant> times(sol.size());
  for (std::size_t i = 0; i < sol.size(); ++i) {
    const SolutionSample& s = sol[i];
    times[i] = s.t;
    if (s.has_position) ++rep.with_position;
    if (s.has_velocity) ++rep.with_velocity;
    if (!s.has_position && !s.has_velocity) continue;
    StateItrf tr;
    if (interpolateOrbit(truth, nominal, s.t, o.interpolation, tr) != EphemerisStatus::kOk) {
      ++rep.outside_truth;
      continue;
    }
    if (s.has_position) rep.position_error_m[i] = (s.r_itrf_m - tr.r_m).norm();
    if (s.has_velocity) rep.velocity_error_mps[i] = (s.v_itrf_mps - tr.v_mps).norm();
    if (s.has_position && rep.position_error_m[i] > o.threshold_m) ++rep.above_threshold;
  }
  rep.position = statistics(rep.position_error_m, times);
  rep.velocity = statistics(rep.velocity_error_mps, times);

  // Thesis-style cut (section 3.5.2): an epoch goes when its position or its
  // velocity error lies above the percentile of its distribution.
  auto finite = [](const std::vector<double>& v) {
    std::vector<double> f;
    for (double x : v) {
      if (!std::isnan(x)) f.push_back(x);
    }
    return f;
  };
  rep.outlier_limit_position_m = percentile(finite(rep.position_error_m), o.outlier_percentile);
  rep.outlier_limit_velocity_mps = percentile(finite(rep.velocity_error_mps), o.outlier_percentile);
  std::vector<double> pc = rep.position_error_m, vc = rep.velocity_error_mps;
  for (std::size_t i = 0; i < sol.size(); ++i) {
    const bool po = !std::isnan(pc[i]) && pc[i] > rep.outlier_limit_position_m;
    const bool vo = !std::isnan(vc[i]) && vc[i] > rep.outlier_limit_velocity_mps;
    if (po || vo) {
      ++rep.outliers;
      pc[i] = kNaN;
      vc[i] = kNaN;
    }
  }
  rep.position_outliers_removed = statistics(pc, times);
  rep.velocity_outliers_removed = statistics(vc, times);
  return rep;
}

}  // namespace ogns::eval
