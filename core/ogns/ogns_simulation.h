#pragma once
// The OGNS switching run of thesis section 4.2 (Figure 9) on real data, and
// its scoring in the layout of thesis Tables 2-3 and 15-17.
//
// Coarse navigator: any ItrfEphemeris (SGP4 from a TLE; for the GRACE-A day
// a TLE fitted to SPS fixes). Predictions of the flybys come from the coarse
// navigator, available from the first instant (no start-up blind spot):
//   kExact            the exact event search (core/flyby/exact_predictor.h, default)
//   kThesis           Algorithms 4.1-4.3 at `thesis_step_s` (core/flyby/thesis_runner.h),
//   kThesisSpherical  the same with the spherical cone
// Schedule: core/ogns/duty_cycle_schedule.h: receiver on (GPS_ON) from
// predicted rise - margin - buffer - TTFF, first fix (ODS_FINE) TTFF later,
// off (GPS_OFF) at set + margin + buffer; windows closer than the minimum off
// gap merge. On time is GPS_ON to GPS_OFF, TTFF included.
// Fine navigator (FineNavigator): run from the first fix to GPS_OFF of each
// window (the RDEKF initialised from the first SPS fix: rdekf_fine_navigator.h).
// OGNS state at every output step: the fine navigator's where it has one,
// the coarse navigator's otherwise (thesis Figure 9: the ODS switch).
// Scoring against the truth orbit: the flybys are the exact predictor's on the
// truth (the reference passes); a flyby is covered when the fine navigator's
// states span all of [rise, set]; per flyby, the 3D position and velocity
// errors of the OGNS state against the truth at every output step in
// [rise, set] (RMSE and max, as thesis Tables 15-17). Flybys that cannot be
// served by any schedule because the data do not allow it are not scored but
// listed (`unscored`): those that rise less than TTFF + buffer after the start
// (the receiver is off at the start and has no fix before start + TTFF) or
// set after the stop.
// Pure: no I/O; the caller reads the files and builds the navigators.

#include <memory>
#include <string>
#include <vector>

#include "core/flyby/ephemeris.h"
#include "core/flyby/pass.h"
#include "core/flyby/target.h"
#include "core/ogns/duty_cycle_schedule.h"

namespace ogns {

// What the fine navigator produced for one receiver window.
struct FineArc {
  bool ok = false;                     // false: no fix in the window (nothing to switch to)
  Instant initialised;                 // first state (the first fix used)
  std::vector<TimedStateItrf> states;  // at the output steps from `initialised` to the window end
  int measurements_used = 0;           // measurement epochs the filter used
  std::string note;                    // initial condition, problems
};

class FineNavigator {
 public:
  virtual ~FineNavigator() = default;
  // Fine OD for the receiver on from `gps_on` (no measurement before
  // `first_fix` = gps_on + TTFF) to `gps_off`, states every `step_s`
  // seconds on the grid start + k step (OgnsConfig::start).
  virtual FineArc run(const Instant& gps_on, const Instant& first_fix, const Instant& gps_off, double step_s) = 0;
  virtual std::string describe() const = 0;
};

enum class FlybyPredictorKind { kExact, kThesis, kThesisSpherical };
const char* flybyPredictorName(FlybyPredictorKind k);  // "exact", "thesis", "thesis-spherical"

struct OgnsConfig {
  Instant start, stop;  // the run (the GRACE-A day)
  FlybyPredictorKind predictor = FlybyPredictorKind::kExact;
  double thesis_step_s = 1.0;   // thesis predictor step (the thesis: 1 s)
  double output_step_s = 1.0;   // OGNS state rate (the thesis: 1 Hz)
  ScheduleParameters schedule;  // buffer 60 s, TTFF 180 s, min off gap, power, timing margin
  // The coarse navigator's period for the thesis predictor's start [s]
  // (e.g. from the TLE mean motion); 0 = none (the thesis's blind start).
  double coarse_period_s = 0.0;
};

struct FlybyResult {
  std::size_t target = 0;
  Pass truth;                 // the reference flyby (exact predictor on the truth)
  bool predicted = false;     // a predicted pass overlaps it
  double rise_error_s = 0.0;  // predicted - true (when predicted)
  double set_error_s = 0.0;
  bool covered = false;      // the fine navigator's states span [rise, set]
  long window = -1;          // receiver window index, -1 = none
  double fine_lead_s = 0.0;  // rise - first fine state [s] (>= 0 when covered)
  int samples = 0;           // output steps in [rise, set]
  int fine_samples = 0;      // of which from the fine navigator
  double pos_rmse_m = 0.0, pos_max_m = 0.0;
  double vel_rmse_mps = 0.0, vel_max_mps = 0.0;
};

struct TargetSummary {  // thesis Tables 2 and 3, one row
  std::string name;
  std::size_t flybys = 0, covered = 0, missed = 0;
  double on_min = 0.0, off_min = 0.0, duty_cycle = 0.0;  // of this run's schedule (all its targets)
  double mean_duration_min = 0.0;                        // over the covered flybys
  double mean_pos_rmse_m = 0.0, mean_pos_max_m = 0.0;    // averages over the covered flybys (thesis "average")
  double mean_vel_rmse_mps = 0.0, mean_vel_max_mps = 0.0;
  double worst_pos_max_m = 0.0;
};

struct OgnsRunResult {
  std::vector<Pass> predicted;  // from the coarse navigator
  DutyCycleSchedule schedule;
  std::vector<FineArc> arcs;        // one per schedule window
  std::vector<FlybyResult> flybys;  // one per scored reference flyby, in time order
  std::vector<Pass> unscored;       // reference flybys too close to the start or cut by the stop
  std::vector<TargetSummary> targets;
  // All covered flybys together (pooled RMSE over their samples).
  double pooled_pos_rmse_m = 0.0, pooled_vel_rmse_mps = 0.0, max_pos_m = 0.0;
  std::size_t flyby_count = 0, covered_count = 0;
  std::string coarse, fine;  // descriptions
};

// Throws Error(kInvalidArgument) for an empty span or a bad step. The
// reference flybys come from the exact predictor on `truth` over [start, stop].
OgnsRunResult runOgns(const ItrfEphemeris& coarse, FineNavigator& fine, const ItrfEphemeris& truth,
                      const std::vector<Target>& targets, const OgnsConfig& config, const std::string& coarse_name);

}  // namespace ogns
