#include "core/flyby/pass_comparison.h"

#include <algorithm>
#include <cmath>

namespace ogns {

TimingStats timingStats(std::vector<double> e) {
  TimingStats s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum = 0.0;
  for (double& x : e) {
    sum += x;
    x = std::abs(x);
  }
  s.mean_s = sum / static_cast<double>(e.size());
  std::sort(e.begin(), e.end());
  const std::size_t n = e.size();
  s.median_abs_s = n % 2 ? e[n / 2] : 0.5 * (e[n / 2 - 1] + e[n / 2]);
  // Nearest-rank percentile: the smallest value with at least 95 % of the data at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95_abs_s = e[std::clamp<std::size_t>(rank, 1, n) - 1];
  s.max_abs_s = e.back();
  return s;
}

PassComparison comparePasses(const std::vector<Pass>& reference, const std::vector<Pass>& candidate,
                             long target_filter) {
  PassComparison out;
  std::vector<bool> used(candidate.size(), false);
  std::vector<double> rise_e, set_e, both_e;
  auto keep = [&](const Pass& p) { return target_filter < 0 || p.target == static_cast<std::size_t>(target_filter); };
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const Pass& r = reference[i];
    if (!keep(r)) continue;
    ++out.reference_count;
    PassMatch m;
    m.reference = i;
    double best = 0.0;
    for (std::size_t j = 0; j < candidate.size(); ++j) {
      const Pass& c = candidate[j];
      if (used[j] || c.target != r.target) continue;
      if (!(c.rise <= r.set && r.rise <= c.set)) continue;  // no overlap
      const double d = std::abs((c.culmination - r.culmination).toSeconds());
      if (m.candidate < 0 || d < best) {
        m.candidate = static_cast<long>(j);
        best = d;
      }
    }
    if (m.candidate >= 0) {
      used[static_cast<std::size_t>(m.candidate)] = true;
      const Pass& c = candidate[static_cast<std::size_t>(m.candidate)];
      ++out.detected;
      m.rise_valid = !r.starts_at_window && !c.starts_at_window;
      m.set_valid = !r.ends_at_window && !c.ends_at_window;
      m.rise_error_s = (c.rise - r.rise).toSeconds();
      m.set_error_s = (c.set - r.set).toSeconds();
      if (m.rise_valid) {
        rise_e.push_back(m.rise_error_s);
        both_e.push_back(m.rise_error_s);
      }
      if (m.set_valid) {
        set_e.push_back(m.set_error_s);
        both_e.push_back(m.set_error_s);
      }
    } else {
      ++out.missed;
    }
    out.matches.push_back(m);
  }
  for (std::size_t j = 0; j < candidate.size(); ++j) {
    if (!used[j] && keep(candidate[j])) ++out.false_alarms;
  }
  out.rise = timingStats(std::move(rise_e));
  out.set = timingStats(std::move(set_e));
  out.both = timingStats(std::move(both_e));
  return out;
}

}  // namespace ogns
