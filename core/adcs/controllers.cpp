#include "core/adcs/controllers.h"

#include <cmath>

namespace ogns::adcs {

namespace {
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
}  // namespace

Eigen::Vector3d bdotDipole(const Eigen::Vector3d& dBdt_B, double gain, double m_max) {
  return -gain * (dBdt_B * 1e9) * m_max;
}

Eigen::Vector3d bangBangBdotDipole(const Eigen::Vector3d& dBdt_B, double duty, double m_max) {
  return -duty * m_max * Eigen::Vector3d(sgn(dBdt_B.x()), sgn(dBdt_B.y()), sgn(dBdt_B.z()));
}

Eigen::Vector3d bangBangBdotDipoleNormalized(const Eigen::Vector3d& dBdt_B, double duty, double m_max) {
  const double n = dBdt_B.norm();
  if (n == 0.0) return Eigen::Vector3d::Zero();
  return -duty * m_max * dBdt_B / n;
}

Eigen::Vector3d gyroFeedbackDipole(const Eigen::Vector3d& omega_B, const Eigen::Vector3d& B_B, double gain,
                                   double m_max) {
  // m = k (omega x B): torque m x B = k (omega x B) x B = -k |B|^2 (I - bb^T) omega  (Eq. 6.13)
  return gain * (omega_B * kDegPerRad).cross(B_B) * m_max;
}

Eigen::Vector3d quaternionPdTorque(const attitude::Quaternion& q_BO_in, const Eigen::Vector3d& omega_BO_B,
                                   const PdGains& g) {
  const attitude::Quaternion q = attitude::canonical(q_BO_in);  // shortest way round
  // Vector part of q_BO in the q_BN convention: q_BO = (cos, -sin(a/2) e) for
  // a rotation of the body by a about e from O (quaternion.h: v_B = q v_O), so
  // the restoring torque is +k_e q_vec.
  return g.k_e * q.vec() - g.k_w * omega_BO_B;
}

Eigen::Vector3d quaternionPdDipole(const attitude::Quaternion& q_BO_in, const Eigen::Vector3d& omega_BO_B,
                                   const Eigen::Vector3d& B_B, const PdGains& g) {
  const Eigen::Vector3d tau = quaternionPdTorque(q_BO_in, omega_BO_B, g);
  const double b2 = B_B.squaredNorm();
  if (b2 == 0.0) return Eigen::Vector3d::Zero();
  return B_B.cross(tau) / b2;
}

attitude::Quaternion lvlhAttitude(const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N) {
  const Eigen::Vector3d z = -r_N.normalized();
  const Eigen::Vector3d y = -r_N.cross(v_N).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d dcm_ON;
  dcm_ON.row(0) = x.transpose();
  dcm_ON.row(1) = y.transpose();
  dcm_ON.row(2) = z.transpose();
  return attitude::dcmToQuaternion(dcm_ON);
}

Eigen::Vector3d lvlhRateN(const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N) {
  return r_N.cross(v_N) / r_N.squaredNorm();
}

}  // namespace ogns::adcs
