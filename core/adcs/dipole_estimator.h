#pragma once
// On-board residual-dipole estimation by least squares on the gyro-measured
// rate change (ogns's addition for issue 15; the idea of estimating the
// residual magnetic moment from the attitude motion is that of Inamori,
// Sako & Nakasuka 2011, Adv. Space Res. 48(3), who use an EKF; this is the
// batch least-squares form of the same regression).
//
// Model (Euler's equation integrated over a window of W control periods,
// trapezoid per period):
//   J (omega_end - omega_start) = sum_k int [ -omega x J omega + tau_known
//                                 + m_c x B ] dt  +  int m_r x B dt
//                                 (+ tau_b * W T, optional constant body torque)
// with m_c the dipole the magnetorquers held (known to the flight code),
// tau_known the modelled torques (gravity gradient from the attitude
// estimate), B the measured field. m_r x B = -[B x] m_r is linear in the
// unknown m_r, so each window gives 3 equations
//   y = J dOmega - int(known) = Phi theta,  Phi = [ -int [B x] dt | s W T I ],
// theta = [m_r; tau_b / s] (s = 5e-5 T scales the bias columns to the dipole
// columns' size). Normal equations accumulated over every window (optionally
// with a forgetting factor lambda per window): A = sum Phi^T Phi, b = sum
// Phi^T y, theta = A^-1 b. As B turns in the body over the orbit every
// component of m_r is seen. Units: SI (A m^2, N m, T, rad/s, s).

#include <Eigen/Core>

namespace ogns::adcs {

class ResidualDipoleLsEstimator {
 public:
  // inertia_B [kg m^2]; window_periods W >= 1; torque_bias: also estimate a
  // constant body-fixed torque; forgetting lambda in (0, 1] per window.
  ResidualDipoleLsEstimator(const Eigen::Matrix3d& inertia_B, int window_periods, bool torque_bias,
                            double forgetting = 1.0);

  // One control period of length T [s] ended: body rate [rad/s] and field [T]
  // at its start and end, the dipole held over it [A m^2], the modelled
  // torques at both ends [N m] (gravity gradient; zero if not modelled).
  void addPeriod(double T, const Eigen::Vector3d& w0, const Eigen::Vector3d& w1, const Eigen::Vector3d& B0,
                 const Eigen::Vector3d& B1, const Eigen::Vector3d& m_c, const Eigen::Vector3d& tau0,
                 const Eigen::Vector3d& tau1);

  int windows() const { return windows_; }
  // Smallest eigenvalue of the dipole block of A [(T s)^2]: the information
  // on m_r gathered so far (0 until three independent field directions).
  double minInformation() const;
  // Current estimates (zero until the normal equations are regular).
  const Eigen::Vector3d& dipole() const { return m_hat_; }      // [A m^2]
  const Eigen::Vector3d& torqueBias() const { return tau_hat_; }  // [N m]

 private:
  void solve();
  Eigen::Matrix3d J_;
  int W_;
  bool bias_;
  double lambda_;
  int count_ = 0, windows_ = 0;
  Eigen::Vector3d w_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d y_acc_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d phi_m_ = Eigen::Matrix3d::Zero();
  double t_acc_ = 0.0;
  Eigen::Matrix<double, 6, 6> A_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d m_hat_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_hat_ = Eigen::Vector3d::Zero();
};

}  // namespace ogns::adcs
