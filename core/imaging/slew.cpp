#include "core/imaging/slew.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace ogns::imaging {

namespace {

void requireNonNegative(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, std::string(field) + " must be a finite number >= 0",
                {.field = field, .expected = ">= 0", .got = std::to_string(v)});
  }
}

SlewLimits limitsFor(const AgilityConfig& a, double inertia_kgm2) {
  SlewLimits l;
  l.max_rate_radps = a.wheel_momentum_nms / inertia_kgm2;  // seed 000 Eq. 5.17
  l.max_accel_radps2 = a.wheel_torque_nm / inertia_kgm2;   // seed 000 Eq. 5.18
  if (a.rate_cap_radps > 0.0) l.max_rate_radps = std::min(l.max_rate_radps, a.rate_cap_radps);
  if (a.accel_cap_radps2 > 0.0) l.max_accel_radps2 = std::min(l.max_accel_radps2, a.accel_cap_radps2);
  return l;
}

}  // namespace

void validateAgility(const AgilityConfig& a) {
  const Eigen::Matrix3d& j = a.inertia_kgm2;
  if (!j.allFinite()) {
    throw Error(ErrorCode::kInvalidArgument, "inertia has a non-finite element", {.field = "inertia_kgm2"});
  }
  const double scale = j.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || (j - j.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw Error(ErrorCode::kInvalidArgument, "inertia must be a symmetric positive definite 3x3 matrix",
                {.field = "inertia_kgm2", .expected = "symmetric, positive definite", .got = "not symmetric or zero"});
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(j);
  const double lmin = es.eigenvalues().minCoeff();
  if (!(lmin > 1e-12 * scale)) {
    throw Error(ErrorCode::kInvalidArgument, "inertia must be positive definite",
                {.field = "inertia_kgm2", .expected = "all principal moments > 0",
                 .got = "smallest principal moment " + std::to_string(lmin) + " kg m^2"});
  }
  requireNonNegative(a.wheel_momentum_nms, "wheel_momentum_nms");
  requireNonNegative(a.wheel_torque_nm, "wheel_torque_nm");
  requireNonNegative(a.rate_cap_radps, "max_rate_deg_s");
  requireNonNegative(a.accel_cap_radps2, "max_accel_deg_s2");
  if (a.wheel_momentum_nms == 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "wheel momentum storage must be > 0", {.field = "wheel_momentum_nms", .expected = "> 0", .got = "0"});
  }
  if (a.wheel_torque_nm == 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "wheel torque must be > 0", {.field = "wheel_torque_nm", .expected = "> 0", .got = "0"});
  }
}

SlewLimits slewLimitsAboutAxis(const AgilityConfig& a, const Eigen::Vector3d& axis_B) {
  const double n = axis_B.norm();
  if (!(n > 0.0)) throw Error(ErrorCode::kInvalidArgument, "slew axis must be non-zero", {.field = "axis"});
  const double i_axis = (a.inertia_kgm2 * (axis_B / n)).norm();  // |J e| [kg m^2]
  if (!(i_axis > 0.0)) throw Error(ErrorCode::kInvalidArgument, "inertia about the slew axis is zero", {.field = "inertia_kgm2"});
  return limitsFor(a, i_axis);
}

SlewLimits slewLimitsAnyAxis(const AgilityConfig& a) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(a.inertia_kgm2);
  const double imax = es.eigenvalues().maxCoeff();  // max over unit e of |J e|
  if (!(imax > 0.0)) throw Error(ErrorCode::kInvalidArgument, "inertia must be positive definite", {.field = "inertia_kgm2"});
  return limitsFor(a, imax);
}

double BangCoastBang::angleAt(double t) const {
  const double ta = accel_time_s, tc = coast_time_s, T = duration();
  if (t <= 0.0) return 0.0;
  if (t >= T) return angle_rad;
  if (t <= ta) return 0.5 * accel_radps2 * t * t;
  const double theta_a = 0.5 * accel_radps2 * ta * ta;
  if (t <= ta + tc) return theta_a + peak_rate_radps * (t - ta);
  const double u = T - t;  // symmetric deceleration
  return angle_rad - 0.5 * accel_radps2 * u * u;
}

double BangCoastBang::rateAt(double t) const {
  const double ta = accel_time_s, tc = coast_time_s, T = duration();
  if (t <= 0.0 || t >= T) return 0.0;
  if (t <= ta) return accel_radps2 * t;
  if (t <= ta + tc) return peak_rate_radps;
  return accel_radps2 * (T - t);
}

double BangCoastBang::accelAt(double t) const {
  const double ta = accel_time_s, tc = coast_time_s, T = duration();
  if (t <= 0.0 || t >= T) return 0.0;
  if (t <= ta) return accel_radps2;
  if (t <= ta + tc) return 0.0;
  return -accel_radps2;
}

BangCoastBang minimumTimeProfile(double angle_rad, const SlewLimits& limits) {
  if (!std::isfinite(angle_rad) || angle_rad < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "slew angle must be >= 0", {.field = "angle", .got = std::to_string(angle_rad)});
  }
  const double w = limits.max_rate_radps, a = limits.max_accel_radps2;
  if (!(w > 0.0) || !(a > 0.0) || !std::isfinite(w) || !std::isfinite(a)) {
    throw Error(ErrorCode::kInvalidArgument, "slew rate and acceleration limits must be > 0", {.field = "limits"});
  }
  BangCoastBang p;
  p.angle_rad = angle_rad;
  p.accel_radps2 = a;
  if (angle_rad <= w * w / a) {  // bang-bang (seed 000 Eq. 5.16): never reaches w
    p.accel_time_s = std::sqrt(angle_rad / a);
    p.coast_time_s = 0.0;
    p.peak_rate_radps = a * p.accel_time_s;
  } else {  // bang-coast-bang
    p.accel_time_s = w / a;
    p.coast_time_s = (angle_rad - w * w / a) / w;
    p.peak_rate_radps = w;
  }
  return p;
}

EigenaxisSlew::EigenaxisSlew(const attitude::Quaternion& q_from_BN, const attitude::Quaternion& q_to_BN,
                             const AgilityConfig& a)
    : q_from_(attitude::canonical(q_from_BN)), q_to_(attitude::canonical(q_to_BN)) {
  const Eigen::Vector3d rv = attitude::rotationVector(q_to_ * q_from_.conjugate());
  const double angle = rv.norm();
  if (angle > 0.0) axis_ = rv / angle;
  limits_ = angle > 0.0 ? slewLimitsAboutAxis(a, axis_) : slewLimitsAnyAxis(a);
  profile_ = minimumTimeProfile(angle, limits_);
}

attitude::Quaternion EigenaxisSlew::attitudeAt(double t_s) const {
  if (t_s >= duration()) return q_to_;
  return attitude::canonical(attitude::quaternionFromRotationVector(axis_ * profile_.angleAt(t_s)) * q_from_);
}

Eigen::Vector3d EigenaxisSlew::rateAt(double t_s) const { return -axis_ * profile_.rateAt(t_s); }
Eigen::Vector3d EigenaxisSlew::accelAt(double t_s) const { return -axis_ * profile_.accelAt(t_s); }

double slewDuration(const attitude::Quaternion& q_from_BN, const attitude::Quaternion& q_to_BN, const AgilityConfig& a) {
  const Eigen::Vector3d rv = attitude::rotationVector(q_to_BN * q_from_BN.conjugate());
  const double angle = rv.norm();
  if (!(angle > 0.0)) return 0.0;
  return minimumTimeProfile(angle, slewLimitsAboutAxis(a, rv / angle)).duration();
}

}  // namespace ogns::imaging
