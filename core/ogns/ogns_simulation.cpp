#include "core/ogns/ogns_simulation.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/pass_comparison.h"
#include "core/flyby/thesis_runner.h"

namespace ogns {

const char* flybyPredictorName(FlybyPredictorKind k) {
  switch (k) {
    case FlybyPredictorKind::kExact:
      return "exact";
    case FlybyPredictorKind::kThesis:
      return "thesis";
    case FlybyPredictorKind::kThesisSpherical:
      return "thesis-spherical";
  }
  return "?";
}

namespace {

// The arc whose states cover t (on the output grid), or nullptr.
const TimedStateItrf* fineStateAt(const std::vector<FineArc>& arcs, const Instant& t, double step_s) {
  for (const FineArc& a : arcs) {
    if (!a.ok || a.states.empty()) continue;
    if (t < a.states.front().t || a.states.back().t < t) continue;
    const double k = (t - a.states.front().t).toSeconds() / step_s;
    const auto i = static_cast<std::size_t>(std::llround(k));
    if (i < a.states.size() && std::abs((a.states[i].t - t).toSeconds()) < 1e-6) return &a.states[i];
    // Not on the grid: the nearest state by search.
    auto it = std::lower_bound(a.states.begin(), a.states.end(), t,
                               [](const TimedStateItrf& s, const Instant& x) { return s.t < x; });
    if (it != a.states.end() && std::abs((it->t - t).toSeconds()) < 1e-6) return &*it;
  }
  return nullptr;
}

}  // namespace

OgnsRunResult runOgns(const ItrfEphemeris& coarse, FineNavigator& fine, const ItrfEphemeris& truth,
                      const std::vector<Target>& targets, const OgnsConfig& c, const std::string& coarse_name) {
  if (!(c.start < c.stop) || !(c.output_step_s > 0.0) || !(c.thesis_step_s > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "OGNS run needs start < stop and positive steps",
                {.field = "config", .expected = "start < stop, output_step_s > 0, thesis_step_s > 0"});
  }
  OgnsRunResult out;
  out.coarse = coarse_name;
  out.fine = fine.describe();
  const ScheduleParameters& sp = c.schedule;

  // --- predictions from the coarse navigator -------------------------------------
  // The exact predictor looks ahead of the stop (and behind the start) by a
  // window lead, so a flyby at the edges still gets its window.
  const double lead_s = sp.buffer_s + sp.ttff_s + sp.timing.marginAt(30.0);
  if (c.predictor == FlybyPredictorKind::kExact) {
    const Instant p0 = std::max(c.start - Duration::seconds(lead_s), coarse.begin());
    const Instant p1 = std::min(c.stop + Duration::seconds(lead_s), coarse.end());
    out.predicted = findPassesExact(coarse, targets, p0, p1);
  } else {
    ThesisPredictorConfig tc;
    tc.spherical = c.predictor == FlybyPredictorKind::kThesisSpherical;
    if (c.coarse_period_s > 0.0) tc.initial_period_s = c.coarse_period_s;
    out.predicted = passesOf(runThesisPredictor(coarse, targets, c.start, c.stop, c.thesis_step_s, tc));
  }

  // --- schedule and the fine navigator in each window ----------------------------
  out.schedule = buildDutyCycleSchedule(out.predicted, targets, c.start, c.stop, sp);
  for (const ReceiverWindow& w : out.schedule.windows) {
    // No fix before the receiver has been on for a TTFF (also when the
    // window was clipped at the start of the run).
    const Instant first_fix = std::max(w.fine_start, w.gps_on + Duration::seconds(sp.ttff_s));
    if (!(first_fix < w.gps_off)) {
      out.arcs.push_back({false, {}, {}, 0, "window shorter than the TTFF"});
      continue;
    }
    out.arcs.push_back(fine.run(w.gps_on, first_fix, w.gps_off, c.output_step_s));
  }

  // --- reference flybys on the truth and scoring ---------------------------------
  const std::vector<Pass> ref = findPassesExact(truth, targets, c.start, c.stop);
  const PassComparison cmp = comparePasses(ref, out.predicted);
  const Instant earliest = c.start + Duration::seconds(sp.ttff_s + sp.buffer_s);
  double pooled_r = 0.0, pooled_v = 0.0;
  std::size_t pooled_n = 0;
  for (const PassMatch& m : cmp.matches) {
    const Pass& p = ref[m.reference];
    if (p.starts_at_window || p.ends_at_window || p.rise < earliest) {
      out.unscored.push_back(p);
      continue;
    }
    FlybyResult f;
    f.target = p.target;
    f.truth = p;
    f.predicted = m.candidate >= 0;
    f.rise_error_s = m.rise_error_s;
    f.set_error_s = m.set_error_s;
    // The window and arc serving it.
    for (std::size_t k = 0; k < out.schedule.windows.size(); ++k) {
      const ReceiverWindow& w = out.schedule.windows[k];
      if (!(w.gps_on <= p.set && p.rise <= w.gps_off)) continue;
      f.window = static_cast<long>(k);
      const FineArc& a = out.arcs[k];
      if (a.ok && !a.states.empty()) {
        f.fine_lead_s = (p.rise - a.states.front().t).toSeconds();
        f.covered = !(p.rise < a.states.front().t) && !(a.states.back().t < p.set);
      }
      if (f.covered) break;
    }
    // Errors of the OGNS state on the output grid inside [rise, set].
    const double k0 = std::ceil((p.rise - c.start).toSeconds() / c.output_step_s - 1e-9);
    double sr = 0.0, sv = 0.0;
    for (double k = k0;; k += 1.0) {
      const Instant t = c.start + Duration::seconds(k * c.output_step_s);
      if (p.set < t) break;
      const TimedStateItrf* fs = fineStateAt(out.arcs, t, c.output_step_s);
      const StateItrf s = fs ? fs->s : coarse.stateAt(t);
      const StateItrf x = truth.stateAt(t);
      const double er = (s.r_m - x.r_m).norm(), ev = (s.v_mps - x.v_mps).norm();
      sr += er * er;
      sv += ev * ev;
      f.pos_max_m = std::max(f.pos_max_m, er);
      f.vel_max_mps = std::max(f.vel_max_mps, ev);
      ++f.samples;
      f.fine_samples += fs != nullptr;
    }
    if (f.samples > 0) {
      f.pos_rmse_m = std::sqrt(sr / f.samples);
      f.vel_rmse_mps = std::sqrt(sv / f.samples);
    }
    if (f.covered) {
      pooled_r += sr;
      pooled_v += sv;
      pooled_n += static_cast<std::size_t>(f.samples);
      out.max_pos_m = std::max(out.max_pos_m, f.pos_max_m);
      ++out.covered_count;
    }
    ++out.flyby_count;
    out.flybys.push_back(f);
  }
  if (pooled_n > 0) {
    out.pooled_pos_rmse_m = std::sqrt(pooled_r / static_cast<double>(pooled_n));
    out.pooled_vel_rmse_mps = std::sqrt(pooled_v / static_cast<double>(pooled_n));
  }

  // --- per-target rows (thesis Tables 2 and 3) ----------------------------------
  const double span_min = (c.stop - c.start).toMinutes();
  for (std::size_t k = 0; k < targets.size(); ++k) {
    TargetSummary t;
    t.name = targets[k].name;
    t.on_min = out.schedule.on_seconds / 60.0;
    t.off_min = span_min - t.on_min;
    t.duty_cycle = out.schedule.duty_cycle;
    std::size_t n = 0;
    for (const FlybyResult& f : out.flybys) {
      if (f.target != k) continue;
      ++t.flybys;
      if (!f.covered) continue;
      ++t.covered;
      ++n;
      t.mean_duration_min += f.truth.durationSeconds() / 60.0;
      t.mean_pos_rmse_m += f.pos_rmse_m;
      t.mean_pos_max_m += f.pos_max_m;
      t.mean_vel_rmse_mps += f.vel_rmse_mps;
      t.mean_vel_max_mps += f.vel_max_mps;
      t.worst_pos_max_m = std::max(t.worst_pos_max_m, f.pos_max_m);
    }
    t.missed = t.flybys - t.covered;
    if (n > 0) {
      const double dn = static_cast<double>(n);
      t.mean_duration_min /= dn;
      t.mean_pos_rmse_m /= dn;
      t.mean_pos_max_m /= dn;
      t.mean_vel_rmse_mps /= dn;
      t.mean_vel_max_mps /= dn;
    }
    out.targets.push_back(t);
  }
  return out;
}

}  // namespace ogns
