#pragma once
// SPS kinematic fixes for the RDEKF (thesis Sec. 3.5.3): the initial
// conditions that start from single-point positioning (core/gnss/sps.h,
// thesis Algorithm 3.2 + RAIM + carrier-phase velocity) and the fixes the
// runner re-initialises from after a divergence (rdekf_run.h ReinitSource).
//
// Time and point of reference. An SPS fix is the antenna's position at GPS
// time t_tag - b (the receiver clock offset b = c b / c); the filter's state
// at the receiver time tag t is the centre of mass at GPS time t (rdekf.h,
// RdekfConfig::clock_offset_in_geometry). The fix is therefore moved to the
// filter's convention:
//   r = r_ant(t_tag - b) + (v + w x r) b - d_up r / |r|,
// with the Earth-fixed velocity plus the Earth-rotation term (the same
// inertial velocity in Earth-fixed axes rdekf.h uses: 7.6 m per ms of clock
// offset in LEO) when the fix has a velocity, and d_up the antenna height
// above the centre of mass (RdekfConfig::antenna_up_m).
// Pure: the caller passes the observation epochs and the ephemeris.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/frames/state.h"
#include "core/gnss/ephemeris_source.h"
#include "core/gnss/observation.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "core/orbit/initial_conditions.h"
#include "core/orbit/rdekf_run.h"

namespace ogns::orbit {

struct SpsFixOptions {
  // The SPS solver: best mode (RAIM/FDE, iono-free P1/P2 when the file has
  // both, carrier smoothing, time-differenced carrier-phase velocity) by default.
  SpsOptions sps{};
  // Only RAIM-validated fixes (kValidated, kValidatedAfterExclusion) start or
  // restart the filter: an unvalidated fix may carry a blunder of kilometres.
  bool require_validated = true;
  // Move the fix to the filter's time tag and centre of mass (header comment).
  bool to_filter_convention = true;
  double antenna_up_m = 0.0;  // [m], as RdekfConfig::antenna_up_m
};

struct SpsFixSeries {
  std::vector<KinematicFix> fixes;  // time order, one per epoch with an accepted fix
  SpsStats stats;                   // the solver's counters over the epochs given to it
  std::int64_t epochs_solved = 0;   // epochs given to the solver (receiver tracking)
  std::int64_t rejected_quality = 0;  // fixes not accepted (not validated)
  std::string description;          // "SPS best if-p1p2, velocity carrier phase: 8640 fixes of 8640 epochs"
};

// The solution as a KinematicFix (velocity and drift only from carrier phase
// or Doppler; finite-difference velocities are dropped), or nothing when it
// has no position or fails `require_validated`.
std::optional<KinematicFix> kinematicFixFromSps(const SpsSolution& s, const SpsFixOptions& o);

// Runs SPS over the epochs for which `tracking(t_tag)` is true (all when
// `tracking` is empty) — the receiver's view under a duty-cycle schedule
// (MeasurementSchedule::receiverTracking): a fix after an off period has no
// carrier-phase velocity until the second epoch. Epochs in time order.
// Throws what SpsSolver throws (an impossible explicit observable choice).
SpsFixSeries computeSpsFixes(const std::vector<SpsEpoch>& epochs, const SpsAvailability& availability,
                             const EphemerisSource& ephemeris, const SpsFixOptions& options,
                             const std::function<bool(const Instant&)>& tracking = {});
// The same from observation epochs (SpsMeasurementExtractor on the header).
SpsFixSeries computeSpsFixes(const ObservationHeader& header, const std::vector<ObservationEpoch>& epochs,
                             const EphemerisSource& ephemeris, const SpsFixOptions& options,
                             const std::function<bool(const Instant&)>& tracking = {});

// The SGP4 state (ITRF) at a time, or nothing (no element set / SGP4 error).
using Sgp4StateFunction = std::function<std::optional<StateItrf>(const Instant&)>;

// The initial condition of `kind` from the first suitable fix at or after
// `from` (fixes at times the filter has no measurement epoch for are fine:
// the runner starts at the IC's time):
//   kSps             two consecutive fixes at most `max_pair_gap_s` apart;
//                    velocity and drift by the difference (thesis Alg. 3.2)
//                    with the free-fall correction of core/gnss/velocity.h
//                    (the raw Euler difference lags by a dt / 2 = 42 m/s at
//                    10 s in LEO)
//   kSpsSgp4         the first fix; velocity from `sgp4` at its time
//   kSpsCarrierPhase the first fix with a carrier-phase velocity
// Throws Error(kInvalidArgument) for another kind or a missing `sgp4`, and
// Error(kUnprocessable) when no fix qualifies (naming how many there were).
InitialCondition initialFromSpsFixes(const SpsFixSeries& fixes, InitialConditionKind kind, const Instant& from,
                                     const Sgp4StateFunction& sgp4 = {}, const InitialConditionSigmas& sigmas = {},
                                     double max_pair_gap_s = 30.0);

// The SPS initial condition of a run whose first scheduled epoch is
// epochs[first]: the receiver tracks from that epoch on until the initial
// condition can be formed (at most `acquisition_epochs` epochs, whatever the
// duty-cycle schedule says later — the thesis model with dt_m > TTFF has
// single-epoch fixes, which give no carrier-phase velocity), then
// initialFromSpsFixes. The IC is at the time tag of the epoch it came from.
InitialCondition spsInitialCondition(const std::vector<SpsEpoch>& epochs, std::size_t first,
                                     const SpsAvailability& availability, const EphemerisSource& ephemeris,
                                     const SpsFixOptions& options, InitialConditionKind kind,
                                     const Sgp4StateFunction& sgp4 = {}, const InitialConditionSigmas& sigmas = {},
                                     std::size_t acquisition_epochs = 60);

// Re-initialisation after a divergence from the SPS fix at the epoch's time
// tag (within 1 us): with its carrier-phase velocity, else with the
// difference to the previous fix when it is at most `max_pair_gap_s` older;
// nothing otherwise. Keeps a reference to `fixes`.
class SpsFixReinit final : public ReinitSource {
 public:
  explicit SpsFixReinit(const SpsFixSeries& fixes, InitialConditionSigmas sigmas = {}, double max_pair_gap_s = 30.0);
  std::optional<InitialCondition> at(const MeasurementEpoch& epoch) const override;

 private:
  const SpsFixSeries& fixes_;
  InitialConditionSigmas sigmas_;
  double max_pair_gap_s_;
};

}  // namespace ogns::orbit
