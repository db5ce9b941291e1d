#include "core/orbit/initial_conditions.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace ogns::orbit {

const char* initialConditionKindName(InitialConditionKind k) {
  switch (k) {
    case InitialConditionKind::kSgp4: return "sgp4";
    case InitialConditionKind::kSps: return "sps";
    case InitialConditionKind::kSpsSgp4: return "sps-sgp4";
    case InitialConditionKind::kSpsCarrierPhase: return "sps-tdcp";
    case InitialConditionKind::kState: return "state";
  }
  return "unknown";
}

namespace {

InitialCondition make(InitialConditionKind kind, const Instant& t, const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                      double cb, double cf, double sr, double sv, double scb, double scf) {
  InitialCondition ic;
  ic.kind = kind;
  ic.t = t;
  ic.x.segment<3>(kIdxPos) = r;
  ic.x.segment<3>(kIdxVel) = v;
  ic.x[kIdxClockBias] = cb;
  ic.x[kIdxClockDrift] = cf;
  for (int i = 0; i < 3; ++i) {
    ic.p(kIdxPos + i, kIdxPos + i) = sr * sr;
    ic.p(kIdxVel + i, kIdxVel + i) = sv * sv;
  }
  ic.p(kIdxClockBias, kIdxClockBias) = scb * scb;
  ic.p(kIdxClockDrift, kIdxClockDrift) = scf * scf;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s at %s: sigma r %.3g m, v %.3g m/s, c b %.3g m, c f %.3g m/s",
                initialConditionKindName(kind), t.toIso8601(1).c_str(), sr, sv, scb, scf);
  ic.description = buf;
  return ic;
}

}  // namespace

InitialCondition initialFromSgp4(const Instant& t, const StateItrf& sgp4_itrf, const InitialConditionSigmas& s) {
  return make(InitialConditionKind::kSgp4, t, sgp4_itrf.r_m, sgp4_itrf.v_mps, 0.0, 0.0, s.sgp4_position_m,
              s.sgp4_velocity_mps, s.unknown_clock_m, s.unknown_clock_drift_mps);
}

InitialCondition initialFromSps(const KinematicFix& first, const KinematicFix& second, const InitialConditionSigmas& s) {
  const double dt = (second.t - first.t).toSeconds();
  if (!(dt > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "SPS initial condition needs two fixes in time order",
                ErrorContext{"", 0, 0, "sps fixes", "second.t > first.t", std::to_string(dt) + " s apart"});
  }
  // Thesis Algorithm 3.2: v = (r - r0) / dt, f = (b - b0) / dt.
  const Eigen::Vector3d v = (second.r_itrf_m - first.r_itrf_m) / dt;
  const double cf = (second.clock_bias_m - first.clock_bias_m) / dt;
  const double sv = std::max(std::sqrt(2.0) * s.sps_position_m / dt, s.sps_velocity_floor_mps);
  const double scf = std::max(std::sqrt(2.0) * s.sps_clock_m / dt, s.sps_velocity_floor_mps);
  return make(InitialConditionKind::kSps, second.t, second.r_itrf_m, v, second.clock_bias_m, cf, s.sps_position_m, sv,
              s.sps_clock_m, scf);
}

InitialCondition initialFromSpsAndSgp4(const KinematicFix& fix, const StateItrf& sgp4_itrf,
                                       const InitialConditionSigmas& s) {
  return make(InitialConditionKind::kSpsSgp4, fix.t, fix.r_itrf_m, sgp4_itrf.v_mps, fix.clock_bias_m,
              fix.clock_drift_mps.value_or(0.0), s.sps_position_m, s.sgp4_velocity_mps, s.sps_clock_m,
              fix.clock_drift_mps ? s.tdcp_clock_drift_mps : s.unknown_clock_drift_mps);
}

InitialCondition initialFromSpsAndCarrierPhase(const KinematicFix& fix, const InitialConditionSigmas& s) {
  if (!fix.v_itrf_mps) {
    throw Error(ErrorCode::kInvalidArgument,
                "SPS fix has no carrier-phase velocity (needs L1 phase at two consecutive epochs); use --ic sps or "
                "sps-sgp4",
                ErrorContext{"", 0, 0, "ic", "a fix with velocity", "position-only fix at " + fix.t.toIso8601(1)});
  }
  return make(InitialConditionKind::kSpsCarrierPhase, fix.t, fix.r_itrf_m, *fix.v_itrf_mps, fix.clock_bias_m,
              fix.clock_drift_mps.value_or(0.0), s.sps_position_m, s.tdcp_velocity_mps, s.sps_clock_m,
              fix.clock_drift_mps ? s.tdcp_clock_drift_mps : s.unknown_clock_drift_mps);
}

InitialCondition initialFromState(const Instant& t, const StateItrf& state, double clock_bias_m, double sigma_r_m,
                                  double sigma_v_mps, double sigma_clock_m, double clock_drift_mps,
                                  double sigma_clock_drift_mps) {
  return make(InitialConditionKind::kState, t, state.r_m, state.v_mps, clock_bias_m, clock_drift_mps, sigma_r_m,
              sigma_v_mps, sigma_clock_m, sigma_clock_drift_mps);
}

}  // namespace ogns::orbit
