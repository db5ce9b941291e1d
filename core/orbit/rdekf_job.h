#pragma once
// The RDEKF as one call, for the API/job layer (no files): receiver
// observation epochs + a GPS ephemeris source + a configuration in, filter
// (and smoother) states out. It strings together what `ogns rdekf` does:
//   1. measurement epochs by thesis Algorithm 3.1 (rdekf_measurements.h),
//   2. SPS fixes over the epochs the receiver tracks (rdekf_sps.h),
//   3. the initial condition (SPS + carrier-phase velocity by default),
//   4. the run with re-initialisation from SPS after a divergence, optional
//      carrier smoothing and RTS smoother (rdekf_run.h).
//
//   ogns::orbit::RdekfJobConfig c;
//   c.filter = RdekfConfig::forModel(ForceModelConfig::twoBodyJ2(), 1.0);
//   c.observable = PseudorangeObservable::kIonoFreeP1P2;
//   c.schedule = MeasurementSchedule::thesisInterval(60.0, first_epoch_time);
//   const RdekfJobResult r = runRdekfJob(header, epochs, ephemeris, c);
//   // r.run.states: 1 s ITRF states with sigmas; r.run.counters: rejections
//
// Pure and deterministic; runs on the caller's thread (one day, TBJ2:
// ~0.1-0.3 s; JGM-3 20x20 + Sun/Moon: a few seconds).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/gnss/ephemeris_source.h"
#include "core/gnss/observation.h"
#include "core/orbit/filter_carrier_smoothing.h"
#include "core/orbit/initial_conditions.h"
#include "core/orbit/measurement_schedule.h"
#include "core/orbit/rdekf_config.h"
#include "core/orbit/rdekf_measurements.h"
#include "core/orbit/rdekf_run.h"
#include "core/orbit/rdekf_sps.h"
#include "core/time/earth_orientation.h"

namespace ogns::orbit {

struct RdekfJobConfig {
  RdekfConfig filter = RdekfConfig::forModel(ForceModelConfig::twoBodyJ2());
  PseudorangeObservable observable = PseudorangeObservable::kC1;
  // Hatch filtering of the pseudoranges while the receiver tracks (none when empty).
  std::optional<CarrierSmoothingConfig> carrier_smoothing;
  MeasurementSchedule schedule = MeasurementSchedule::everyEpoch();
  // kSpsCarrierPhase (default), kSps, kSpsSgp4 (needs sgp4), kSgp4 (needs
  // sgp4), kState (needs given_initial).
  InitialConditionKind initial = InitialConditionKind::kSpsCarrierPhase;
  std::optional<InitialCondition> given_initial;
  Sgp4StateFunction sgp4;
  InitialConditionSigmas sigmas{};
  // Span; default: the first to the last observation epoch.
  std::optional<Instant> start, stop;
  double output_step_s = 0.0;  // 0 = filter.step_s
  bool smooth = false;
  bool store_residuals = false;
  bool reinitialise_from_sps = true;
  // SPS for the initial condition and re-initialisation; its antenna_up_m is
  // taken from filter.antenna_up_m.
  SpsFixOptions sps{};
  EarthOrientation eop{};  // of the arc frame (UT1 - UTC, polar motion); none by default
  std::function<void(double)> progress;  // fraction 0..1 of the filter run
};

struct RdekfJobResult {
  RdekfRunResult run;                 // states, smoothed states, epoch records, counters, IC
  MeasurementBuildStats measurements; // Algorithm 3.1 counters
  SpsFixSeries sps;                   // the fixes used for the IC and re-initialisation
};

// Throws Error(kInvalidArgument) for a configuration that cannot run (no
// epochs in the span, a missing sgp4 / given_initial, an invalid filter
// configuration: RdekfConfig::validate), Error(kUnprocessable) when no
// initial condition can be formed, and what MeasurementBuilder throws when
// the header lacks the observable's codes.
RdekfJobResult runRdekfJob(const ObservationHeader& header, const std::vector<ObservationEpoch>& epochs,
                           const EphemerisSource& ephemeris, const RdekfJobConfig& config);

}  // namespace ogns::orbit
