#include "core/orbit/rdekf_job.h"

#include <algorithm>

#include "core/error.h"

namespace ogns::orbit {

RdekfJobResult runRdekfJob(const ObservationHeader& header, const std::vector<ObservationEpoch>& epochs,
                           const EphemerisSource& ephemeris, const RdekfJobConfig& config) {
  config.filter.validate();
  RdekfJobResult out;

  // 1. Measurement epochs (Algorithm 3.1) and, parallel to them, the SPS view
  //    of the same receiver epochs, inside the span.
  MeasurementBuildOptions mo;
  mo.observable = config.observable;
  MeasurementBuilder builder(header, ephemeris, mo);
  const SpsMeasurementExtractor extractor(header);
  std::vector<MeasurementEpoch> meas;
  std::vector<SpsEpoch> sps;
  meas.reserve(epochs.size());
  sps.reserve(epochs.size());
  MeasurementEpoch me;
  for (const ObservationEpoch& e : epochs) {
    if (config.start && e.t < *config.start) continue;
    if (config.stop && *config.stop < e.t) continue;
    if (!builder.build(e, me)) continue;
    meas.push_back(me);
    sps.emplace_back();
    extractor.extract(e, sps.back());
  }
  out.measurements = builder.stats();
  if (meas.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "RDEKF job: no observation epoch in the span",
                ErrorContext{"", 0, 0, "epochs", ">= 1 epoch with observations in [start, stop]",
                             std::to_string(epochs.size()) + " epochs given"});
  }
  const Instant start = config.start.value_or(meas.front().t);
  const Instant stop = config.stop.value_or(meas.back().t);

  // 2. The first epoch the schedule allows: the initial condition comes from there.
  std::vector<Instant> times;
  times.reserve(meas.size());
  for (const MeasurementEpoch& e : meas) times.push_back(e.t);
  const std::vector<bool> selected = config.schedule.select(times);
  std::size_t first = 0;
  while (first < meas.size() && !selected[first]) ++first;
  if (first == meas.size()) {
    throw Error(ErrorCode::kInvalidArgument, "RDEKF job: the schedule allows no observation epoch in the span",
                ErrorContext{"", 0, 0, "schedule", "a window after the first fix", config.schedule.describe()});
  }

  SpsFixOptions so = config.sps;
  so.antenna_up_m = config.filter.antenna_up_m;
  const SpsAvailability avail = extractor.availability();

  // 3. Initial condition.
  InitialCondition ic;
  switch (config.initial) {
    case InitialConditionKind::kState:
      if (!config.given_initial) {
        throw Error(ErrorCode::kInvalidArgument, "RDEKF job: initial 'state' needs given_initial",
                    ErrorContext{"", 0, 0, "given_initial", "an InitialCondition", "none"});
      }
      ic = *config.given_initial;
      break;
    case InitialConditionKind::kSgp4: {
      const std::optional<StateItrf> s = config.sgp4 ? config.sgp4(meas[first].t) : std::nullopt;
      if (!s) {
        throw Error(ErrorCode::kInvalidArgument, "RDEKF job: initial 'sgp4' needs an SGP4 state at the first epoch",
                    ErrorContext{"", 0, 0, "sgp4", "a state at " + meas[first].t.toIso8601(1), "none"});
      }
      ic = initialFromSgp4(meas[first].t, *s, config.sigmas);
      break;
    }
    default:
      ic = spsInitialCondition(sps, first, avail, ephemeris, so, config.initial, config.sgp4, config.sigmas);
      break;
  }

  // 4. SPS fixes for re-initialisation, where the receiver tracks or a fix is scheduled.
  if (config.reinitialise_from_sps) {
    // The receiver's view: scheduled epochs and continuous tracking.
    const std::function<bool(const Instant&)> tracking = [&](const Instant& t) {
      const auto it = std::lower_bound(times.begin(), times.end(), t);
      if (it == times.end() || !(*it == t)) return config.schedule.receiverTracking(t);
      const std::size_t i = static_cast<std::size_t>(it - times.begin());
      return selected[i] || config.schedule.receiverTracking(t);
    };
    out.sps = computeSpsFixes(sps, avail, ephemeris, so, tracking);
  }

  // 5. The run.
  RdekfRunOptions ro;
  ro.start = start;
  ro.stop = stop;
  ro.output_step_s = config.output_step_s > 0.0 ? config.output_step_s : config.filter.step_s;
  ro.smooth = config.smooth;
  ro.store_residuals = config.store_residuals;
  ro.carrier_smoothing = config.carrier_smoothing;
  ro.progress = config.progress;
  const ArcFrame frame(start, config.eop);
  const SpsFixReinit reinit(out.sps, config.sigmas);
  out.run = runRdekf(config.filter, frame, meas, config.schedule, ic, ro,
                     config.reinitialise_from_sps ? &reinit : nullptr);
  return out;
}

}  // namespace ogns::orbit
