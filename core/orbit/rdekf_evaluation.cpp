#include "core/orbit/rdekf_evaluation.h"

#include <cmath>

#include "core/orbit/orbit_constants.h"

namespace ogns::orbit {

ErrorSummary summarizeErrors(const std::vector<RdekfOutputState>& states, const TruthFunction& truth,
                             const Instant& from, const Instant& to) {
  ErrorSummary s;
  const bool all = from == Instant() && to == Instant();
  double sr = 0.0, sv = 0.0, srad = 0.0, salong = 0.0, scross = 0.0;
  const Eigen::Vector3d w(0.0, 0.0, kEarthRotationRate);
  for (const RdekfOutputState& o : states) {
    if (!all && (o.t < from || to < o.t)) continue;
    StateItrf t;
    if (!truth(o.t, t)) {
      ++s.skipped;
      continue;
    }
    const Eigen::Vector3d dr = o.s.r_m - t.r_m;
    const double er = dr.norm();
    const double ev = (o.s.v_mps - t.v_mps).norm();
    sr += er * er;
    sv += ev * ev;
    if (er > s.pos_max_m) {
      s.pos_max_m = er;
      s.pos_max_at = o.t;
    }
    s.vel_max_mps = std::max(s.vel_max_mps, ev);
    const Eigen::Vector3d rh = t.r_m.normalized();
    const Eigen::Vector3d nh = t.r_m.cross(Eigen::Vector3d(t.v_mps + w.cross(t.r_m))).normalized();
    const Eigen::Vector3d th = nh.cross(rh);
    srad += std::pow(dr.dot(rh), 2);
    salong += std::pow(dr.dot(th), 2);
    scross += std::pow(dr.dot(nh), 2);
    s.radial_mean_m += dr.dot(rh);
    s.along_mean_m += dr.dot(th);
    s.cross_mean_m += dr.dot(nh);
    ++s.samples;
  }
  if (s.samples > 0) {
    const double n = s.samples;
    s.pos_rmse_m = std::sqrt(sr / n);
    s.vel_rmse_mps = std::sqrt(sv / n);
    s.radial_rms_m = std::sqrt(srad / n);
    s.along_rms_m = std::sqrt(salong / n);
    s.cross_rms_m = std::sqrt(scross / n);
    s.radial_mean_m /= n;
    s.along_mean_m /= n;
    s.cross_mean_m /= n;
  }
  return s;
}

ConvergenceTime convergenceTime(const std::vector<RdekfOutputState>& states, const TruthFunction& truth,
                                double threshold_m, double hold_s) {
  ConvergenceTime c;
  c.threshold_m = threshold_m;
  c.hold_s = hold_s;
  if (states.empty()) return c;
  const Instant t0 = states.front().t;
  // Walk forward; `candidate` is the start of the current run below threshold.
  bool in_run = false;
  Instant candidate;
  for (const RdekfOutputState& o : states) {
    StateItrf t;
    if (!truth(o.t, t)) continue;
    const double er = (o.s.r_m - t.r_m).norm();
    if (er < threshold_m) {
      if (c.first_below_s < 0.0) c.first_below_s = (o.t - t0).toSeconds();
      if (!in_run) {
        in_run = true;
        candidate = o.t;
      }
      if ((o.t - candidate).toSeconds() >= hold_s) break;
    } else {
      in_run = false;
    }
  }
  if (in_run) {
    c.converged = true;
    c.stays_below_s = (candidate - t0).toSeconds();
  }
  return c;
}

}  // namespace ogns::orbit
