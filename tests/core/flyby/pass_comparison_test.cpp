// Pass scoring (core/flyby/pass_comparison.h).

#include "core/flyby/pass_comparison.h"

#include <gtest/gtest.h>

namespace ogns {
namespace {

Pass pass(std::size_t target, double rise_s, double set_s) {
  const Instant t0 = Instant::fromUtc(2007, 3, 21);
  Pass p;
  p.target = target;
  p.rise = t0 + Duration::seconds(rise_s);
  p.set = t0 + Duration::seconds(set_s);
  p.culmination = t0 + Duration::seconds(0.5 * (rise_s + set_s));
  return p;
}

TEST(PassComparison, MatchesByOverlapAndTargetCountsMissesAndFalseAlarms) {
  const std::vector<Pass> ref = {pass(0, 100, 700), pass(1, 120, 500), pass(0, 6000, 6500), pass(0, 9000, 9400)};
  const std::vector<Pass> cand = {pass(0, 101.5, 698), pass(1, 119, 503), pass(0, 6010, 6480),
                                  pass(0, 20000, 20100),  // false alarm
                                  pass(1, 6000, 6500)};   // right time, wrong target: false alarm
  const PassComparison c = comparePasses(ref, cand);
  EXPECT_EQ(c.reference_count, 4u);
  EXPECT_EQ(c.detected, 3u);
  EXPECT_EQ(c.missed, 1u);
  EXPECT_EQ(c.false_alarms, 2u);
  EXPECT_DOUBLE_EQ(c.detectionRate(), 0.75);
  ASSERT_EQ(c.matches.size(), 4u);
  EXPECT_EQ(c.matches[0].candidate, 0);
  EXPECT_NEAR(c.matches[0].rise_error_s, 1.5, 1e-9);
  EXPECT_NEAR(c.matches[0].set_error_s, -2.0, 1e-9);
  EXPECT_EQ(c.matches[3].candidate, -1);
  EXPECT_EQ(c.rise.count, 3u);
  EXPECT_NEAR(c.rise.max_abs_s, 10.0, 1e-9);
  EXPECT_NEAR(c.set.max_abs_s, 20.0, 1e-9);
  EXPECT_EQ(c.both.count, 6u);
  // Per target.
  const PassComparison c1 = comparePasses(ref, cand, 1);
  EXPECT_EQ(c1.reference_count, 1u);
  EXPECT_EQ(c1.detected, 1u);
  EXPECT_EQ(c1.false_alarms, 1u);
}

TEST(PassComparison, WindowCutPassesCountAsDetectedButNotAsTimingErrors) {
  Pass r = pass(0, 0, 300);
  r.starts_at_window = true;
  const PassComparison c = comparePasses({r}, {pass(0, -50, 305)});
  EXPECT_EQ(c.detected, 1u);
  EXPECT_FALSE(c.matches[0].rise_valid);
  EXPECT_TRUE(c.matches[0].set_valid);
  EXPECT_EQ(c.rise.count, 0u);
  EXPECT_EQ(c.set.count, 1u);
}

TEST(PassComparison, TimingStatsUseAbsoluteValuesAndNearestRank) {
  std::vector<double> e;
  for (int i = 1; i <= 20; ++i) e.push_back(i % 2 ? -i : i);
  const TimingStats s = timingStats(e);
  EXPECT_EQ(s.count, 20u);
  EXPECT_DOUBLE_EQ(s.median_abs_s, 10.5);
  EXPECT_DOUBLE_EQ(s.p95_abs_s, 19.0);  // rank ceil(0.95 * 20) = 19
  EXPECT_DOUBLE_EQ(s.max_abs_s, 20.0);
  EXPECT_DOUBLE_EQ(s.mean_s, 0.5);
  EXPECT_EQ(timingStats({}).count, 0u);
}

}  // namespace
}  // namespace ogns
