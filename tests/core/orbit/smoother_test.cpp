// The RTS smoother (core/orbit/smoother.h) on a linear Gaussian system whose
// answer is known exactly: the smoothed means are the maximum a posteriori
// trajectory of the whole batch, and the smoothed covariances the diagonal
// blocks of the inverse of the batch information matrix (Rauch, Tung &
// Striebel 1965). The batch is solved densely here.

#include "core/orbit/smoother.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace ogns::orbit {
namespace {

struct LinearProblem {
  int steps = 40;
  double dt = 1.0;
  double q = 0.05;      // acceleration PSD
  double r = 0.5 * 0.5;  // measurement variance (position)
  Eigen::Vector2d m0{0.3, -0.2};
  Eigen::Matrix2d p0 = Eigen::Vector2d(4.0, 1.0).asDiagonal();
  std::vector<double> z;      // position measurements at k = 1..steps (NaN = none)
  Eigen::Matrix2d phi() const { return (Eigen::Matrix2d() << 1.0, dt, 0.0, 1.0).finished(); }
  Eigen::Matrix2d qm() const {
    return (Eigen::Matrix2d() << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt).finished();
  }
};

LinearProblem makeProblem() {
  LinearProblem lp;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector2d x(1.0, 0.5);
  lp.z.assign(lp.steps + 1, std::numeric_limits<double>::quiet_NaN());
  const Eigen::LLT<Eigen::Matrix2d> lq(lp.qm());
  for (int k = 1; k <= lp.steps; ++k) {
    x = lp.phi() * x + lq.matrixL() * Eigen::Vector2d(n(rng), n(rng));
    if (k % 3 != 0) lp.z[k] = x[0] + std::sqrt(lp.r) * n(rng);  // gaps: every third step without measurement
  }
  return lp;
}

// Dense batch MAP: unknowns x_0..x_N stacked.
void batchSolution(const LinearProblem& lp, Eigen::VectorXd& mean, Eigen::MatrixXd& cov) {
  const int n = 2 * (lp.steps + 1);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  const Eigen::Matrix2d p0i = lp.p0.inverse(), qi = lp.qm().inverse(), f = lp.phi();
  a.block<2, 2>(0, 0) += p0i;
  b.segment<2>(0) += p0i * lp.m0;
  for (int k = 0; k < lp.steps; ++k) {
    // (x_k+1 - F x_k)^T Q^-1 (x_k+1 - F x_k)
    Eigen::Matrix<double, 2, 4> d;
    d << -f, Eigen::Matrix2d::Identity();
    a.block<4, 4>(2 * k, 2 * k) += d.transpose() * qi * d;
  }
  for (int k = 1; k <= lp.steps; ++k) {
    if (std::isnan(lp.z[k])) continue;
    a(2 * k, 2 * k) += 1.0 / lp.r;
    b[2 * k] += lp.z[k] / lp.r;
  }
  cov = a.inverse();
  mean = cov * b;
}

TEST(RtsSmoother, EqualsTheBatchSolutionOfALinearSystem) {
  const LinearProblem lp = makeProblem();
  RtsSmoother<2> sm;
  Eigen::Vector2d x = lp.m0;
  Eigen::Matrix2d p = lp.p0;
  sm.start(0.0, x, p);
  const Eigen::RowVector2d h(1.0, 0.0);
  for (int k = 1; k <= lp.steps; ++k) {
    x = lp.phi() * x;
    p = lp.phi() * p * lp.phi().transpose() + lp.qm();
    sm.predicted(k * lp.dt, lp.phi(), x, p);
    if (!std::isnan(lp.z[k])) {
      const double s = (h * p * h.transpose())(0, 0) + lp.r;
      const Eigen::Vector2d k_gain = p * h.transpose() / s;
      x += k_gain * (lp.z[k] - x[0]);
      p = (Eigen::Matrix2d::Identity() - k_gain * h) * p;
      sm.updated(x, p);
    }
  }
  ASSERT_EQ(sm.size(), static_cast<std::size_t>(lp.steps + 1));
  // Before smoothing the last record holds the filtered estimate.
  EXPECT_LT((sm.state(lp.steps) - x).norm(), 1e-15);
  sm.smooth();
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  batchSolution(lp, mean, cov);
  for (int k = 0; k <= lp.steps; ++k) {
    EXPECT_LT((sm.state(k) - mean.segment<2>(2 * k)).norm(), 1e-9) << "k = " << k;
    EXPECT_LT((sm.covariance(k) - cov.block<2, 2>(2 * k, 2 * k)).cwiseAbs().maxCoeff(), 1e-9) << "k = " << k;
  }
}

TEST(RtsSmoother, InactiveStatesKeepTheirValuesAndSegmentsAreIndependent) {
  // 3 states, the last not estimated (zero covariance, like the RDEKF's B
  // when it is not estimated).
  RtsSmoother<3> sm({0, 1});
  Eigen::Vector3d x(1.0, 2.0, 7.0);
  Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
  p.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity();
  sm.start(0.0, x, p);
  Eigen::Matrix3d phi = Eigen::Matrix3d::Identity();
  phi(0, 1) = 1.0;
  x.head<2>() = phi.topLeftCorner<2, 2>() * x.head<2>();
  Eigen::Matrix3d pp = phi * p * phi.transpose();
  pp.topLeftCorner<2, 2>() += 0.1 * Eigen::Matrix2d::Identity();
  sm.predicted(1.0, phi, x, pp);
  // A second segment (re-initialisation) starting at 2 s.
  Eigen::Vector3d x2(10.0, 0.0, 7.0);
  sm.start(2.0, x2, p);
  sm.smooth();
  EXPECT_EQ(sm.state(0)[2], 7.0);
  EXPECT_EQ(sm.covariance(0)(2, 2), 0.0);
  EXPECT_TRUE(sm.segmentStart(2));
  EXPECT_EQ(sm.state(2), x2);  // the last record: smoothed = filtered
  // Record 1 is the end of the first segment: unchanged, not pulled towards x2.
  EXPECT_LT((sm.state(1) - x).norm(), 1e-15);
}

}  // namespace
}  // namespace ogns::orbit
