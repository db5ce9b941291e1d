#pragma once
// The prediction model of the RDEKF (thesis Sec. 3.4.1, Algorithm 3.3 steps
// 3-4): one RK4 step of Cowell's method in the Eci frame with the state
// transition matrix and the sensitivities to the estimated parameters.
//
//   y = [r; v] (Eci),  y' = [v; a_model(tau, r, v; B) + E(r, v) a_emp(tau)]
//   a_emp(tau) = a_emp(tau0) exp(-(tau - tau0) / tau_emp)   (Gauss-Markov mean)
//   E = [R T N]: radial r/|r|, cross-track (r x v)/|r x v|, along-track N x R
//
// Outputs for a step of length h from tau0:
//   Phi = d y(tau0 + h) / d y(tau0)                      (6x6)
//   Psi = d y(tau0 + h) / d [B, a_R, a_T, a_N](tau0)      (6x4)
// by the thesis's Taylor form (Eq. 3.10) of the augmented system
//   F_aug = [F G; 0 D],  F = [0 I; A Bv],  G = [0; da/dB, E],  D = diag(0, -1/tau_emp I3)
//   Phi ~ I + F h + F^2 h^2/2,  Psi ~ G h + (F G + G D) h^2/2,
// with A = da/dr, Bv = da/dv at the start of the step, or by integrating
// the variational equations Phi' = F Phi, Psi' = F Psi + G with RK4 together
// with the state (the 66-vector [y; vec Phi; vec Psi]).
// The partials of E a_emp with respect to r and v are neglected: they are of
// order |a_emp| / |r| ~ 1e-12 1/s^2 against |A| ~ 1e-6 1/s^2.
//
// Model choice: TB and TBJ2 without drag use the closed-form fields of
// zonal_gravity.h directly (the fast path, no time argument); every other
// configuration goes through ForceModel.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/orbit/arc_frame.h"
#include "core/orbit/force_model.h"
#include "core/orbit/runge_kutta.h"
#include "core/orbit/state_transition.h"

namespace ogns::orbit {

using Matrix64d = Eigen::Matrix<double, 6, 4>;

struct FilterStepInput {
  double drag_b_m2pkg = 0.0;                                 // B for this step (used when the model has drag)
  Eigen::Vector3d a_emp_rtn_mps2 = Eigen::Vector3d::Zero();  // empirical acceleration at the step start [m/s^2]
  double emp_tau_s = 0.0;                                    // its correlation time [s]; 0 = no empirical term
  bool want_sensitivities = false;                           // compute Psi
};

struct FilterStepOutput {
  Vector6d y = Vector6d::Zero();       // Eci state at tau0 + h
  Matrix6d phi = Matrix6d::Identity();
  Matrix64d psi = Matrix64d::Zero();   // columns: B, a_R, a_T, a_N
};

// The RTN (radial, along-track, cross-track) axes of a state as the columns
// of a rotation matrix into the state's frame.
Eigen::Matrix3d rtnAxes(const Eigen::Vector3d& r, const Eigen::Vector3d& v);

class FilterDynamics {
 public:
  FilterDynamics(const ForceModelConfig& config, const ArcFrame& frame);

  const ForceModelConfig& config() const { return config_; }
  const ArcFrame& frame() const { return frame_; }
  // True when the closed-form TB/TBJ2 field is used instead of ForceModel.
  bool lean() const { return !model_.has_value(); }

  FilterStepOutput step(double tau0, const Vector6d& y_eci, double h, StmMethod method,
                        const FilterStepInput& in) const;

 private:
  ForceModelConfig config_;
  ArcFrame frame_;
  mutable std::optional<ForceModel> model_;  // mutable: B is set per step (single-threaded use)
};

}  // namespace ogns::orbit
