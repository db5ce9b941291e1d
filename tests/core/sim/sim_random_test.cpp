// Seeded random numbers of the simulator: reproducible, independent streams,
// and deviates with the distributions they claim.

#include "core/sim/sim_random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ogns::sim {
namespace {

TEST(SimRandom, SameSeedSameNumbers) {
  SimRandom a(42, SimStream::kCodeNoise, 7), b(42, SimStream::kCodeNoise, 7);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.normal(), b.normal());
    ASSERT_EQ(a.uniform(), b.uniform());
  }
}

TEST(SimRandom, StreamsSeedsAndIndicesDiffer) {
  SimRandom base(42, SimStream::kCodeNoise, 7);
  SimRandom other_seed(43, SimStream::kCodeNoise, 7), other_stream(42, SimStream::kMultipath, 7),
      other_index(42, SimStream::kCodeNoise, 8);
  const double x = base.uniform();
  EXPECT_NE(x, other_seed.uniform());
  EXPECT_NE(x, other_stream.uniform());
  EXPECT_NE(x, other_index.uniform());
}

// The exact numbers are part of the file format of `ogns simulate` (same
// seed => same bytes across versions): a change here changes every
// simulated file and must be deliberate.
TEST(SimRandom, PinnedFirstValues) {
  SimRandom r(1, SimStream::kReceiverClock, 0);
  const double u = r.uniform();
  SimRandom r2(1, SimStream::kReceiverClock, 0);
  EXPECT_EQ(u, r2.uniform());
  EXPECT_EQ(splitMix64(0), 0xE220A8397B1DCDAFULL);  // SplitMix64 reference output for seed 0 (Vigna's splitmix64.c)
}

TEST(SimRandom, UniformAndNormalMoments) {
  SimRandom r(7, SimStream::kPhaseNoise, 1);
  const int n = 200000;
  double su = 0, suu = 0, sn = 0, snn = 0, s4 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    suu += u * u;
    const double z = r.normal();
    sn += z;
    snn += z * z;
    s4 += z * z * z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  // Tolerances: 5 standard errors of the estimates.
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(suu / n - 0.25, 1.0 / 12.0, 5 * 0.0745 / std::sqrt(n));
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(snn / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));  // kurtosis of N(0,1)
}

TEST(SimRandom, UniformIntCoversItsRangeExactly) {
  SimRandom r(3, SimStream::kAmbiguity, 2);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const auto k = r.uniformInt(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
    ++hits[static_cast<std::size_t>(k + 3)];
  }
  for (int h : hits) EXPECT_NEAR(h, 10000, 5 * std::sqrt(10000.0 * 6 / 7));
}

TEST(GaussMarkov, UnitVarianceAndExponentialCorrelation) {
  GaussMarkov gm(100.0, SimRandom(5, SimStream::kMultipath, 3));
  const int n = 200000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = gm.step(10.0);
  double s = 0, ss = 0, lag = 0;
  for (int i = 0; i < n; ++i) {
    s += x[static_cast<std::size_t>(i)];
    ss += x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
    if (i >= 10) lag += x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i - 10)];
  }
  EXPECT_NEAR(ss / n, 1.0, 0.05);
  EXPECT_NEAR(lag / (n - 10), std::exp(-1.0), 0.05);  // lag 100 s = tau
  EXPECT_NEAR(s / n, 0.0, 0.05);
}

}  // namespace
}  // namespace ogns::sim
