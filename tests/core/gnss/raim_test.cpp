#include "core/gnss/raim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace ogns {
namespace {

// Reference: chi-square quantiles of Abramowitz & Stegun, Table 26.8 (and
// any statistics table): chi2_1(0.999) = 10.828, chi2_4(0.999) = 18.467,
// chi2_10(0.99) = 23.209, chi2_30(0.95) = 43.773. Tolerance 1e-3 (table digits).
TEST(ChiSquareRef, QuantilesMatchTheTables) {
  EXPECT_NEAR(chiSquareQuantile(0.999, 1), 10.828, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.999, 4), 18.467, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.99, 10), 23.209, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 30), 43.773, 1e-3);
  EXPECT_NEAR(chiSquareCdf(2.0, 2), 1.0 - std::exp(-1.0), 1e-12);  // exponential case
  const ChiSquareThresholds t(1e-3);
  EXPECT_NEAR(t(1), 10.828, 1e-3);
  EXPECT_NEAR(t(60), 99.607, 0.2);  // Wilson-Hilferty beyond the table
  EXPECT_THROW(ChiSquareThresholds(0.0), Error);
  EXPECT_THROW(chiSquareQuantile(0.5, 0), Error);
}

// Linear test problem: 8 observations of 4 unknowns.
struct Problem {
  std::vector<Eigen::Vector4d> g;
  std::vector<double> y, sigma;
  Eigen::Vector4d x_true{1.0, -2.0, 0.5, 3.0};
  Problem() {
    for (int i = 0; i < 8; ++i) {
      const double a = 0.7 * i, b = 0.3 + 0.15 * i;
      g.emplace_back(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b), 1.0);
      sigma.push_back(1.0);
      // small deterministic "noise" of +-0.5 sigma
      y.push_back(g.back().dot(x_true) + 0.5 * std::sin(3.1 * i));
    }
  }
};

TEST(Fde, ExcludesTheFaultyObservation) {
  Problem p;
  p.y[5] += 15.0;
  std::vector<std::uint8_t> active(8, 1);
  std::vector<double> res(8);
  std::vector<int> order(4, -1);
  Eigen::Vector4d x;
  const FdeOutcome o = solveLinearWithFde(p.g, p.y, p.sigma, 4, RaimOptions{}, ChiSquareThresholds(1e-3), active, x,
                                          res, order);
  EXPECT_TRUE(o.solved);
  EXPECT_TRUE(o.passed);
  EXPECT_EQ(o.excluded, 1);
  EXPECT_EQ(order[0], 5);
  EXPECT_EQ(active[5], 0);
  EXPECT_EQ(o.used, 7);
  EXPECT_LT((x - p.x_true).norm(), 1.5);
  EXPECT_GT(res[5], 10.0);  // the excluded observation keeps its (large) residual
}

TEST(Fde, CleanDataPassAndTooFewCannotExclude) {
  Problem p;
  std::vector<std::uint8_t> active(8, 1);
  std::vector<double> res(8);
  std::vector<int> order(4);
  Eigen::Vector4d x;
  const ChiSquareThresholds thr(1e-3);
  FdeOutcome o = solveLinearWithFde(p.g, p.y, p.sigma, 4, RaimOptions{}, thr, active, x, res, order);
  EXPECT_TRUE(o.passed);
  EXPECT_EQ(o.excluded, 0);
  EXPECT_EQ(o.dof, 4);
  // Five observations, one faulty: detected, not excludable (4 would remain).
  Problem q;
  q.g.resize(5);
  q.y.resize(5);
  q.sigma.resize(5);
  q.y[1] += 30.0;
  std::vector<std::uint8_t> a5(5, 1);
  std::vector<double> r5(5);
  o = solveLinearWithFde(q.g, q.y, q.sigma, 4, RaimOptions{}, thr, a5, x, r5, order);
  EXPECT_TRUE(o.solved);
  EXPECT_TRUE(o.testable);
  EXPECT_FALSE(o.passed);
  EXPECT_EQ(o.excluded, 0);
  // Leverages of a fit sum to the number of unknowns.
  std::vector<double> h(8);
  ASSERT_TRUE(leverages(p.g, p.sigma, 4, h));
  double sum = 0;
  for (double v : h) sum += v;
  EXPECT_NEAR(sum, 4.0, 1e-12);
}

}  // namespace
}  // namespace ogns
