#include "core/ogns/rdekf_fine_navigator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/orbit/measurement_schedule.h"
#include "core/orbit/rdekf_run.h"

namespace ogns {

namespace {

template <class E, class F>
void checkSorted(const std::vector<E>& v, F time, const char* what) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (time(v[i]) < time(v[i - 1])) {
      throw Error(ErrorCode::kInvalidArgument, std::string("fine navigator: ") + what + " not in time order",
                  {.line = static_cast<std::int64_t>(i + 1),
                   .field = what,
                   .expected = ">= " + time(v[i - 1]).toIso8601(3),
                   .got = time(v[i]).toIso8601(3)});
    }
  }
}

bool validated(SpsQuality q) { return q == SpsQuality::kValidated || q == SpsQuality::kValidatedAfterExclusion; }

// The SPS fix as the RDEKF's kinematic fix at the epoch's time tag: the
// solution is at GPS time t_gps = t_tag - b/c; the filter's time axis is the
// time tag (its geometry models the clock offset, RdekfConfig).
orbit::KinematicFix toFix(const SpsSolution& s) {
  orbit::KinematicFix f;
  f.t = s.t_tag;
  const double dt = (s.t_tag - s.t_gps).toSeconds();
  f.r_itrf_m = s.r_itrf_m + (s.has_velocity ? Eigen::Vector3d(s.v_itrf_mps * dt) : Eigen::Vector3d::Zero());
  f.clock_bias_m = s.clock_bias_m;
  if (s.has_velocity) {
    f.v_itrf_mps = s.v_itrf_mps;
    f.clock_drift_mps = s.clock_drift_mps;
  }
  f.satellites = s.used;
  f.pdop = s.dops.pdop;
  return f;
}

}  // namespace

RdekfFineNavigator::RdekfFineNavigator(const EphemerisSource& gps, const std::vector<SpsEpoch>& sps_epochs,
                                       const SpsAvailability& availability,
                                       const std::vector<orbit::MeasurementEpoch>& epochs,
                                       RdekfFineNavigatorConfig config)
    : gps_(gps), sps_epochs_(sps_epochs), availability_(availability), epochs_(epochs), config_(std::move(config)) {
  if (!(config_.measurement_interval_s > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "fine navigator: the measurement interval must be > 0 s",
                {.field = "measurement_interval_s", .expected = "> 0", .got = std::to_string(config_.measurement_interval_s)});
  }
  checkSorted(sps_epochs_, [](const SpsEpoch& e) { return e.t_tag; }, "SPS epochs");
  checkSorted(epochs_, [](const orbit::MeasurementEpoch& e) { return e.t; }, "measurement epochs");
}

std::string RdekfFineNavigator::describe() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "RDEKF (%s), one measurement every %.0f s%s, initialised at the first SPS fix",
                config_.filter.describe().c_str(), config_.measurement_interval_s,
                config_.smoothing ? ", carrier-smoothed" : "");
  return buf;
}

FineArc RdekfFineNavigator::run(const Instant& gps_on, const Instant& first_fix, const Instant& gps_off,
                                double step_s) {
  FineArc arc;
  WindowRecord rec;
  rec.gps_on = gps_on;
  rec.first_fix = first_fix;
  rec.gps_off = gps_off;

  // --- 1. the window's measurement epochs, one per measurement slot of the output grid
  std::vector<orbit::MeasurementEpoch> win;
  long long last_slot = 0;
  bool have_slot = false;
  auto e0 = std::lower_bound(epochs_.begin(), epochs_.end(), first_fix,
                             [](const orbit::MeasurementEpoch& e, const Instant& t) { return e.t < t; });
  for (auto it = e0; it != epochs_.end() && !(gps_off < it->t); ++it) {
    const auto slot = static_cast<long long>(
        std::floor((it->t - config_.grid_start).toSeconds() / config_.measurement_interval_s + 1e-9));
    if (have_slot && slot == last_slot) continue;
    // The initial condition's epoch must stay in the list (the run skips it).
    win.push_back(*it);
    last_slot = slot;
    have_slot = true;
  }
  const double ttff_s = (first_fix - gps_on).toSeconds();
  const orbit::MeasurementSchedule schedule =
      orbit::MeasurementSchedule::windows({{first_fix - Duration::seconds(ttff_s), gps_off}}, ttff_s);
  orbit::RdekfRunOptions o;
  o.start = config_.grid_start;
  o.stop = gps_off;
  o.output_step_s = step_s;
  o.carrier_smoothing = config_.smoothing;

  // --- 2. initial condition from a fresh SPS solver (nothing before first_fix), ---
  //        validated by the filter's first measurement update
  // A fix that passed RAIM can still be tens of metres off: right after the
  // first fix the solver has no exclusion memory and its code is unsmoothed,
  // and with little redundancy FDE can exclude the wrong satellite (GRACE-A,
  // 2007-03-21 07:13 UTC: G05 biased, G02 excluded instead, PDOP 4.7 after the
  // exclusion, the fix 55 m off with a 1.2 m residual RMS). Its TDCP velocity
  // is fine, and the filter started from it with the SPS sigma (10 m) then
  // gates out the good measurements and converges to the biased geometry,
  // staying there for ~10 min. The test is the filter's own: the IC with its
  // covariance P0 predicts the next measurement epoch, whose innovations are
  // tested (innovation gate, w-test exclusions, epoch NIS against
  // chi-square(n), RobustnessConfig); an IC whose first processed epoch the
  // filter rejects is inconsistent with independent measurements 10 s later
  // at its stated sigma, and the next validated fix is tried instead (Teunissen's
  // DIA procedure applied to the prior: detection by the predicted residuals,
  // identification as the IC, adaptation by a new IC). At most
  // `max_ic_candidates` are tried; the last one is kept if all fail.
  auto lo = std::lower_bound(sps_epochs_.begin(), sps_epochs_.end(), first_fix,
                             [](const SpsEpoch& e, const Instant& t) { return e.t_tag < t; });
  SpsSolver solver(gps_, config_.sps, availability_);
  if (config_.exclusion_memory_s > 0.0 && !suspects_.empty() &&
      (first_fix - suspects_t_).toSeconds() <= config_.exclusion_memory_s) {
    solver.markSuspect(suspects_);
    rec.suspects_in = static_cast<int>(suspects_.size());
  }
  SpsSolution sol;
  std::optional<orbit::KinematicFix> first_valid;
  std::optional<orbit::InitialCondition> ic;
  std::optional<orbit::RdekfRunResult> run_result;
  int with_fix = 0;
  auto it = lo;
  for (; it != sps_epochs_.end() && it->t_tag < gps_off; ++it) {
    ++rec.sps_epochs;
    if (!solver.solve(*it, sol) || !validated(sol.quality)) continue;
    const orbit::KinematicFix fix = toFix(sol);
    ++with_fix;
    std::optional<orbit::InitialCondition> candidate;
    if (fix.v_itrf_mps) {
      candidate = orbit::initialFromSpsAndCarrierPhase(fix, config_.sigmas);
    } else if (with_fix >= config_.max_ic_epochs && first_valid) {
      candidate = orbit::initialFromSps(*first_valid, fix, config_.sigmas);
    }
    if (!first_valid) first_valid = fix;
    if (!candidate) continue;
    const orbit::ArcFrame frame(candidate->t, config_.eop);
    orbit::RdekfRunResult r = orbit::runRdekf(config_.filter, frame, win, schedule, *candidate, o);
    ic = std::move(candidate);
    run_result = std::move(r);
    rec.ic_residual_rms_m = sol.residual_rms_m;
    rec.ic_velocity_rms = sol.has_velocity ? sol.velocity_rms : 0.0;
    rec.ic_satellites = fix.satellites;
    rec.ic_pdop = fix.pdop;
    const auto first_processed = std::find_if(run_result->epochs.begin(), run_result->epochs.end(),
                                              [](const orbit::RdekfEpochRecord& e) { return e.processed; });
    const bool consistent =
        first_processed == run_result->epochs.end() || first_processed->result.outcome != orbit::EpochOutcome::kRejected;
    if (consistent || rec.ic_rejected + 1 >= config_.max_ic_candidates) break;
    ++rec.ic_rejected;
  }
  // The rest of the window through the SPS as well (a few microseconds per
  // epoch): its exclusion memory at GPS_OFF goes to the next window.
  if (it != sps_epochs_.end() && it->t_tag < gps_off) ++it;
  for (; it != sps_epochs_.end() && it->t_tag < gps_off; ++it) solver.solve(*it, sol);
  // The satellites held out at the window's last epoch: a satellite that set
  // while suspect is never re-tested, and carrying every such one delayed the
  // next IC by 180 s in the joint 23-target run (8 suspects, 5 satellites
  // left; GRACE-A 19:44 UTC).
  suspects_.clear();
  for (const SpsSatelliteResult& r : sol.sats) {
    if (r.status == SpsSatelliteStatus::kExcluded) suspects_.push_back(r.sat);
  }
  suspects_t_ = gps_off;
  rec.suspects_out = static_cast<int>(suspects_.size());
  if (!ic) {
    rec.initial_condition = "no validated SPS fix in the window";
    arc.note = rec.initial_condition;
    records_.push_back(rec);
    return arc;
  }
  rec.initial_condition = ic->description;
  rec.ic_t = ic->t;
  rec.ic_r_itrf_m = ic->x.segment<3>(0);
  rec.ic_v_itrf_mps = ic->x.segment<3>(3);
  rec.ic_delay_s = (ic->t - first_fix).toSeconds();

  // --- 3. the RDEKF from the initial condition to GPS_OFF (run above) ---------------
  const orbit::RdekfRunResult& r = *run_result;
  rec.counters = r.counters;
  arc.ok = !r.states.empty();
  arc.initialised = ic->t;
  arc.states.reserve(r.states.size());
  for (const orbit::RdekfOutputState& s : r.states) arc.states.push_back({s.t, s.s, true});
  arc.measurements_used = static_cast<int>(r.counters.epochs_updated);
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "IC %.0f s after the first fix (%s, %d earlier IC(s) rejected by the first update); %lld updates, "
                "%lld rejected, %lld re-inits",
                rec.ic_delay_s, orbit::initialConditionKindName(ic->kind), rec.ic_rejected,
                static_cast<long long>(r.counters.epochs_updated), static_cast<long long>(r.counters.epochs_rejected),
                static_cast<long long>(r.counters.reinitialisations));
  arc.note = buf;
  records_.push_back(rec);
  return arc;
}

}  // namespace ogns
