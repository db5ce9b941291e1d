#include "core/adcs/tracking_controller.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <string>

#include "core/error.h"

namespace ogns::adcs {

TrackingController::TrackingController(const Eigen::Matrix3d& J, const TrackingGains& g) : J_(J), gains_(g) {
  const double scale = J.cwiseAbs().maxCoeff();
  if (!J.allFinite() || !(scale > 0.0) || (J - J.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale ||
      !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues().minCoeff() > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "tracking controller: inertia must be symmetric positive definite",
                {.field = "inertia_kgm2"});
  }
  if (!(g.natural_frequency_radps > 0.0) || !std::isfinite(g.natural_frequency_radps)) {
    throw Error(ErrorCode::kInvalidArgument, "tracking controller: natural frequency must be > 0",
                {.field = "natural_frequency_radps", .got = std::to_string(g.natural_frequency_radps)});
  }
  if (!(g.integral_pole_radps >= 0.0) || !std::isfinite(g.integral_pole_radps)) {
    throw Error(ErrorCode::kInvalidArgument, "tracking controller: integral pole must be >= 0",
                {.field = "integral_pole_radps", .got = std::to_string(g.integral_pole_radps)});
  }
  if (!(g.integral_torque_limit_Nm >= 0.0) || !(g.integral_window_rad >= 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "tracking controller: integral limits must be >= 0",
                {.field = "integral_torque_limit_Nm"});
  }
  if (!(g.damping >= 0.0) || !std::isfinite(g.damping)) {
    throw Error(ErrorCode::kInvalidArgument, "tracking controller: damping must be >= 0",
                {.field = "damping", .got = std::to_string(g.damping)});
  }
}

TrackingOutput TrackingController::torque(const attitude::Quaternion& q_BN, const Eigen::Vector3d& w,
                                          const Eigen::Vector3d& h_wheels_B, const AttitudeReference& ref) const {
  TrackingOutput out;
  const attitude::Quaternion q_BR = q_BN * ref.q_RN.conjugate();
  const Eigen::Matrix3d C_BR = q_BR.toRotationMatrix();
  const Eigen::Vector3d w_r = C_BR * ref.omega_RN_R;
  out.error_B = attitude::errorVector(q_BN, ref.q_RN);  // q_BN = dq(e) (x) q_RN, shortest rotation
  out.rate_error_B = w - w_r;
  const double wn = gains_.natural_frequency_radps, z = gains_.damping, p = gains_.integral_pole_radps;
  out.torque_B = J_ * ((wn * wn + 2.0 * z * wn * p) * out.error_B - (2.0 * z * wn + p) * out.rate_error_B);
  if (gains_.feed_forward) {
    const Eigen::Vector3d wdot_d = C_BR * ref.alpha_RN_R - w.cross(w_r);
    out.torque_B += J_ * wdot_d + w.cross(J_ * w + h_wheels_B);
  }
  return out;
}

TrackingOutput TrackingController::step(const attitude::Quaternion& q_BN, const Eigen::Vector3d& w,
                                        const Eigen::Vector3d& h_wheels_B, const AttitudeReference& ref, double dt_s) {
  TrackingOutput out = torque(q_BN, w, h_wheels_B, ref);
  const double p = gains_.integral_pole_radps;
  if (p > 0.0) {
    const double wn = gains_.natural_frequency_radps;
    const Eigen::Matrix3d Ki = J_ * (wn * wn * p);
    if (out.error_B.norm() < gains_.integral_window_rad) integral_ += out.error_B * dt_s;
    Eigen::Vector3d ti = Ki * integral_;
    const double lim = gains_.integral_torque_limit_Nm;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(ti[k]) > lim) ti[k] = std::copysign(lim, ti[k]);
    }
    // keep the state consistent with the clamped torque (no wind-up)
    integral_ = Ki.ldlt().solve(ti);
    out.torque_B += ti;
  }
  return out;
}

ReactionWheelArray::ReactionWheelArray(const Eigen::Matrix3Xd& axes_B, const WheelParameters& wheel)
    : axes_(axes_B), wheel_(wheel) {
  if (axes_.cols() < 3) {
    throw Error(ErrorCode::kInvalidArgument, "a 3-axis wheel array needs at least 3 wheels",
                {.field = "wheel_axes", .expected = ">= 3", .got = std::to_string(axes_.cols())});
  }
  for (Eigen::Index i = 0; i < axes_.cols(); ++i) {
    const double n = axes_.col(i).norm();
    if (!(n > 0.0) || !std::isfinite(n)) {
      throw Error(ErrorCode::kInvalidArgument, "a wheel axis is zero or not finite", {.field = "wheel_axes"});
    }
    axes_.col(i) /= n;
  }
  const Eigen::Matrix3d AAt = axes_ * axes_.transpose();
  if (!(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(AAt).eigenvalues().minCoeff() > 1e-6)) {
    throw Error(ErrorCode::kInvalidArgument, "the wheel axes do not span three axes", {.field = "wheel_axes"});
  }
  pinv_ = axes_.transpose() * AAt.inverse();
}

Eigen::VectorXd ReactionWheelArray::speeds(const Eigen::Vector3d& h) const {
  return pinv_ * h / wheel_.parameters().inertia_kgm2;
}

Eigen::Vector3d ReactionWheelArray::momentum(const Eigen::VectorXd& w) const {
  return axes_ * w * wheel_.parameters().inertia_kgm2;
}

Eigen::VectorXd ReactionWheelArray::currents(const Eigen::Vector3d& tau, const Eigen::VectorXd& w,
                                             double friction_scale) const {
  const Eigen::VectorXd t = pinv_ * tau;
  Eigen::VectorXd i(t.size());
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    i[k] = (t[k] + friction_scale * wheel_.frictionTorque(w[k])) / wheel_.parameters().torque_constant_NmpA;
  }
  return i;
}

Eigen::VectorXd ReactionWheelArray::appliedCurrents(const Eigen::VectorXd& cmd, const Eigen::VectorXd& w) const {
  Eigen::VectorXd i(cmd.size());
  for (Eigen::Index k = 0; k < cmd.size(); ++k) i[k] = wheel_.appliedCurrent(cmd[k], w[k]);
  return i;
}

Eigen::Vector3d ReactionWheelArray::netTorque(const Eigen::VectorXd& cmd, const Eigen::VectorXd& w) const {
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (Eigen::Index k = 0; k < cmd.size(); ++k) {
    tau += axes_.col(k) *
           (wheel_.parameters().torque_constant_NmpA * wheel_.appliedCurrent(cmd[k], w[k]) - wheel_.frictionTorque(w[k]));
  }
  return tau;
}

}  // namespace ogns::adcs
