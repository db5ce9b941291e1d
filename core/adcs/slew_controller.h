#pragma once
// Single-axis reaction-wheel slew control of seed 000 Sec. 5.3 (the RSS
// air-bearing platform with the LORIS wheel): the Eq. 5.16 there-and-back
// reference trajectory and the proportional slew controller of Fig. 21,
// i(t) = K_p eps(t), eps = r - theta, tuned in seed 000 Tables 11-12.
//
// Plant (seed 000 Sec. 5.3.1, Fig. 20): a rigid platform of inertia I_p about
// the rotation axis carrying the wheel on a revolute joint, no external torque.
// With tau_w = K_tau i - f(w) the net torque on the wheel (Eq. 5.14 friction,
// w the wheel speed relative to the platform):
// the wheel spin axis along -z (so that a positive current turns the platform
// positive and the seed's positive gain closes a negative feedback loop):
//     J_w d/dt (w - theta_dot) = tau_w,     I_p d/dt theta_dot = tau_w,
// friction being internal, H = I_p theta_dot - J_w (w - theta_dot) is constant.
//   control   zero-order hold at the control period dt: eps_k = r_k - theta_k,
//             i_k = clamp(K_p eps_k, +-i_max) (ReactionWheel limits), held
//             over [t_k, t_k + dt); the plant integrated by RK4 in substeps.
//   i_max     seed 000 Table 12 test 5 saturates at 850 mA (the EC20's short-
//             term limit, Sec. 5.2.4: up to 900 mA), not the 560 mA steady one.
// Metrics of seed 000 Sec. 5.3.3: maximum |eps|, mean |eps|, maximum |i|,
// maximum |w|, and the maximum of a moving standard deviation of the control
// input (window in samples; the seed does not give its window, see
// bench/RESULTS.md) as the stability indicator.

#include <vector>

#include "core/adcs/reaction_wheel.h"

namespace ogns::adcs {

struct SlewTrajectoryOptions {
  double slew_angle_rad = 20.0 * 3.14159265358979323846 / 180.0;  // theta_slew [rad]
  double accel_radps2 = 0.1 * 3.14159265358979323846 / 180.0;     // alpha_slew [rad/s^2]
  double dt_s = 0.01;             // sample time of Eq. 5.16 [s]
  double lead_s = 5.0;            // rest at 0 before the first slew [s]
  double hold_s = 10.0;           // station-keeping at theta_slew [s]
  double tail_s = 10.0;           // rest at 0 after the return slew [s]
};

struct SlewReference {
  std::vector<double> t_s, r_rad, rdot_radps, rddot_radps2;
};

// Eq. 5.16: r, rdot propagated with alpha = +alpha_slew on (0, T/2],
// -alpha_slew on (T/2, T], 0 otherwise; then the same negative slew back.
// T = 2 sqrt(theta_slew / alpha_slew) rounded up to an even number of steps,
// with alpha rescaled (by < dt/T) so the slew ends exactly at theta_slew with
// zero rate. Throws kInvalidArgument for non-positive angle, accel, dt or
// negative durations.
SlewReference slewTrajectoryEq516(const SlewTrajectoryOptions& o);

struct SlewPlant {
  double platform_inertia_kgm2 = 2.605e-2;  // I_RSS (seed 000 Eq. 5.17) [kg m^2]
  WheelParameters wheel = lorisRssWheel();   // Table 7 -500 mA model, 850 mA limit
  static WheelParameters lorisRssWheel() {
    WheelParameters p = lorisWheelTable7();
    p.current_limit_A = 0.85;  // Table 12 test 5
    return p;
  }
};

struct SlewRunOptions {
  double kp_A_per_rad = 1.0 * 180.0 / 3.14159265358979323846;  // K_p [A/rad] (1000 mA/deg = 57.3 A/rad)
  int substeps = 4;         // RK4 steps per control period [-]
  int std_window = 10;      // moving standard deviation window [samples]
  // Samples between the angle measurement and the current it produces: 0 =
  // measured and applied at t_k; 1 = the command from theta_k-1 applied on
  // [t_k, t_k+1) (a flight computer that reads, computes, then writes).
  int delay_samples = 0;
};

struct SlewRunResult {
  std::vector<double> t_s, r_rad, theta_rad, current_A, wheel_radps;  // per control period
  double max_error_rad = 0.0;
  double mean_abs_error_rad = 0.0;
  double max_abs_current_A = 0.0;
  double max_current_signed_A = 0.0;   // the current of largest magnitude, with its sign [A]
  double max_abs_wheel_radps = 0.0;
  double max_wheel_signed_radps = 0.0;
  double max_current_std_A = 0.0;      // max of the moving sample standard deviation of i [A]
  double mean_error_rad = 0.0;         // signed mean of eps (the lag of the two slews cancels) [rad]
  // Stability indicator: standard deviation of the current over the last
  // 2 s of the run (the platform at rest at 0): ~0 for a stable loop, a
  // sustained oscillation otherwise [A].
  double tail_current_std_A = 0.0;
  double final_momentum_Nms = 0.0;     // H = I_p theta_dot - J_w (w - theta_dot) at the end (0 from rest) [N m s]
};

// Closed-loop run from rest at theta = 0, w = 0 over the reference's samples
// (the control period is the reference's dt). Throws kInvalidArgument for a
// reference with fewer than 2 samples, non-positive inertia or substeps,
// std_window < 2.
SlewRunResult simulateSlewP(const SlewPlant& plant, const SlewReference& ref, const SlewRunOptions& opt);

}  // namespace ogns::adcs
