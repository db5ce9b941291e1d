#pragma once
// Three-axis reaction-wheel attitude TRACKING control (issue 16: flying an
// imaging plan's attitude profile through the wheel dynamics).
//
// Reference: an attitude q_RN(t) with its rate omega_RN_R and acceleration
// alpha_RN_R (R components). Error (quaternion.h convention):
//   q_BN = dq(dtheta) (x) q_RN,  dtheta = errorVector(q_BN, q_RN)  (B comps),
// so dcm_BN = (I + [dtheta x]) dcm_RN: the body is the reference rotated by
// -dtheta and has to turn by +dtheta (the sign of quaternionPdTorque,
// controllers.h). Reference rate in B: omega_r_B = dcm_BR omega_RN_R with
// q_BR = q_BN (x) q_RN^-1; rate error domega = omega_BN_B - omega_r_B.
//
// Law (quaternion-error PD + feed-forward; Wie 2008 Sec. 7.3.1, Markley &
// Crassidis 2014 Sec. 7.4 tracking form, in this sign convention):
//   wdot_d = dcm_BR alpha_RN_R - omega x omega_r_B        (d/dt of omega_r_B in B)
//   tau_c  = J (wn^2 dtheta - 2 zeta wn domega) + J wdot_d + omega x (J omega + h_w)
// tau_c is the torque the wheels must exert on the body:
//   J domega_dot = tau_ext - omega x (J omega + h_w) - tau_wheels
// (rigid_body.h gyrostat), so tau_wheels = -tau_c makes the closed loop
// J (ddtheta + 2 zeta wn ddtheta' + wn^2 dtheta) = tau_ext to first order: a
// second-order error with natural frequency wn [rad/s] and damping zeta on
// every axis (J scales the gains, Kp = J wn^2, Kd = 2 zeta wn J).
// Integral action (optional, integral_pole_radps = p > 0): the closed loop
// (s^2 + 2 zeta wn s + wn^2)(s + p), i.e.
//   Kp = J (wn^2 + 2 zeta wn p),  Kd = J (2 zeta wn + p),  Ki = J wn^2 p,
//   tau_c += Kp dtheta - Kd domega + Ki int dtheta dt  (instead of the PD terms);
// it removes the steady error of a constant disturbance (an error of the
// friction model fed forward, a bias torque). Anti-windup: the integral only
// accumulates while |dtheta| < integral_window_rad (not during a slew's
// transient) and its torque is clamped to integral_torque_limit_Nm per axis.
// The wheel torques are then turned into motor currents by
// ReactionWheelArray (friction feed-forward, limits).
//
// Reaction-wheel array: N wheels with unit spin axes a_i (B), each the
// reaction_wheel.h motor model (seed 000 Eq. 5.14 viscous-Coulomb friction,
// current limit, speed cut). h_i = J_w w_i (w_i relative to the body, the
// gyrostat's h_wheels = sum h_i a_i; the J_w a_i.omega_dot term of the wheel
// axial equation is neglected, J_w / J ~ 4e-4 here). Net torque on wheel i:
// tau_i = K_tau i_applied - f(w_i); the body feels -sum tau_i a_i.
// Allocation: tau_i = (A^+ tau_wheels)_i with A = [a_1 .. a_N] (minimum-norm
// pseudo-inverse; A^-1 for three orthogonal wheels); commanded current
// i_i = (tau_i + s_f f(w_meas_i)) / K_tau, s_f the friction-compensation
// scale (1 = the model exactly, the truth friction in the plant being f).

#include <vector>

#include <Eigen/Core>

#include "core/adcs/reaction_wheel.h"
#include "core/attitude/quaternion.h"

namespace ogns::adcs {

struct TrackingGains {
  double natural_frequency_radps = 1.0;  // wn [rad/s]
  double damping = 0.9;                  // zeta [-]
  bool feed_forward = true;              // the J wdot_d + omega x H terms
  double integral_pole_radps = 0.0;      // p (0: PD only) [rad/s]
  double integral_window_rad = 1.0 * 3.14159265358979323846 / 180.0;  // integrate only below this error [rad]
  double integral_torque_limit_Nm = 5e-4;  // |Ki int dtheta| per axis [N m]
};

struct AttitudeReference {
  attitude::Quaternion q_RN = attitude::Quaternion::Identity();
  Eigen::Vector3d omega_RN_R = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d alpha_RN_R = Eigen::Vector3d::Zero();  // [rad/s^2]
};

struct TrackingOutput {
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();      // tau_c, on the body [N m]
  Eigen::Vector3d error_B = Eigen::Vector3d::Zero();       // dtheta [rad]
  Eigen::Vector3d rate_error_B = Eigen::Vector3d::Zero();  // domega [rad/s]
};

class TrackingController {
 public:
  // Throws Error(kInvalidArgument) naming the field for a non-symmetric or
  // non-positive-definite inertia, wn <= 0 or zeta < 0.
  TrackingController(const Eigen::Matrix3d& inertia_B, const TrackingGains& gains);
  // q_BN, omega_BN_B: the measured (estimated) attitude and rate; h_wheels_B
  // the measured wheel momentum [N m s].
  TrackingOutput torque(const attitude::Quaternion& q_BN, const Eigen::Vector3d& omega_BN_B,
                        const Eigen::Vector3d& h_wheels_B, const AttitudeReference& ref) const;
  // The same plus the integral term, whose state advances by dt_s [s] with
  // this sample's error (rectangle rule; held over the control period).
  TrackingOutput step(const attitude::Quaternion& q_BN, const Eigen::Vector3d& omega_BN_B,
                      const Eigen::Vector3d& h_wheels_B, const AttitudeReference& ref, double dt_s);
  void resetIntegral() { integral_.setZero(); }
  const Eigen::Vector3d& integral() const { return integral_; }  // int dtheta dt [rad s]
  const TrackingGains& gains() const { return gains_; }

 private:
  Eigen::Matrix3d J_;
  TrackingGains gains_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

class ReactionWheelArray {
 public:
  // axes_B: 3 x N, each column a spin axis (normalised here); rank 3.
  // Throws Error(kInvalidArgument) for fewer than 3 wheels or rank < 3.
  ReactionWheelArray(const Eigen::Matrix3Xd& axes_B, const WheelParameters& wheel);
  int size() const { return static_cast<int>(axes_.cols()); }
  const Eigen::Matrix3Xd& axes() const { return axes_; }
  const ReactionWheel& wheel() const { return wheel_; }

  // Wheel speeds relative to the body from h_wheels_B (the minimum-norm
  // split h_i = (A^+ h)_i, exact when h was built from the wheels) [rad/s].
  Eigen::VectorXd speeds(const Eigen::Vector3d& h_wheels_B) const;
  Eigen::Vector3d momentum(const Eigen::VectorXd& speeds_radps) const;  // sum J_w w_i a_i [N m s]
  // Commanded currents [A] for the net wheel torque tau_wheels_B [N m] at the
  // measured speeds (friction feed-forward scaled by friction_scale), before
  // the limits (the motor driver applies them: appliedCurrent).
  Eigen::VectorXd currents(const Eigen::Vector3d& tau_wheels_B, const Eigen::VectorXd& speeds_radps,
                           double friction_scale = 1.0) const;
  // Net torque on the wheels, sum a_i (K_tau i_applied - f(w_i)) [N m], for
  // commanded currents at the true speeds (limits included).
  Eigen::Vector3d netTorque(const Eigen::VectorXd& commanded_A, const Eigen::VectorXd& speeds_radps) const;
  // The applied currents (limits) [A].
  Eigen::VectorXd appliedCurrents(const Eigen::VectorXd& commanded_A, const Eigen::VectorXd& speeds_radps) const;

 private:
  Eigen::Matrix3Xd axes_;
  Eigen::MatrixX3d pinv_;  // N x 3
  ReactionWheel wheel_;
};

}  // namespace ogns::adcs
