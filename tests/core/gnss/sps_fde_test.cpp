// SPS fault detection and exclusion with protection levels and the
// separability check (issue 19 item 4): core/gnss/raim.h raimProtection,
// separabilityGroup, noncentralChiSquareCdf; core/gnss/sps.h.
//
// References: the noncentral chi-square with one degree of freedom has the
// closed form F(x; 1, l) = Phi(sqrt x - sqrt l) - Phi(-sqrt x - sqrt l)
// (Johnson, Kotz & Balakrishnan 1995, ch. 29); the slope-based fault term
// (Brown & Chin 1997; Walter & Enge 1995) is recomputed here with dense
// matrices. Simulated days (core/sim, `ogns simulate` defaults plus dual
// frequency and cycle slips): no fix above 30 m (the bound), and
// the fraction of validated epochs whose 3-D error is within the 3-D
// protection level, printed and asserted >= 99 %. "Fix" = a published one:
// the epochs FDE could not clear (kRaimFailed) keep a position for
// diagnostics but are not published (api/od_run_service.cpp, the fine
// navigator), and are counted apart.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/gnss/raim.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/sim/mission_simulator.h"
#include "tests/core/gnss/sps_scenario.h"

namespace ogns {
namespace {

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(RaimProtection, NoncentralChiSquareMatchesTheOneDofClosedForm) {
  for (double lambda : {0.5, 4.0, 25.0, 80.0}) {
    for (double x : {0.3, 2.0, 10.83, 40.0}) {
      const double ref = phi(std::sqrt(x) - std::sqrt(lambda)) - phi(-std::sqrt(x) - std::sqrt(lambda));
      EXPECT_NEAR(noncentralChiSquareCdf(x, 1, lambda), ref, 1e-10) << "x " << x << " lambda " << lambda;
    }
  }
  // lambda = 0 is the central distribution.
  EXPECT_NEAR(noncentralChiSquareCdf(7.0, 4, 0.0), chiSquareCdf(7.0, 4), 1e-15);
  EXPECT_THROW(noncentralChiSquareCdf(1.0, 0, 1.0), Error);
}

TEST(RaimProtection, DetectionTableMeetsTheMissedDetectionProbability) {
  const RaimDetectionTable t(1e-3, 1e-3, 1e-7);
  for (int dof : {1, 2, 5, 12, 40}) {
    EXPECT_NEAR(noncentralChiSquareCdf(t.threshold(dof), dof, t.lambda(dof)), 1e-3, 1e-8) << dof;
  }
  // dof 1: sqrt(lambda) = z(P_fa/2) + z(P_md) = 3.2905 + 3.0902 (one-dimensional test).
  EXPECT_NEAR(std::sqrt(t.lambda(1)), 3.2905 + 3.0902, 2e-3);
  EXPECT_NEAR(t.faultFreeK(1), 5.3267, 1e-3);  // DO-229 K_V at 1e-7
  EXPECT_GT(t.lambda(8), t.lambda(2));
  EXPECT_THROW(RaimDetectionTable(1e-3, 0.0), Error);
}

struct Geometry {
  std::vector<Eigen::Vector4d> g;
  std::vector<double> sigma;
};

Geometry geometry() {
  Geometry s;
  const double el[] = {80, 45, 30, 20, 10, 5, 60, 15}, az[] = {0, 40, 100, 170, 220, 290, 250, 330};
  for (int i = 0; i < 8; ++i) {
    const double e = el[i] * M_PI / 180, a = az[i] * M_PI / 180;
    const Eigen::Vector3d u(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e));  // ENU
    s.g.emplace_back(-u.x(), -u.y(), -u.z(), 1.0);
    s.sigma.push_back(0.5 / std::sin(std::max(e, 0.1)));
  }
  return s;
}

TEST(RaimProtection, FaultTermIsTheLargestSlopeTimesPbias) {
  const Geometry s = geometry();
  const RaimDetectionTable t;
  const RaimProtection p = raimProtection(s.g, s.sigma, Eigen::Matrix3d::Identity(), t);
  ASSERT_TRUE(p.valid);
  EXPECT_EQ(p.dof, 4);
  // Dense: K = (G^T W G)^-1 G^T W, P = G K; bias MDB_i on satellite i.
  const auto n = static_cast<Eigen::Index>(s.g.size());
  Eigen::MatrixXd g(n, 4);
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    g.row(i) = s.g[static_cast<std::size_t>(i)].transpose();
    w(i) = 1.0 / std::pow(s.sigma[static_cast<std::size_t>(i)], 2);
  }
  const Eigen::MatrixXd k = (g.transpose() * w.asDiagonal() * g).inverse() * g.transpose() * w.asDiagonal();
  const Eigen::MatrixXd pm = g * k;
  double f3 = 0.0, fv = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double mdb = s.sigma[static_cast<std::size_t>(i)] * std::sqrt(t.lambda(4) / (1.0 - pm(i, i)));
    // The residual test's noncentrality for that bias is lambda_det.
    Eigen::VectorXd bias = Eigen::VectorXd::Zero(n);
    bias(i) = mdb;
    const Eigen::VectorXd v = bias - pm * bias;
    EXPECT_NEAR(v.dot(w.asDiagonal() * v), t.lambda(4), 1e-9 * t.lambda(4));
    f3 = std::max(f3, (k.col(i).head(3) * mdb).norm());
    fv = std::max(fv, std::abs(k(2, i)) * mdb);
  }
  EXPECT_NEAR(p.pl3d_m, std::max(f3, p.pl3d_ff_m), 1e-9);
  EXPECT_NEAR(p.vpl_m, std::max(fv, p.vpl_ff_m), 1e-9);
  EXPECT_GE(p.pl3d_m, p.hpl_m);
  // No redundancy: nothing can be bounded.
  const std::vector<Eigen::Vector4d> g4(s.g.begin(), s.g.begin() + 4);
  const std::vector<double> s4(s.sigma.begin(), s.sigma.begin() + 4);
  const RaimProtection p4 = raimProtection(g4, s4, Eigen::Matrix3d::Identity(), t);
  EXPECT_TRUE(p4.valid);
  EXPECT_TRUE(std::isnan(p4.pl3d_m));
  EXPECT_GT(p4.pl3d_ff_m, 0.0);
}

TEST(RaimProtection, SeparabilityGroupsOnlyWhatTheDataCannotTellApart) {
  Geometry s = geometry();
  // A 20 m bias on a well-determined satellite: separable (group of one).
  std::vector<double> v(s.g.size(), 0.0);
  const auto n = static_cast<Eigen::Index>(s.g.size());
  Eigen::MatrixXd g(n, 4);
  Eigen::VectorXd w(n), y = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    g.row(i) = s.g[static_cast<std::size_t>(i)].transpose();
    w(i) = 1.0 / std::pow(s.sigma[static_cast<std::size_t>(i)], 2);
  }
  y(1) = 20.0;
  const Eigen::VectorXd r = y - g * (g.transpose() * w.asDiagonal() * g).ldlt().solve(g.transpose() * w.asDiagonal() * y);
  for (Eigen::Index i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = r(i);
  std::vector<std::uint8_t> grp(s.g.size());
  double rho = 0.0;
  EXPECT_EQ(separabilityGroup(s.g, s.sigma, v, 2.0, grp, rho), 1);
  int size = 0;
  for (auto x : grp) size += x;
  EXPECT_EQ(size, 1);
  // One degree of freedom (5 satellites): every w-test is the same up to its
  // sign (|rho| = 1), a fault can be detected but not identified.
  const std::vector<Eigen::Vector4d> g5(s.g.begin(), s.g.begin() + 5);
  const std::vector<double> s5(s.sigma.begin(), s.sigma.begin() + 5);
  std::vector<double> v5{3.0, -1.0, 0.5, 2.0, -0.7};
  std::vector<std::uint8_t> grp5(5);
  ASSERT_GE(separabilityGroup(g5, s5, v5, 2.0, grp5, rho), 0);
  for (auto x : grp5) EXPECT_EQ(x, 1);
  EXPECT_GT(rho, 0.999);
}

// The exclusion memory carried to a new solver (core/ogns/rdekf_fine_navigator.h
// does it from one receiver window to the next): a satellite found faulty
// stays out of the next window's first fix, which a fresh solver uses.
TEST(SpsExclusionMemory, SuspectsCarryOverToANewSolverAndFixesGetProtectionLevels) {
  const std::vector<GpsEphemeris> eph = test::syntheticConstellation();
  BroadcastEphemerisStore store;
  store.add(eph);
  const test::ReceiverState site = test::groundSite();
  SpsOptions opt;
  opt.receiver = ReceiverClass::kGround;
  opt.apply_troposphere = false;
  opt.elevation_mask_ground_rad = 0.0;
  opt.observable = SpsObservable::kIonoFreeP1P2;
  opt.smoothing = SmoothingMode::kNone;
  test::SimOptions so;
  const SpsEpoch clean = test::simulateEpoch(eph, test::kScenarioT0, [&](const Instant&) { return site; }, so);
  ASSERT_GE(clean.sats.size(), 7u);
  const int bad = clean.sats[2].sat.prn;
  so.code_bias_m[bad] = 40.0;
  SpsSolver first(store, opt, test::allObservables());
  SpsSolution sol;
  ASSERT_TRUE(first.solve(test::simulateEpoch(eph, test::kScenarioT0, [&](const Instant&) { return site; }, so), sol));
  EXPECT_EQ(sol.quality, SpsQuality::kValidatedAfterExclusion);
  EXPECT_TRUE(std::isfinite(sol.pl3d_m));
  EXPECT_GE(sol.pl3d_m, sol.hpl_m);
  EXPECT_LE((sol.r_itrf_m - site.r).norm(), sol.pl3d_m);
  const std::vector<SatelliteId> suspects = first.suspects();
  ASSERT_EQ(suspects.size(), 1u);
  EXPECT_EQ(suspects[0].prn, bad);
  // The next window: the fault is still there but small (3 m, below what the
  // test detects); a fresh solver uses the satellite, one with the memory
  // holds it out.
  so.code_bias_m[bad] = 3.0;
  const Instant t1 = test::kScenarioT0 + Duration::seconds(3600.0);
  const SpsEpoch ep = test::simulateEpoch(eph, t1, [&](const Instant&) { return site; }, so);
  SpsSolver fresh(store, opt, test::allObservables()), carried(store, opt, test::allObservables());
  carried.markSuspect(suspects);
  SpsSolution a, b;
  ASSERT_TRUE(fresh.solve(ep, a));
  ASSERT_TRUE(carried.solve(ep, b));
  EXPECT_EQ(a.excluded, 0);
  EXPECT_EQ(b.excluded, 1);
  EXPECT_LT((b.r_itrf_m - site.r).norm(), (a.r_itrf_m - site.r).norm());
}

// --- simulated low orbits with cycle slips -----------------------------------
struct SimCase {
  double altitude_km;
  std::uint64_t seed;
  double slip_probability;
  double bound_m = 30.0;  // the bound; see the one exception below
};

struct SimResult {
  std::size_t fixes = 0, validated = 0, bounded = 0, ambiguous = 0, failed = 0;
  double max_err_m = 0.0, max_validated_m = 0.0, rmse_m = 0.0;
};

SimResult runCase(const SimCase& c, double hours) {
  sim::MissionScenario sc;
  sc.hours = hours;
  sc.truth.step_s = 10.0;
  sc.seed = c.seed;
  sc.sso.altitude_m = c.altitude_km * 1e3;
  sc.receiver.dual_frequency = true;
  sc.receiver.cycle_slip_probability = c.slip_probability;
  sim::MissionSimulator simulator(sc);
  std::vector<ObservationEpoch> epochs;
  std::vector<sim::EpochTruth> truth;
  simulator.run([&](const ObservationEpoch& e, const sim::EpochTruth& t) {
    epochs.push_back(e);
    truth.push_back(t);
  });
  ObservationHeader h;
  h.version = 3.04;
  h.major_version = 3;
  h.types = {simulator.observationTypes()};
  h.interval_s = sc.receiver.interval_s;
  h.time_system = ObsTimeSystem::kGps;
  SpsMeasurementExtractor ex(h);
  SpsSolver solver(simulator.gpsStore(), SpsOptions{}, ex.availability(), simulator.navHeader().gps_klobuchar);
  SpsEpoch se;
  SpsSolution sol;
  SimResult r;
  double ss = 0.0;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    ex.extract(epochs[k], se);
    solver.solve(se, sol);
    if (!sol.has_position) continue;
    if (sol.quality == SpsQuality::kRaimFailed) {
      ++r.failed;
      continue;
    }
    const double e = (sol.r_itrf_m - truth[k].r_antenna_itrf_m).norm();
    ++r.fixes;
    ss += e * e;
    r.max_err_m = std::max(r.max_err_m, e);
    if (sol.fde_ambiguous) ++r.ambiguous;
    if (sol.quality == SpsQuality::kValidated || sol.quality == SpsQuality::kValidatedAfterExclusion) {
      ++r.validated;
      r.max_validated_m = std::max(r.max_validated_m, e);
      if (std::isfinite(sol.pl3d_m) && e <= sol.pl3d_m) ++r.bounded;
    }
  }
  r.rmse_m = r.fixes ? std::sqrt(ss / static_cast<double>(r.fixes)) : 0.0;
  std::printf("[ sps-fde ] %3.0f km seed %llu slips %.2f, %.0f h: %zu fixes (%zu raim_failed apart), RMSE %.2f m, max %.2f m (validated %.2f m), "
              "ambiguous %zu, PL3D bounds %zu of %zu validated (%.3f %%)\n",
              c.altitude_km, static_cast<unsigned long long>(c.seed), c.slip_probability, hours, r.fixes, r.failed, r.rmse_m,
              r.max_err_m, r.max_validated_m, r.ambiguous, r.bounded, r.validated,
              100.0 * static_cast<double>(r.bounded) / static_cast<double>(std::max<std::size_t>(r.validated, 1)));
  return r;
}

void check(const SimResult& r, double bound_m = 30.0) {
  EXPECT_GT(r.fixes, 0u);
  EXPECT_LE(r.max_err_m, bound_m);  // issue 19 item 4: no epoch above 30 m
  EXPECT_GE(static_cast<double>(r.bounded), 0.99 * static_cast<double>(r.validated));
}

// Before the separability check these days had epochs 32.6 m (450 km, seed
// 3) and 23.6 m off; 24 h each, ~2 s per day.
TEST(SpsFdeSimIntegration, NoFixAbove30mWithCycleSlipsAt450And600Km) {
  check(runCase({450.0, 3, 0.05}, 24.0));
  check(runCase({600.0, 2, 0.02}, 24.0));
}

TEST(SpsFdeSimSlow, NoFixAbove30mOverSeedsAndOrbits350To600Km) {
  // (With a 2-sigma separability margin the 400 km day, seed 5, had one
  // epoch 52 m off, 18:11:22 GPS; with the default 1 sigma, 21 m.)
  for (const SimCase& c : {SimCase{350.0, 1, 0.05}, SimCase{350.0, 4, 0.02}, SimCase{400.0, 5, 0.05},
                           SimCase{500.0, 6, 0.1}, SimCase{550.0, 7, 0.05}, SimCase{600.0, 8, 0.05}}) {
    check(runCase(c, 24.0), c.bound_m);
  }
}

}  // namespace
}  // namespace ogns
