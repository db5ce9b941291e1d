#pragma once
// Minimum-time rest-to-rest eigenaxis slews (issue 16).
//
// Limits from the wheels (seed 000 Sec. 5.2.7 and Eq. 5.17-5.18): the
// largest slew rate is the wheel momentum storage over the inertia about
// the slew axis, the largest slew acceleration the wheel's continuous
// acceleration torque over that inertia,
//   omega_max = L_RW / I,     alpha_max = tau_max / I.            (5.17, 5.18)
// Seed 000 has one axis and a scalar I_RSS. For a rotation about a unit
// body axis e of a rigid body with inertia matrix J, the angular momentum
// of the rate omega is J e omega, of magnitude |J e| omega, so the
// eigenaxis generalisation used here is I(e) = |J e| (equal to I for a
// scalar inertia, and to the principal moment about a principal axis). The
// wheel set's momentum and torque envelopes are taken as spheres of radius
// L_RW and tau_max (a conservative reading of a 3-wheel or pyramid set),
// and the gyroscopic torque omega x J omega (zero about a principal axis,
// O(omega^2) otherwise) is not budgeted.
//
// Trajectory: bang-coast-bang on the slew angle (seed 000 Eq. 5.16 is the
// bang-bang case: +alpha for the first half, -alpha for the second half).
// With a = alpha_max and w = omega_max, a slew of angle theta takes
//   theta <= w^2 / a:  t_acc = sqrt(theta / a), no coast, T = 2 t_acc,
//                      peak rate a t_acc (< w);
//   theta >  w^2 / a:  t_acc = w / a, coast (theta - w^2 / a) / w at w,
//                      T = 2 t_acc + t_coast.
// This is the minimum-time profile for |theta''| <= a, |theta'| <= w with
// theta' = 0 at both ends (rest to rest).
//
// Attitude along an eigenaxis slew from q_0 to q_1 (q_BN, quaternion.h):
// q_10 = q_1 (x) q_0^-1 has rotation vector e * Theta (Theta in [0, pi]);
//   q(t) = exp(e theta(t)) (x) q_0   (quaternionFromRotationVector),
// and, with quaternion.h's kinematics, the body rate omega_BN_B = -e theta'(t),
// the body acceleration -e theta''(t) (e has the same components in every
// intermediate body frame: it is the rotation axis).

#include <Eigen/Core>

#include "core/attitude/quaternion.h"

namespace ogns::imaging {

// The platform's agility inputs. Units: kg m^2, N m s, N m.
struct AgilityConfig {
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // body inertia J (symmetric, positive definite)
  double wheel_momentum_nms = 0.0;  // available wheel momentum storage L_RW [N m s] (seed 000 Sec. 5.2.7)
  double wheel_torque_nm = 0.0;     // maximum continuous acceleration torque tau_max [N m]
  // Optional caps below the wheel-derived limits (0 = none) [rad/s, rad/s^2].
  double rate_cap_radps = 0.0;
  double accel_cap_radps2 = 0.0;
};

struct SlewLimits {
  double max_rate_radps = 0.0;     // omega_max [rad/s]
  double max_accel_radps2 = 0.0;   // alpha_max [rad/s^2]
};

// Throws Error(kInvalidArgument) naming the field when the inertia is not
// symmetric positive definite ("inertia_kgm2"), or a momentum / torque /
// cap is negative or not finite, or momentum / torque is zero.
void validateAgility(const AgilityConfig& a);

// Eq. 5.17-5.18 about the unit body axis e: L_RW / |J e|, tau_max / |J e|,
// then the caps.
SlewLimits slewLimitsAboutAxis(const AgilityConfig& a, const Eigen::Vector3d& axis_B);
// The same for the worst axis (the largest principal moment): limits that
// hold about every axis.
SlewLimits slewLimitsAnyAxis(const AgilityConfig& a);

// The bang-coast-bang angle profile theta(t) on [0, duration].
struct BangCoastBang {
  double angle_rad = 0.0;        // total slew angle Theta >= 0
  double accel_radps2 = 0.0;     // |theta''| during the bangs
  double accel_time_s = 0.0;     // duration of each bang
  double coast_time_s = 0.0;     // duration of the coast (0: bang-bang)
  double peak_rate_radps = 0.0;  // rate at the end of the first bang (= the coast rate)

  double duration() const { return 2.0 * accel_time_s + coast_time_s; }
  double angleAt(double t_s) const;   // theta(t), clamped to [0, Theta] outside [0, duration]
  double rateAt(double t_s) const;    // theta'(t)
  double accelAt(double t_s) const;   // theta''(t): +a, 0, -a (0 outside)
};

// Minimum-time rest-to-rest profile of `angle_rad` (>= 0) under `limits`
// (both > 0; Error(kInvalidArgument) otherwise).
BangCoastBang minimumTimeProfile(double angle_rad, const SlewLimits& limits);

// A rest-to-rest eigenaxis slew between two attitudes.
class EigenaxisSlew {
 public:
  EigenaxisSlew() = default;
  // Limits about the slew's own eigenaxis (slewLimitsAboutAxis); a zero
  // angle gives a zero-duration slew.
  EigenaxisSlew(const attitude::Quaternion& q_from_BN, const attitude::Quaternion& q_to_BN, const AgilityConfig& a);

  const attitude::Quaternion& from() const { return q_from_; }
  const attitude::Quaternion& to() const { return q_to_; }
  const Eigen::Vector3d& axis() const { return axis_; }   // unit eigenaxis e (body)
  const SlewLimits& limits() const { return limits_; }
  const BangCoastBang& profile() const { return profile_; }
  double angle() const { return profile_.angle_rad; }
  double duration() const { return profile_.duration(); }

  // At t_s seconds after the slew start (clamped to [0, duration]).
  attitude::Quaternion attitudeAt(double t_s) const;
  Eigen::Vector3d rateAt(double t_s) const;   // omega_BN_B [rad/s]
  Eigen::Vector3d accelAt(double t_s) const;  // d omega_BN_B / dt [rad/s^2]

 private:
  attitude::Quaternion q_from_ = attitude::Quaternion::Identity();
  attitude::Quaternion q_to_ = attitude::Quaternion::Identity();
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitX();
  SlewLimits limits_;
  BangCoastBang profile_;
};

// Just the slew time between two attitudes (what the planner searches on).
double slewDuration(const attitude::Quaternion& q_from_BN, const attitude::Quaternion& q_to_BN, const AgilityConfig& a);

}  // namespace ogns::imaging
