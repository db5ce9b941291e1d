// Reference passes of GRACE-A over the 23 targets on 2007-03-21 (GPS day),
// from the exact predictor on the JPL truth orbit (GRAA_07_080.sp3, L09), at
// 0 deg (the thesis's horizon criterion) and 30 deg (an imaging mask).
// These passes are the reference every other predictor is scored against.
//
// Reference for the predictor itself: brute force on the same orbit
// interpolation (Lagrange order 9 on the 60 s truth, not the predictor's
// Hermite fine samples): elevation at every whole second, each sign change
// bisected to 0.1 ms. Every pass must be found, none added, rise and set
// within 5 ms (the predictor refines to 1 ms; its Hermite interpolation
// between 13 s samples is good to ~1 cm, i.e. ~1e-5 s).
// The files tests/data/flyby/grace_a_2007_080_truth_passes_mask{00,30}.csv
// hold the same passes (made by `ogns flybys`, command in tests/data/README.md)
// and must agree to 1 ms.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "core/flyby/exact_predictor.h"
#include "core/frames/topocentric.h"
#include "tests/core/flyby/grace_truth.h"

namespace ogns {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Crossing {
  double t;  // [s since the day start]
  bool up;
};

// Brute-force crossings of elevation - mask for each target.
std::vector<std::vector<Crossing>> bruteForce(const SampledEphemeris& eph, const std::vector<Target>& targets,
                                              const Instant& t0, int seconds) {
  std::vector<Topocentric> topo;
  for (const Target& t : targets) topo.emplace_back(t.site);
  auto g = [&](std::size_t k, double tau) {
    return topo[k].elevation(eph.stateAt(t0 + Duration::seconds(tau)).r_m) - targets[k].min_elevation_rad;
  };
  std::vector<std::vector<Crossing>> out(targets.size());
  std::vector<double> prev(targets.size());
  for (int s = 0; s <= seconds; ++s) {
    const Eigen::Vector3d r = eph.stateAt(t0 + Duration::seconds(s)).r_m;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const double gk = topo[k].elevation(r) - targets[k].min_elevation_rad;
      if (s > 0 && (prev[k] <= 0.0) != (gk <= 0.0)) {
        double a = s - 1, b = s;
        const bool up = gk > 0.0;
        while (b - a > 1e-4) {
          const double m = 0.5 * (a + b);
          ((g(k, m) > 0.0) == up ? b : a) = m;
        }
        out[k].push_back({0.5 * (a + b), up});
      }
      prev[k] = gk;
    }
  }
  return out;
}

class TruthPassesRef : public ::testing::TestWithParam<double> {};

TEST_P(TruthPassesRef, ExactPredictorOnTheTruthFindsEveryBruteForcePass) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const double mask_deg = GetParam();
  const auto truth = test::loadGraceTruth();
  const std::vector<Target> targets = test::loadCities23(mask_deg * kDeg);
  const Instant t0 = test::graceDayStart(), t1 = test::graceDayStop();
  const std::vector<Pass> passes = findPassesExact(*truth, targets, t0, t1);
  const auto brute = bruteForce(*truth, targets, t0, 86400);

  std::size_t brute_passes = 0, cut = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    std::vector<Pass> mine;
    for (const Pass& p : passes) {
      if (p.target == k) mine.push_back(p);
    }
    // Brute-force passes: up crossing .. down crossing; a pass already up at
    // the day start or still up at its end is cut by the window (flagged).
    std::vector<Crossing> c = brute[k];
    const Topocentric topo(targets[k].site);
    const bool up_at_start = topo.elevation(truth->stateAt(t0).r_m) > targets[k].min_elevation_rad;
    const bool up_at_end = topo.elevation(truth->stateAt(t1).r_m) > targets[k].min_elevation_rad;
    if (up_at_start) c.insert(c.begin(), {0.0, true});
    if (up_at_end) c.push_back({86400.0, false});
    ASSERT_EQ(c.size() % 2, 0u) << targets[k].name;
    ASSERT_EQ(mine.size(), c.size() / 2) << targets[k].name << " at " << mask_deg << " deg";
    for (std::size_t i = 0; i < mine.size(); ++i) {
      ASSERT_TRUE(c[2 * i].up && !c[2 * i + 1].up);
      const double rise = (mine[i].rise - t0).toSeconds(), set = (mine[i].set - t0).toSeconds();
      EXPECT_NEAR(rise, c[2 * i].t, 5e-3) << targets[k].name << " pass " << i;
      EXPECT_NEAR(set, c[2 * i + 1].t, 5e-3) << targets[k].name << " pass " << i;
      worst = std::max({worst, std::abs(rise - c[2 * i].t), std::abs(set - c[2 * i + 1].t)});
      EXPECT_EQ(mine[i].starts_at_window, up_at_start && i == 0) << targets[k].name;
      EXPECT_EQ(mine[i].ends_at_window, up_at_end && i + 1 == mine.size()) << targets[k].name;
      EXPECT_GE(mine[i].max_elevation_rad, targets[k].min_elevation_rad);
    }
    cut += (up_at_start ? 1 : 0) + (up_at_end ? 1 : 0);
    brute_passes += c.size() / 2;
  }
  std::printf(
      "[ truth ] mask %.0f deg: %zu passes over 23 targets (%zu cut by the day boundary), worst rise/set difference "
      "to brute force %.2e s\n",
      mask_deg, brute_passes, cut, worst);
  // The GRACE-A day has passes over every target at 0 deg.
  if (mask_deg == 0.0) {
    EXPECT_GE(brute_passes, 23u * 3u);
  }
}

// The stored reference file equals a fresh computation.
TEST_P(TruthPassesRef, StoredReferenceFileAgrees) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const double mask_deg = GetParam();
  char name[96];
  std::snprintf(name, sizeof name, "flyby/grace_a_2007_080_truth_passes_mask%02.0f.csv", mask_deg);
  const std::string path = test::testData(name);
  ASSERT_TRUE(test::exists(path)) << path;
  const auto truth = test::loadGraceTruth();
  const std::vector<Target> targets = test::loadCities23(mask_deg * kDeg);
  const std::vector<Pass> passes = findPassesExact(*truth, targets, test::graceDayStart(), test::graceDayStop());
  // CSV written by `ogns flybys --csv`:
  // target,satellite,rise_utc,set_utc,rise_gps_s,culmination_gps_s,set_gps_s,duration_s,max_elevation_deg,flags
  std::istringstream in(test::readWholeFile(path));
  std::string line;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("target", 0) == 0) continue;
    ASSERT_LT(row, passes.size());
    const Pass& p = passes[row];
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    ASSERT_GE(f.size(), 9u) << line;
    EXPECT_EQ(f[0], targets[p.target].name) << line;
    const double rise = (Instant::fromGpsSeconds(std::stod(f[4])) - p.rise).toSeconds();
    const double set = (Instant::fromGpsSeconds(std::stod(f[6])) - p.set).toSeconds();
    EXPECT_NEAR(rise, 0.0, 1e-3) << line;
    EXPECT_NEAR(set, 0.0, 1e-3) << line;
    EXPECT_NEAR(std::stod(f[8]), p.max_elevation_rad / kDeg, 1e-3) << line;
    ++row;
  }
  EXPECT_EQ(row, passes.size());
}

INSTANTIATE_TEST_SUITE_P(Masks, TruthPassesRef, ::testing::Values(0.0, 30.0));

}  // namespace
}  // namespace ogns
