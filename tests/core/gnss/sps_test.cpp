// SPS on synthetic measurements with a known answer (tests/core/gnss/
// sps_scenario.h): thesis Algorithm 3.2, the best mode, FDE (the biased
// satellite is the one excluded), quality flags, receiver clock jumps,
// receiver class detection and the three velocity methods.
#include "core/gnss/sps.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/gps_constants.h"
#include "tests/core/gnss/sps_scenario.h"

namespace ogns {
namespace {

using test::kScenarioT0;
using test::ReceiverState;
using test::SimOptions;

struct Fixture {
  std::vector<GpsEphemeris> eph = test::syntheticConstellation();
  BroadcastEphemerisStore store;
  Fixture() { store.add(eph); }
};

SpsOptions groundOptions() {
  SpsOptions o;
  o.receiver = ReceiverClass::kGround;
  o.apply_troposphere = false;  // the synthetic data have no troposphere
  o.elevation_mask_ground_rad = 0.0;
  return o;
}

TEST(SpsSynthetic, BestModeRecoversAStaticGroundReceiverExactly) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SimOptions so;
  so.ground = true;
  SpsOptions opt = groundOptions();
  opt.smoothing = SmoothingMode::kNone;
  for (SpsObservable obs : {SpsObservable::kC1, SpsObservable::kP2, SpsObservable::kIonoFreeP1P2}) {
    opt.observable = obs;
    SpsSolver solver(f.store, opt, test::allObservables());
    SpsSolution sol;
    const SpsEpoch ep = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
    ASSERT_GE(ep.sats.size(), 6u);
    ASSERT_TRUE(solver.solve(ep, sol)) << spsObservableName(obs);
    // The TGD of each signal is applied (C1, P2) or cancels (iono-free): exact.
    EXPECT_LT((sol.r_itrf_m - site.r).norm(), 1e-3) << spsObservableName(obs);
    EXPECT_NEAR(sol.clock_bias_m, gps::kSpeedOfLight * so.dt_r_s, 1e-3);
    EXPECT_EQ(sol.quality, SpsQuality::kValidated);
    EXPECT_EQ(sol.used, static_cast<int>(ep.sats.size()));
    EXPECT_TRUE(sol.dops.valid);
    EXPECT_LT(sol.residual_rms_m, 1e-3);
    // t_gps is the time tag minus the clock bias: the true reception time.
    EXPECT_NEAR((sol.t_gps - kScenarioT0).toSeconds(), 0.0, 1e-11);
  }
}

TEST(SpsSynthetic, IonoFreeRemovesTheIonosphereAndC1Keeps) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SimOptions so;
  so.tec_l1_m = 5.0;
  SpsOptions opt = groundOptions();
  opt.smoothing = SmoothingMode::kNone;
  const SpsEpoch ep = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
  opt.observable = SpsObservable::kIonoFreeP1P2;
  SpsSolver iff(f.store, opt, test::allObservables());
  SpsSolution a;
  ASSERT_TRUE(iff.solve(ep, a));
  EXPECT_LT((a.r_itrf_m - site.r).norm(), 1e-3);
  opt.observable = SpsObservable::kC1;
  SpsSolver c1(f.store, opt, test::allObservables());
  SpsSolution b;
  ASSERT_TRUE(c1.solve(ep, b));
  // A delay common to every satellite goes into the clock, not the position.
  EXPECT_LT((b.r_itrf_m - site.r).norm(), 1e-3);
  EXPECT_NEAR(b.clock_bias_m - a.clock_bias_m, 5.0, 1e-3);
}

TEST(SpsSynthetic, FdeExcludesTheBiasedSatelliteAndRemembersIt) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SimOptions so;
  SpsOptions opt = groundOptions();
  opt.observable = SpsObservable::kIonoFreeP1P2;
  opt.smoothing = SmoothingMode::kNone;
  SpsSolver solver(f.store, opt, test::allObservables());
  const SpsEpoch clean = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
  ASSERT_GE(clean.sats.size(), 7u);
  const int bad = clean.sats[2].sat.prn;
  so.code_bias_m[bad] = 40.0;
  SpsSolution sol;
  for (int k = 0; k < 3; ++k) {
    const Instant t = kScenarioT0 + Duration::seconds(10.0 * k);
    const SpsEpoch ep = test::simulateEpoch(f.eph, t, [&](const Instant&) { return site; }, so);
    ASSERT_TRUE(solver.solve(ep, sol));
    EXPECT_EQ(sol.quality, SpsQuality::kValidatedAfterExclusion) << k;
    EXPECT_EQ(sol.excluded, 1);
    for (const SpsSatelliteResult& r : sol.sats) {
      EXPECT_EQ(r.status == SpsSatelliteStatus::kExcluded, r.sat.prn == bad) << r.sat.toString();
    }
    EXPECT_LT((sol.r_itrf_m - site.r).norm(), 1e-3);
  }
  // The fault goes away: the satellite comes back after 3 consistent epochs.
  so.code_bias_m.clear();
  std::vector<int> excluded;
  for (int k = 3; k < 8; ++k) {
    const SpsEpoch ep = test::simulateEpoch(f.eph, kScenarioT0 + Duration::seconds(10.0 * k),
                                            [&](const Instant&) { return site; }, so);
    ASSERT_TRUE(solver.solve(ep, sol));
    excluded.push_back(sol.excluded);
  }
  EXPECT_EQ(excluded, (std::vector<int>{1, 1, 1, 0, 0}));
  EXPECT_EQ(sol.quality, SpsQuality::kValidated);
  EXPECT_EQ(solver.stats().exclusions, 6);
}

TEST(SpsSynthetic, WithoutRaimTheBiasGoesIntoThePosition) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SimOptions so;
  const SpsEpoch clean = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
  so.code_bias_m[clean.sats[2].sat.prn] = 40.0;
  const SpsEpoch ep = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
  SpsOptions opt = groundOptions();
  opt.smoothing = SmoothingMode::kNone;
  opt.raim.enabled = false;
  SpsSolver solver(f.store, opt, test::allObservables());
  SpsSolution sol;
  ASSERT_TRUE(solver.solve(ep, sol));
  EXPECT_EQ(sol.quality, SpsQuality::kUnvalidated);
  EXPECT_GT((sol.r_itrf_m - site.r).norm(), 5.0);
}

TEST(SpsSynthetic, QualityFlagsFollowTheRedundancy) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SpsOptions opt = groundOptions();
  opt.smoothing = SmoothingMode::kNone;
  auto run = [&](int n, double bias) {
    SimOptions so;
    so.max_sats = n;
    const SpsEpoch clean = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
    if (bias != 0.0) so.code_bias_m[clean.sats[0].sat.prn] = bias;
    SpsSolver solver(f.store, opt, test::allObservables());
    SpsSolution sol;
    solver.solve(test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so), sol);
    return sol;
  };
  EXPECT_EQ(run(3, 0.0).quality, SpsQuality::kNoSolution);
  EXPECT_FALSE(run(3, 0.0).has_position);
  EXPECT_EQ(run(3, 0.0).sats.size(), 3u);  // reported, not dropped
  EXPECT_EQ(run(4, 0.0).quality, SpsQuality::kUnvalidated);
  EXPECT_EQ(run(5, 0.0).quality, SpsQuality::kValidated);
  // 5 satellites, one biased: detected, but an exclusion would leave 4 (no check): flagged, position kept.
  const SpsSolution s5 = run(5, 80.0);
  EXPECT_EQ(s5.quality, SpsQuality::kRaimFailed);
  EXPECT_TRUE(s5.has_position);
  EXPECT_GT(s5.raim_statistic, s5.raim_threshold);
}

TEST(SpsSynthetic, ThesisModeIsAlgorithm32) {
  Fixture f;
  const test::LeoOrbit orbit(200.0);
  auto rx = [&](const Instant& t) { return orbit.at((t - kScenarioT0).toSeconds()); };
  SimOptions so;
  so.ground = false;
  so.dt_r_s = 2e-4;
  SpsOptions opt;
  opt.mode = SpsMode::kThesis;
  SpsSolver solver(f.store, opt, test::allObservables());
  SpsSolution s0, s1;
  ASSERT_TRUE(solver.solve(test::simulateEpoch(f.eph, kScenarioT0 + Duration::seconds(10.0), rx, so), s0));
  ASSERT_TRUE(solver.solve(test::simulateEpoch(f.eph, kScenarioT0 + Duration::seconds(20.0), rx, so), s1));
  const ReceiverState truth = rx(kScenarioT0 + Duration::seconds(20.0));
  // Eq. 3.2 with theta from the raw pseudorange mis-rotates each satellite
  // by omega (dt_r - b_s) |r_xy| (~0.5 m here): metres, not millimetres.
  const double err = (s1.r_itrf_m - truth.r).norm();
  EXPECT_LT(err, 3.0);
  EXPECT_GT(err, 1e-3);
  EXPECT_EQ(s1.quality, SpsQuality::kUnvalidated);
  EXPECT_TRUE(s1.converged);
  // Finite-difference velocity: the mean over the 10 s, i.e. lagging the
  // true velocity by about a dt / 2 (the thesis's 42 m/s).
  ASSERT_TRUE(s1.has_velocity);
  EXPECT_EQ(s1.velocity_method, VelocityMethod::kFiniteDifference);
  const double verr = (s1.v_itrf_mps - truth.v).norm();
  EXPECT_GT(verr, 35.0);
  EXPECT_LT(verr, 50.0);
  // solveThesisLeastSquares stops at |dr| <= 1e-3 m.
  const ThesisFix fx = solveThesisLeastSquares({}, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_FALSE(fx.converged);
}

TEST(SpsSynthetic, LeoBestModeDetectsSpaceAndGetsMillimetreVelocityFromPhase) {
  Fixture f;
  const test::LeoOrbit orbit(200.0);
  auto rx = [&](const Instant& t) { return orbit.at((t - kScenarioT0).toSeconds()); };
  SimOptions so;
  so.ground = false;
  so.tec_l1_m = 3.0;
  SpsOptions opt;  // auto receiver class, auto observable (iono-free), TDCP velocity
  SpsAvailability a = test::allObservables();
  a.d1 = false;  // like GRACE: phase, no Doppler
  SpsSolver solver(f.store, opt, a);
  EXPECT_EQ(solver.observable(), SpsObservable::kIonoFreeP1P2);
  EXPECT_EQ(solver.smoothing(), SmoothingMode::kIonoFree);
  EXPECT_EQ(solver.velocityMethod(), VelocityMethod::kCarrierPhase);
  SpsSolution sol;
  for (int k = 1; k <= 6; ++k) {
    const Instant t = kScenarioT0 + Duration::seconds(10.0 * k);
    ASSERT_TRUE(solver.solve(test::simulateEpoch(f.eph, t, rx, so), sol));
    const ReceiverState truth = rx(t);
    EXPECT_LT((sol.r_itrf_m - truth.r).norm(), 2e-3) << k;
    if (k > 1) {
      ASSERT_TRUE(sol.has_velocity);
      EXPECT_EQ(sol.velocity_method, VelocityMethod::kCarrierPhase);
      EXPECT_LT((sol.v_itrf_mps - truth.v).norm(), 2e-3) << k;  // the free-fall correction is exact to ~1e-4
      EXPECT_NEAR(sol.clock_drift_mps, 0.0, 1e-3);
    }
  }
  EXPECT_EQ(solver.receiverClass(), ReceiverClass::kSpace);
  EXPECT_EQ(sol.receiver, ReceiverClass::kSpace);
}

TEST(SpsSynthetic, FiniteDifferenceAndDopplerVelocity) {
  Fixture f;
  const test::LeoOrbit orbit(200.0);
  auto rx = [&](const Instant& t) { return orbit.at((t - kScenarioT0).toSeconds()); };
  SimOptions so;
  so.ground = false;
  for (VelocityMethod m : {VelocityMethod::kFiniteDifference, VelocityMethod::kDoppler}) {
    SpsOptions opt;
    opt.velocity = m;
    SpsSolver solver(f.store, opt, test::allObservables());
    SpsSolution sol;
    for (int k = 1; k <= 3; ++k) {
      const Instant t = kScenarioT0 + Duration::seconds(10.0 * k);
      ASSERT_TRUE(solver.solve(test::simulateEpoch(f.eph, t, rx, so), sol));
    }
    ASSERT_TRUE(sol.has_velocity);
    EXPECT_EQ(sol.velocity_method, m);
    const ReceiverState truth = rx(kScenarioT0 + Duration::seconds(30.0));
    // Noise-free positions: the corrected finite difference is as good as the phase.
    EXPECT_LT((sol.v_itrf_mps - truth.v).norm(), 5e-3) << velocityMethodName(m);
  }
}

TEST(SpsSynthetic, ReceiverClockJumpsAreDetectedAndKeptOutOfTheDrift) {
  Fixture f;
  const test::LeoOrbit orbit(200.0);
  auto rx = [&](const Instant& t) { return orbit.at((t - kScenarioT0).toSeconds()); };
  SpsOptions opt;
  opt.receiver = ReceiverClass::kSpace;
  SpsAvailability a = test::allObservables();
  a.d1 = false;
  SpsSolver solver(f.store, opt, a);
  SpsSolution sol;
  constexpr double kMs = 1e-3 * gps::kSpeedOfLight;
  for (int k = 1; k <= 6; ++k) {
    SimOptions so;
    so.ground = false;
    // A BlackJack-style 1 ms step of the receiver clock at epoch 4: the time
    // tag, code and phase all move with it.
    if (k >= 4) so.dt_r_s += 1e-3;
    const Instant t = kScenarioT0 + Duration::seconds(10.0 * k);
    ASSERT_TRUE(solver.solve(test::simulateEpoch(f.eph, t, rx, so), sol));
    const ReceiverState truth = rx(t);
    EXPECT_LT((sol.r_itrf_m - truth.r).norm(), 2e-3) << k;
    EXPECT_EQ(sol.clock_jump, k == 4) << k;
    if (k == 4) {
      EXPECT_NEAR(sol.clock_jump_m, kMs, 1.0);
    }
    if (k > 1) {
      EXPECT_LT((sol.v_itrf_mps - truth.v).norm(), 2e-3) << k;
      EXPECT_NEAR(sol.clock_drift_mps, 0.0, 0.01) << k;
    }
  }
  EXPECT_EQ(solver.stats().clock_jumps, 1);
}

TEST(SpsSynthetic, ACodeOnlyClockStepDoesNotDisturbTheSmoothers) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SpsOptions opt = groundOptions();
  opt.observable = SpsObservable::kIonoFreeP1P2;  // iono-free smoothing with the phases
  SpsSolver solver(f.store, opt, test::allObservables());
  SpsSolution sol;
  for (int k = 0; k < 8; ++k) {
    SimOptions so;
    if (k >= 4) {
      // The receiver clock steps by 0.5 ms and the time tags and codes show
      // it, the accumulated phases do not (receivers that steer the clock
      // by code-phase adjustments only).
      so.dt_r_s += 0.5e-3;
      so.phase_clock_jump_m = -0.5e-3 * gps::kSpeedOfLight;
    }
    ASSERT_TRUE(solver.solve(
        test::simulateEpoch(f.eph, kScenarioT0 + Duration::seconds(10.0 * k), [&](const Instant&) { return site; }, so),
        sol));
    EXPECT_LT((sol.r_itrf_m - site.r).norm(), 2e-3) << k;
  }
  EXPECT_EQ(solver.stats().code_phase_jumps, 1);
  EXPECT_GE(sol.sats.front().smoothing_count, 8);  // the arcs survived
}

TEST(SpsSynthetic, ImpossibleChoicesAreRefusedWithTheReason) {
  Fixture f;
  SpsAvailability c1_only{};
  c1_only.c1 = true;
  SpsOptions opt;
  opt.observable = SpsObservable::kIonoFreeP1P2;
  EXPECT_THROW(SpsSolver(f.store, opt, c1_only), Error);
  opt.observable = SpsObservable::kAuto;
  opt.velocity = VelocityMethod::kDoppler;
  EXPECT_THROW(SpsSolver(f.store, opt, c1_only), Error);
  opt.velocity = VelocityMethod::kAuto;
  SpsSolver s(f.store, opt, c1_only);
  EXPECT_EQ(s.observable(), SpsObservable::kC1);
  EXPECT_EQ(s.smoothing(), SmoothingMode::kNone);
  EXPECT_EQ(s.velocityMethod(), VelocityMethod::kFiniteDifference);
  SpsOptions th;
  th.mode = SpsMode::kThesis;
  th.observable = SpsObservable::kP1;
  EXPECT_THROW(SpsSolver(f.store, th, test::allObservables()), Error);
}

TEST(SpsSynthetic, GroundReceiverIsDetectedAndCorrectedForTheTroposphere) {
  Fixture f;
  const ReceiverState site = test::groundSite();
  SimOptions so;
  so.ground_mask_rad = 0.2;
  const SpsEpoch ep = test::simulateEpoch(f.eph, kScenarioT0, [&](const Instant&) { return site; }, so);
  SpsOptions opt;  // auto: detects ground, applies Saastamoinen (the data have none)
  opt.smoothing = SmoothingMode::kNone;
  SpsSolver solver(f.store, opt, test::allObservables());
  SpsSolution sol;
  ASSERT_TRUE(solver.solve(ep, sol));
  EXPECT_EQ(solver.receiverClass(), ReceiverClass::kGround);
  // The model's ~2.4 m zenith delay, absent from the data, moves the fix by
  // metres, mostly in height (the common part goes into the clock).
  const Eigen::Vector3d d = sol.r_itrf_m - site.r;
  const double up = d.dot(site.r.normalized());
  EXPECT_GT(std::abs(up), 1.0);
  EXPECT_LT(std::abs(up), 15.0);
  EXPECT_GT(std::abs(up), 0.8 * d.norm());
}

}  // namespace
}  // namespace ogns
