#include "core/eval/trajectory_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ogns::eval {
namespace {

// Reference: MATLAB prctile (definition in trajectory_error.h): prctile([1 2
// 3 4], 50) = 2.5, prctile(1:5, 25) = 1.75, prctile(1:10, 95) = 10,
// prctile(1:10, 90) = 9.5 (MathWorks documentation examples / direct
// evaluation of the stated rule). Exact.
TEST(PercentileRef, MatlabDefinition) {
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5}, 25.0), 1.75);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 95.0), 10.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 90.0), 9.5);
  EXPECT_DOUBLE_EQ(percentile({7}, 99.95), 7.0);
  EXPECT_DOUBLE_EQ(percentile({}, 50.0), 0.0);
}

// Truth: a circular orbit sampled every 60 s (positions only); solution
// offset by a known error at 10 s epochs.
std::vector<TimedStateItrf> circularTruth(const Instant& t0, int n, double dt) {
  std::vector<TimedStateItrf> v;
  const double r = 6.85e6, w = 1.1e-3;
  for (int k = 0; k < n; ++k) {
    TimedStateItrf s;
    s.t = t0 + Duration::seconds(k * dt);
    const double a = w * k * dt;
    s.s.r_m = {r * std::cos(a), r * std::sin(a), 0.0};
    s.has_velocity = false;
    v.push_back(s);
  }
  return v;
}

TEST(TrajectoryError, InterpolatesTheTruthAndSummarises) {
  const Instant t0 = Instant::fromGpsWeekTow(1419, 259200.0);
  const auto truth = circularTruth(t0, 60, 60.0);
  std::vector<SolutionSample> sol;
  const double r = 6.85e6, w = 1.1e-3;
  for (int k = 30; k < 330; ++k) {  // 10 s epochs inside the span
    SolutionSample s;
    s.t = t0 + Duration::seconds(10.0 * k);
    const double a = w * 10.0 * k;
    s.has_position = true;
    s.r_itrf_m = {r * std::cos(a), r * std::sin(a), (k % 2) ? 3.0 : 4.0};  // 3 or 4 m off
    s.has_velocity = true;
    s.v_itrf_mps = {-r * w * std::sin(a), r * w * std::cos(a), 0.01};  // velocity from the derivative of the truth
    sol.push_back(s);
  }
  SolutionSample outside;
  outside.t = t0 - Duration::seconds(100.0);
  outside.has_position = true;
  sol.push_back(outside);
  SolutionSample nothing;
  nothing.t = t0 + Duration::seconds(600.0);
  sol.push_back(nothing);
  const EvalReport rep = evaluateTrajectory(truth, sol);
  EXPECT_EQ(rep.epochs, 302u);
  EXPECT_EQ(rep.with_position, 301u);
  EXPECT_EQ(rep.outside_truth, 1u);
  EXPECT_EQ(rep.position.count, 300u);
  EXPECT_NEAR(rep.position.rmse, std::sqrt(12.5), 1e-3);  // sqrt((9 + 16) / 2)
  EXPECT_NEAR(rep.position.mean, 3.5, 1e-3);
  EXPECT_NEAR(rep.position.max, 4.0, 1e-3);
  EXPECT_NEAR(rep.position.p95, 4.0, 1e-3);
  EXPECT_NEAR(rep.velocity.rmse, 0.01, 1e-4);  // the truth velocity comes from the polynomial's derivative
  EXPECT_EQ(rep.above_threshold, 0u);
}

TEST(TrajectoryError, ThesisStyleCutIsReportedBesideTheRawFigure) {
  const Instant t0 = Instant::fromGpsWeekTow(1419, 259200.0);
  const auto truth = circularTruth(t0, 60, 60.0);
  std::vector<SolutionSample> sol;
  const double r = 6.85e6, w = 1.1e-3;
  for (int k = 30; k < 3030; ++k) {
    const double tk = 1.0 * k;
    SolutionSample s;
    s.t = t0 + Duration::seconds(tk);
    const double a = w * tk;
    s.has_position = true;
    s.r_itrf_m = {r * std::cos(a), r * std::sin(a), k == 100 ? 500.0 : 2.0};  // one 500 m outlier
    sol.push_back(s);
  }
  const EvalReport rep = evaluateTrajectory(truth, sol);
  EXPECT_EQ(rep.position.count, 3000u);
  EXPECT_NEAR(rep.position.max, 500.0, 1e-3);
  EXPECT_GT(rep.position.rmse, 9.0);  // raw: the outlier counts
  EXPECT_EQ(rep.outliers, 1u);        // 0.05 % of 3000 epochs: the one above the 99.95th percentile
  EXPECT_NEAR(rep.position_outliers_removed.rmse, 2.0, 1e-3);
  EXPECT_EQ(rep.above_threshold, 1u);
}

}  // namespace
}  // namespace ogns::eval
