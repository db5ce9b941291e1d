#include "core/attitude/quaternion.h"

#include <cmath>

namespace ogns::attitude {

Quaternion quaternionFromRotationVector(const Eigen::Vector3d& a) {
  const double a2 = a.squaredNorm();
  // The filters' updates and 1 Hz steps are small angles: below |a| = 0.1 rad
  // (half angle h < 0.05) the Taylor series of cos h and sin(h)/|a| through
  // h^8 is exact to double precision (the first dropped terms, h^10/10! and
  // h^10/(2 11!), are below 3e-20 relative) and needs no sqrt, sin or cos.
  if (a2 < 0.01) {
    const double h2 = 0.25 * a2;
    const double c = 1.0 + h2 * (-1.0 / 2.0 + h2 * (1.0 / 24.0 + h2 * (-1.0 / 720.0 + h2 * (1.0 / 40320.0))));
    const double k =
        0.5 * (1.0 + h2 * (-1.0 / 6.0 + h2 * (1.0 / 120.0 + h2 * (-1.0 / 5040.0 + h2 * (1.0 / 362880.0)))));
    return Quaternion(c, k * a.x(), k * a.y(), k * a.z());
  }
  const double angle = std::sqrt(a2);
  const double half = 0.5 * angle;
  const double k = std::sin(half) / angle;
  return Quaternion(std::cos(half), k * a.x(), k * a.y(), k * a.z());
}

Eigen::Vector3d rotationVector(const Quaternion& q_in) {
  const Quaternion q = canonical(q_in);
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  const double angle = 2.0 * std::atan2(s, q.w());
  return (angle / s) * v;
}

Quaternion applyError(const Quaternion& q_BN, const Eigen::Vector3d& delta_theta_B) {
  return (errorQuaternion(delta_theta_B) * q_BN).normalized();
}

Eigen::Vector3d errorVector(const Quaternion& q_BN_true, const Quaternion& q_BN_est) {
  return rotationVector(q_BN_true * q_BN_est.conjugate());
}

double errorAngle(const Quaternion& q_BN_true, const Quaternion& q_BN_est) {
  const Quaternion dq = q_BN_true.normalized() * q_BN_est.normalized().conjugate();
  return 2.0 * std::atan2(dq.vec().norm(), std::abs(dq.w()));
}

Quaternion propagate(const Quaternion& q_BN, const Eigen::Vector3d& omega_BN_B, double dt_s) {
  return (quaternionFromRotationVector(-omega_BN_B * dt_s) * q_BN).normalized();
}

Quaternion canonical(Quaternion q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

Quaternion dcmToQuaternion(const Eigen::Matrix3d& dcm_BN) { return canonical(Quaternion(dcm_BN)); }

Quaternion fromScalarFirst(double w, double x, double y, double z) {
  return Quaternion(w, x, y, z).normalized();
}

Eigen::Vector4d toScalarFirst(const Quaternion& q_in) {
  const Quaternion q = canonical(q_in);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

Quaternion fromMarkley(const Eigen::Vector4d& m) {
  // Markley's (q_1:3, q4) is our conjugate: vector part negated.
  return Quaternion(m(3), -m(0), -m(1), -m(2)).normalized();
}

Eigen::Vector4d toMarkley(const Quaternion& q_in) {
  const Quaternion q = canonical(q_in);
  return Eigen::Vector4d(-q.x(), -q.y(), -q.z(), q.w());
}

}  // namespace ogns::attitude
