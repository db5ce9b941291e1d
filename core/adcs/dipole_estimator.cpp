#include "core/adcs/dipole_estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace ogns::adcs {

namespace {
constexpr double kBiasScale = 5e-5;  // s [T]: tau_b = s * theta_b
Eigen::Matrix3d cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}
}  // namespace

ResidualDipoleLsEstimator::ResidualDipoleLsEstimator(const Eigen::Matrix3d& inertia_B, int window_periods,
                                                     bool torque_bias, double forgetting)
    : J_(inertia_B), W_(window_periods), bias_(torque_bias), lambda_(forgetting) {
  if (W_ < 1)
    throw Error(ErrorCode::kInvalidArgument, "dipole estimator window must be >= 1 period",
                {.field = "window_periods", .expected = ">= 1", .got = std::to_string(W_)});
  if (!(lambda_ > 0.0) || lambda_ > 1.0)
    throw Error(ErrorCode::kInvalidArgument, "dipole estimator forgetting factor out of range",
                {.field = "forgetting", .expected = "(0, 1]", .got = std::to_string(lambda_)});
}

void ResidualDipoleLsEstimator::addPeriod(double T, const Eigen::Vector3d& w0, const Eigen::Vector3d& w1,
                                          const Eigen::Vector3d& B0, const Eigen::Vector3d& B1,
                                          const Eigen::Vector3d& m_c, const Eigen::Vector3d& tau0,
                                          const Eigen::Vector3d& tau1) {
  if (count_ == 0) w_start_ = w0;
  const Eigen::Vector3d f0 = -w0.cross(J_ * w0) + tau0 + m_c.cross(B0);
  const Eigen::Vector3d f1 = -w1.cross(J_ * w1) + tau1 + m_c.cross(B1);
  y_acc_ += 0.5 * T * (f0 + f1);
  phi_m_ -= 0.5 * T * (cross(B0) + cross(B1));
  t_acc_ += T;
  if (++count_ < W_) return;
  const Eigen::Vector3d y = J_ * (w1 - w_start_) - y_acc_;
  Eigen::Matrix<double, 3, 6> phi = Eigen::Matrix<double, 3, 6>::Zero();
  phi.leftCols<3>() = phi_m_;
  if (bias_) phi.rightCols<3>() = kBiasScale * t_acc_ * Eigen::Matrix3d::Identity();
  A_ = lambda_ * A_ + phi.transpose() * phi;
  b_ = lambda_ * b_ + phi.transpose() * y;
  ++windows_;
  count_ = 0;
  y_acc_.setZero();
  phi_m_.setZero();
  t_acc_ = 0.0;
  solve();
}

double ResidualDipoleLsEstimator::minInformation() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A_.topLeftCorner<3, 3>(), Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

void ResidualDipoleLsEstimator::solve() {
  if (bias_) {
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A_);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return;
    const Eigen::Matrix<double, 6, 1> th = ldlt.solve(b_);
    m_hat_ = th.head<3>();
    tau_hat_ = kBiasScale * th.tail<3>();
  } else {
    const Eigen::Matrix3d A = A_.topLeftCorner<3, 3>();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return;
    m_hat_ = ldlt.solve(Eigen::Vector3d(b_.head<3>()));
  }
}

}  // namespace ogns::adcs
