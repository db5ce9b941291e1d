// Initial conditions (core/orbit/initial_conditions.h) and the evaluation
// helpers (core/orbit/rdekf_evaluation.h).

#include "core/orbit/initial_conditions.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/orbit/rdekf_evaluation.h"

namespace ogns::orbit {
namespace {

const Instant kT0 = Instant::fromGpsWeekTow(1419, 259200.0);

TEST(InitialConditionsTest, SpsVelocityByEulerDifferencing) {
  // Thesis Algorithm 3.2: v = (r - r0) / dt, f = (b - b0) / dt.
  KinematicFix a, b;
  a.t = kT0;
  b.t = kT0 + Duration::seconds(10.0);
  a.r_itrf_m = {6.8e6, 0.0, 0.0};
  b.r_itrf_m = {6.8e6, 76000.0, 100.0};
  a.clock_bias_m = 100.0;
  b.clock_bias_m = 103.0;
  const InitialCondition ic = initialFromSps(a, b);
  EXPECT_EQ(ic.kind, InitialConditionKind::kSps);
  EXPECT_TRUE(ic.t == b.t);
  EXPECT_NEAR(ic.x[kIdxVel + 1], 7600.0, 1e-9);
  EXPECT_NEAR(ic.x[kIdxVel + 2], 10.0, 1e-9);
  EXPECT_NEAR(ic.x[kIdxClockDrift], 0.3, 1e-12);
  EXPECT_EQ(ic.x.segment<3>(kIdxPos), b.r_itrf_m);
  // sigma_v = sqrt(2) * 10 m / 10 s.
  EXPECT_NEAR(std::sqrt(ic.p(kIdxVel, kIdxVel)), std::sqrt(2.0), 1e-12);
  EXPECT_THROW(initialFromSps(b, a), Error);
}

TEST(InitialConditionsTest, CombinedSources) {
  KinematicFix f;
  f.t = kT0;
  f.r_itrf_m = {6.8e6, 1.0, 2.0};
  f.clock_bias_m = 50.0;
  const StateItrf sgp4{{6.8e6 + 700.0, 0.0, 0.0}, {1.0, 7600.0, 2.0}};
  const InitialCondition a = initialFromSpsAndSgp4(f, sgp4);
  EXPECT_EQ(a.x.segment<3>(kIdxPos), f.r_itrf_m);
  EXPECT_EQ(a.x.segment<3>(kIdxVel), sgp4.v_mps);
  EXPECT_DOUBLE_EQ(std::sqrt(a.p(kIdxVel, kIdxVel)), InitialConditionSigmas{}.sgp4_velocity_mps);
  EXPECT_THROW(initialFromSpsAndCarrierPhase(f), Error);
  f.v_itrf_mps = Eigen::Vector3d(0.0, 7600.0, 1.0);
  f.clock_drift_mps = 0.2;
  const InitialCondition b = initialFromSpsAndCarrierPhase(f);
  EXPECT_EQ(b.kind, InitialConditionKind::kSpsCarrierPhase);
  EXPECT_EQ(b.x.segment<3>(kIdxVel), *f.v_itrf_mps);
  EXPECT_DOUBLE_EQ(b.x[kIdxClockDrift], 0.2);
  EXPECT_DOUBLE_EQ(std::sqrt(b.p(kIdxVel, kIdxVel)), InitialConditionSigmas{}.tdcp_velocity_mps);
  const InitialCondition c = initialFromSgp4(kT0, sgp4);
  EXPECT_DOUBLE_EQ(c.x[kIdxClockBias], 0.0);
  EXPECT_DOUBLE_EQ(std::sqrt(c.p(kIdxClockBias, kIdxClockBias)), InitialConditionSigmas{}.unknown_clock_m);
  EXPECT_STREQ(initialConditionKindName(c.kind), "sgp4");
}

TEST(RdekfEvaluationTest, RmseMaxAndConvergence) {
  std::vector<RdekfOutputState> states;
  // Error 100 m decaying to 2 m by 60 s, then 2 m, one 15 m spike at 300 s.
  for (int i = 0; i <= 600; ++i) {
    RdekfOutputState o;
    o.t = kT0 + Duration::seconds(i);
    const double e = i < 60 ? 100.0 - i * (98.0 / 60.0) : (i == 300 ? 15.0 : 2.0);
    o.s.r_m = Eigen::Vector3d(7e6 + e, 0.0, 0.0);
    o.s.v_mps = Eigen::Vector3d(0.0, 7600.0 + 0.01, 0.0);
    states.push_back(o);
  }
  const TruthFunction truth = [](const Instant&, StateItrf& s) {
    s.r_m = Eigen::Vector3d(7e6, 0.0, 0.0);
    s.v_mps = Eigen::Vector3d(0.0, 7600.0, 0.0);
    return true;
  };
  const ErrorSummary all = summarizeErrors(states, truth);
  EXPECT_EQ(all.samples, 601);
  EXPECT_DOUBLE_EQ(all.pos_max_m, 100.0);
  EXPECT_NEAR(all.vel_rmse_mps, 0.01, 1e-6);
  const ErrorSummary tail = summarizeErrors(states, truth, kT0 + Duration::seconds(400.0), kT0 + Duration::seconds(600.0));
  EXPECT_EQ(tail.samples, 201);
  EXPECT_NEAR(tail.pos_rmse_m, 2.0, 1e-6);
  EXPECT_NEAR(tail.radial_rms_m, 2.0, 1e-6);  // the error is radial here
  const ConvergenceTime c = convergenceTime(states, truth, 10.0, 100.0);
  EXPECT_TRUE(c.converged);
  EXPECT_NEAR(c.first_below_s, 56.0, 0.5);
  EXPECT_NEAR(c.stays_below_s, 56.0, 0.5);  // holds 100 s before the spike at 300 s
  const ConvergenceTime c2 = convergenceTime(states, truth, 10.0, 400.0);
  EXPECT_NEAR(c2.stays_below_s, 301.0, 1e-9);  // after the spike (to the end: 299 s < hold)
}

}  // namespace
}  // namespace ogns::orbit
