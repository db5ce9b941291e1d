#pragma once
// Magnetic attitude controllers of seed 001 Sec. 6.2/6.3 with the units of
// the Sec. 7.2 gains (they only make sense as duty-cycle outputs):
//
//   B-dot            D = k_b * dB/dt[nT/s]                 (Eq. 6.9)
//                    k_b = -0.00025: the 0.8 duty saturation is reached at
//                    3200 nT/s, as Sec. 7.2 states.
//   bang-bang B-dot  D_i = -D_bb sign(dB_i/dt)              (Eq. 6.11), D_bb = 0.1
//   gyro feedback    D = k_g * (omega[deg/s] x B[T])         (Eq. 6.12)
//                    k_g = -3500: saturation at 0.8 for 4.5 deg/s in 50 uT,
//                    as Sec. 7.2 states. Signs: the seed quotes k < 0 for
//                    all three laws without saying on which side of the
//                    equation; here the magnitudes are the seed's and the
//                    signs are the damping ones (torque m x B =
//                    |k| |B|^2 (I - b b^T) (-omega), Eq. 6.13), checked by
//                    the tests (the kinetic energy must fall).
//   quaternion PD    tau_d = -(k_e dq_e + k_w omega_BO)      (Eq. 6.19)
//                    m = B x tau_d / |B|^2                   (Eq. 6.20 form)
//                    dq = q_BO (error from the orbit frame O to B; nadir
//                    pointing: q_d = identity in O = LVLH, z to nadir).
// Outputs are requested dipoles [A m^2] (duty * m_max) that Magnetorquers
// then saturates and quantises (Eq. 4.21).

#include <Eigen/Core>

#include "core/attitude/quaternion.h"

namespace ogns::adcs {

struct DetumbleGains {
  double bdot_gain = 0.00025;          // |k_b| [duty per nT/s] (seed 001 Sec. 7.2)
  double bangbang_duty = 0.1;          // D_bb [-]
  double gyro_gain = 3500.0;           // |k_g| [duty per (deg/s * T)]
  // Seed 001 Sec. 7.2: "the bang bang B-dot works with normalized vectors":
  // D = -D_bb dB/|dB| (true, the default) rather than Eq. 6.11's per-axis
  // sign. Table 7.16's bang-bang energy rate, 37-39 mW in all four cases, is
  // the normalised law's D_bb (|u_x|+|u_y|+|u_z|) V^2/R = 0.1 x 1.5 x 259 mW
  // on average; the per-axis sign would draw 78 mW.
  bool bangbang_normalized = true;
};
// D = -D_bb dB/|dB| [A m^2 = duty x m_max] (the normalised bang-bang B-dot).
Eigen::Vector3d bangBangBdotDipoleNormalized(const Eigen::Vector3d& dBdt_B, double duty, double m_max_Am2);

// dB/dt in B components [T/s]; m_max per coil [A m^2]. Returns the requested dipole.
Eigen::Vector3d bdotDipole(const Eigen::Vector3d& dBdt_B, double gain, double m_max_Am2);
Eigen::Vector3d bangBangBdotDipole(const Eigen::Vector3d& dBdt_B, double duty, double m_max_Am2);
// omega_BN_B [rad/s], B_B [T].
Eigen::Vector3d gyroFeedbackDipole(const Eigen::Vector3d& omega_B, const Eigen::Vector3d& B_B, double gain,
                                   double m_max_Am2);

struct PdGains {
  // Defaults: the pair that converges in the disturbance-free dipole-field
  // test (tests/core/adcs/adcs_physics_test.cpp); NOT tuned for the seed-001
  // environment, where no pair tried holds nadir (bench/RESULTS.md).
  double k_e = 1.0e-8;  // proportional gain on the quaternion vector part [N m]
  double k_w = 1.0e-5;  // derivative gain on omega_BO [N m s]
};
// q_BO: body relative to the orbit (LVLH) frame; omega_BO_B the body rate
// relative to O [rad/s]. Returns the requested dipole [A m^2] (Eq. 6.19/6.20).
// The PD torque demand itself, tau_d = k_e q_vec - k_w omega_BO (the sign of
// q_vec for the q_BN convention, see quaternionPdDipole) [N m].
Eigen::Vector3d quaternionPdTorque(const attitude::Quaternion& q_BO, const Eigen::Vector3d& omega_BO_B, const PdGains& gains);
Eigen::Vector3d quaternionPdDipole(const attitude::Quaternion& q_BO, const Eigen::Vector3d& omega_BO_B,
                                   const Eigen::Vector3d& B_B, const PdGains& gains);

// LVLH orbit frame of seed 001 Sec. 6.3 (o_3 to nadir, o_2 against the orbit
// normal, o_1 = o_2 x o_3 ~ along the velocity): q_ON and its rate
// omega_ON_N = r x v / |r|^2 [rad/s].
attitude::Quaternion lvlhAttitude(const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N);
Eigen::Vector3d lvlhRateN(const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N);

}  // namespace ogns::adcs
