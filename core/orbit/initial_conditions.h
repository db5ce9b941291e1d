#pragma once
// Initial conditions of the RDEKF (thesis Sec. 3.5.3, Figure 4): the state
// and covariance the filter starts from, from
//   kSgp4            SGP4 position and velocity (a TLE; no clock information)
//   kSps             SPS position and clock; velocity and drift by Euler
//                    differencing of two fixes (thesis Algorithm 3.2, last lines)
//   kSpsSgp4         SPS position and clock + SGP4 velocity (the thesis's best)
//   kSpsCarrierPhase SPS position and clock + carrier-phase (time-differenced
//                    phase) velocity and clock drift (expected best)
//   kState           a given state (truth plus a stated perturbation, tests)
// The covariance is diagonal with the source's sigmas (InitialConditionSigmas;
// the thesis starts from P0 = I, Sec. 3.4.4, which is far too optimistic for
// an SGP4 start — its Figure 4 shows the slow convergence that follows).
// Pure: the SPS fixes and SGP4 states are computed by the caller.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/frames/state.h"
#include "core/orbit/rdekf_config.h"
#include "core/time/instant.h"

namespace ogns::orbit {

enum class InitialConditionKind { kSgp4, kSps, kSpsSgp4, kSpsCarrierPhase, kState };
const char* initialConditionKindName(InitialConditionKind k);  // "sgp4", "sps", "sps-sgp4", "sps-tdcp", "state"

// A kinematic (single-epoch) solution as the RDEKF needs it: SPS position and
// receiver clock, optionally a velocity and clock drift from carrier phase.
struct KinematicFix {
  Instant t;                                           // GPS time of the fix (the epoch time tag)
  Eigen::Vector3d r_itrf_m = Eigen::Vector3d::Zero();  // [m]
  double clock_bias_m = 0.0;                           // c b [m]
  std::optional<Eigen::Vector3d> v_itrf_mps;           // Earth-fixed velocity [m/s] (carrier phase)
  std::optional<double> clock_drift_mps;               // c f [m/s]
  int satellites = 0;
  double pdop = 0.0;
};

// Standard deviations per axis of each source.
struct InitialConditionSigmas {
  // SGP4 from a fresh TLE: the thesis measured 821 m / 3.95 m/s 3D RMSE over
  // a day (Table 1); per axis ~ 3D / sqrt(3), rounded up.
  double sgp4_position_m = 1000.0;
  double sgp4_velocity_mps = 4.0;
  // SPS (L1 C/A, broadcast): 4.6 m 3D RMSE with RTKLIB on GRACE-A (shared
  // data README), tails to ~50 m: 10 m per axis covers the tail.
  double sps_position_m = 10.0;
  double sps_clock_m = 10.0;
  // Euler-differenced velocity of two SPS fixes dt apart: sqrt(2) sigma_r / dt
  // is used, with this floor [m/s].
  double sps_velocity_floor_mps = 0.5;
  // Carrier-phase velocity: cm/s-level (time-differenced L1 phase over 10 s).
  double tdcp_velocity_mps = 0.05;
  double tdcp_clock_drift_mps = 0.05;
  // No clock information (SGP4 start): c b in [-1 ms, 1 ms] and a drift of a
  // free-running crystal (1e-6 -> 300 m/s).
  double unknown_clock_m = 3.0e5;
  double unknown_clock_drift_mps = 300.0;
};

struct InitialCondition {
  InitialConditionKind kind = InitialConditionKind::kState;
  Instant t;                              // epoch of the state
  RdekfVector x = RdekfVector::Zero();
  RdekfMatrix p = RdekfMatrix::Zero();
  std::string description;                // one line for logs and reports
};

InitialCondition initialFromSgp4(const Instant& t, const StateItrf& sgp4_itrf, const InitialConditionSigmas& s = {});
// Velocity and drift from (second - first) / dt; the state is at second.t.
// Throws Error(kInvalidArgument) when second.t <= first.t.
InitialCondition initialFromSps(const KinematicFix& first, const KinematicFix& second,
                                const InitialConditionSigmas& s = {});
// sgp4_itrf: the SGP4 state at fix.t.
InitialCondition initialFromSpsAndSgp4(const KinematicFix& fix, const StateItrf& sgp4_itrf,
                                       const InitialConditionSigmas& s = {});
// Throws Error(kInvalidArgument) when the fix carries no velocity.
InitialCondition initialFromSpsAndCarrierPhase(const KinematicFix& fix, const InitialConditionSigmas& s = {});
InitialCondition initialFromState(const Instant& t, const StateItrf& state, double clock_bias_m, double sigma_r_m,
                                  double sigma_v_mps, double sigma_clock_m = 10.0, double clock_drift_mps = 0.0,
                                  double sigma_clock_drift_mps = 1.0);

}  // namespace ogns::orbit
