// SPS kinematic fixes for the RDEKF (core/orbit/rdekf_sps.h): the move to
// the filter's time tag and centre of mass, the choice of the fix for each
// initial-condition kind, and the re-initialisation source. The SPS solver
// itself is tested in tests/core/gnss; its run on GRACE-A with the filter is
// in tests/server/cmd_rdekf_ref_test.cpp.

#include "core/orbit/rdekf_sps.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/gnss/gps_constants.h"
#include "core/gnss/velocity.h"

namespace ogns::orbit {
namespace {

const Instant kT0 = Instant::fromGpsWeekTow(1419, 259200.0);

SpsSolution solution(double t_s, SpsQuality q, VelocityMethod vm) {
  SpsSolution s;
  s.t_tag = kT0 + Duration::seconds(t_s);
  s.has_position = true;
  s.quality = q;
  s.r_itrf_m = Eigen::Vector3d(6.8e6, 7600.0 * t_s, 0.0);
  s.clock_bias_m = gps::kSpeedOfLight * 1e-6;  // 1 us
  s.has_velocity = vm != VelocityMethod::kNone;
  s.velocity_method = vm;
  s.v_itrf_mps = Eigen::Vector3d(0.0, 7600.0, 0.0);
  s.clock_drift_mps = 0.25;
  s.used = 9;
  return s;
}

TEST(RdekfSpsTest, FixIsMovedToTheTimeTagAndTheCentreOfMass) {
  SpsFixOptions o;
  o.antenna_up_m = 0.45;
  const SpsSolution s = solution(0.0, SpsQuality::kValidated, VelocityMethod::kCarrierPhase);
  const std::optional<KinematicFix> f = kinematicFixFromSps(s, o);
  ASSERT_TRUE(f);
  // r = r_ant + (v + w x r) b - d_up r/|r|: w x r = (0, 495.9 m/s, 0), b = 1 us.
  const double w_r = gps::kOmegaEarth * 6.8e6;
  EXPECT_NEAR(f->r_itrf_m.x(), 6.8e6 - 0.45, 1e-6);
  EXPECT_NEAR(f->r_itrf_m.y(), (7600.0 + w_r) * 1e-6, 1e-9);
  EXPECT_NEAR(f->r_itrf_m.z(), 0.0, 1e-12);
  ASSERT_TRUE(f->v_itrf_mps);
  EXPECT_EQ(*f->v_itrf_mps, s.v_itrf_mps);
  EXPECT_DOUBLE_EQ(*f->clock_drift_mps, 0.25);
  EXPECT_EQ(f->satellites, 9);
  EXPECT_TRUE(f->t == s.t_tag);
  o.to_filter_convention = false;
  EXPECT_EQ(kinematicFixFromSps(s, o)->r_itrf_m, s.r_itrf_m);
}

TEST(RdekfSpsTest, OnlyValidatedFixesAndOnlyPhaseVelocities) {
  const SpsFixOptions o;
  EXPECT_FALSE(kinematicFixFromSps(solution(0.0, SpsQuality::kUnvalidated, VelocityMethod::kNone), o));
  EXPECT_FALSE(kinematicFixFromSps(solution(0.0, SpsQuality::kRaimFailed, VelocityMethod::kNone), o));
  EXPECT_TRUE(kinematicFixFromSps(solution(0.0, SpsQuality::kValidatedAfterExclusion, VelocityMethod::kNone), o));
  SpsSolution none = solution(0.0, SpsQuality::kValidated, VelocityMethod::kNone);
  none.has_position = false;
  EXPECT_FALSE(kinematicFixFromSps(none, o));
  SpsFixOptions lax;
  lax.require_validated = false;
  EXPECT_TRUE(kinematicFixFromSps(solution(0.0, SpsQuality::kUnvalidated, VelocityMethod::kNone), lax));
  // Finite-difference velocities are not carrier-phase velocities.
  const auto fd = kinematicFixFromSps(solution(0.0, SpsQuality::kValidated, VelocityMethod::kFiniteDifference), o);
  ASSERT_TRUE(fd);
  EXPECT_FALSE(fd->v_itrf_mps);
  EXPECT_TRUE(kinematicFixFromSps(solution(0.0, SpsQuality::kValidated, VelocityMethod::kDoppler), o)->v_itrf_mps);
}

SpsFixSeries series() {
  // t0: position only; t0 + 10 s: with carrier-phase velocity; t0 + 20 s:
  // position only; t0 + 60 s: position only (40 s gap).
  SpsFixOptions o;
  o.to_filter_convention = false;
  SpsFixSeries s;
  s.fixes.push_back(*kinematicFixFromSps(solution(0.0, SpsQuality::kValidated, VelocityMethod::kNone), o));
  s.fixes.push_back(*kinematicFixFromSps(solution(10.0, SpsQuality::kValidated, VelocityMethod::kCarrierPhase), o));
  s.fixes.push_back(*kinematicFixFromSps(solution(20.0, SpsQuality::kValidated, VelocityMethod::kNone), o));
  s.fixes.push_back(*kinematicFixFromSps(solution(60.0, SpsQuality::kValidated, VelocityMethod::kNone), o));
  s.description = "test fixes";
  return s;
}

TEST(RdekfSpsTest, InitialConditionPicksTheFirstSuitableFix) {
  const SpsFixSeries s = series();
  const InitialCondition tdcp = initialFromSpsFixes(s, InitialConditionKind::kSpsCarrierPhase, kT0);
  EXPECT_EQ(tdcp.kind, InitialConditionKind::kSpsCarrierPhase);
  EXPECT_TRUE(tdcp.t == kT0 + Duration::seconds(10.0));
  EXPECT_DOUBLE_EQ(tdcp.x[kIdxVel + 1], 7600.0);
  EXPECT_DOUBLE_EQ(tdcp.x[kIdxClockDrift], 0.25);
  EXPECT_NE(tdcp.description.find("test fixes"), std::string::npos);

  // Two fixes 10 s apart, the velocity of the difference with the free-fall correction.
  const InitialCondition sps = initialFromSpsFixes(s, InitialConditionKind::kSps, kT0);
  EXPECT_EQ(sps.kind, InitialConditionKind::kSps);
  EXPECT_TRUE(sps.t == kT0 + Duration::seconds(10.0));
  const Eigen::Vector3d expected = endpointVelocity(s.fixes[1].r_itrf_m - s.fixes[0].r_itrf_m, 10.0,
                                                    s.fixes[0].r_itrf_m, s.fixes[1].r_itrf_m, true);
  EXPECT_LT((sps.x.segment<3>(kIdxVel) - expected).norm(), 1e-9);
  // From t0 + 15 s: the pair (20, 60) is 40 s apart, beyond the 30 s limit.
  EXPECT_THROW(initialFromSpsFixes(s, InitialConditionKind::kSps, kT0 + Duration::seconds(15.0)), Error);
  // No carrier-phase velocity after t0 + 10 s.
  EXPECT_THROW(initialFromSpsFixes(s, InitialConditionKind::kSpsCarrierPhase, kT0 + Duration::seconds(11.0)), Error);

  // SPS + SGP4: the first fix where SGP4 gives a state.
  EXPECT_THROW(initialFromSpsFixes(s, InitialConditionKind::kSpsSgp4, kT0), Error);
  const Sgp4StateFunction sgp4 = [](const Instant& t) -> std::optional<StateItrf> {
    if (t < kT0 + Duration::seconds(5.0)) return std::nullopt;
    return StateItrf{{6.8e6, 0.0, 0.0}, {1.0, 7601.0, 2.0}};
  };
  const InitialCondition ss = initialFromSpsFixes(s, InitialConditionKind::kSpsSgp4, kT0, sgp4);
  EXPECT_TRUE(ss.t == kT0 + Duration::seconds(10.0));
  EXPECT_DOUBLE_EQ(ss.x[kIdxVel + 1], 7601.0);
  EXPECT_EQ(ss.x.segment<3>(kIdxPos), s.fixes[1].r_itrf_m);
  EXPECT_THROW(initialFromSpsFixes(s, InitialConditionKind::kSgp4, kT0), Error);
}

TEST(RdekfSpsTest, ReinitialisationFromTheFixOfTheEpoch) {
  const SpsFixSeries s = series();
  const SpsFixReinit reinit(s);
  MeasurementEpoch e;
  e.t = kT0 + Duration::seconds(10.0);
  const std::optional<InitialCondition> a = reinit.at(e);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, InitialConditionKind::kSpsCarrierPhase);
  e.t = kT0 + Duration::seconds(20.0);  // no velocity: the difference to the fix 10 s before
  const std::optional<InitialCondition> b = reinit.at(e);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->kind, InitialConditionKind::kSps);
  e.t = kT0 + Duration::seconds(60.0);  // previous fix 40 s before: none
  EXPECT_FALSE(reinit.at(e));
  e.t = kT0 + Duration::seconds(5.0);   // no fix at this epoch
  EXPECT_FALSE(reinit.at(e));
  e.t = kT0;                            // the first fix, no velocity, nothing before
  EXPECT_FALSE(reinit.at(e));
}

}  // namespace
}  // namespace ogns::orbit
