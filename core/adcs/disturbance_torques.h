#pragma once
// Environmental disturbance torques on a small spacecraft for the ADCS
// simulation (issue 15; seed 001 Sec. 3.1 and Sec. 7.1, Tables 7.2/7.3).
// All vectors in B components unless the name says N; SI units.
//
//   aerodynamic   seed 001 Eq. 3.9a/3.11: F_d = -1/2 rho C_d A |v| v (v the
//                 velocity relative to the air, here the orbital velocity,
//                 Eq. 3.9b), tau_d = r_cp x F_d with r_cp the centre-of-pressure
//                 offset from the centre of mass. (Eq. 3.11 writes F x r_cp,
//                 i.e. the opposite sign; the torque of a force F applied at
//                 r is r x F, used here.) The seed gives the aerodynamics as a
//                 ballistic coefficient C_d A / m (0.02..0.05 m^2/kg, 0.03
//                 used) and |r_cp| = 0.01 m.
//   residual      seed 001 Eq. 3.8: tau = m_r x B_B, m_r the residual dipole
//   magnetic      [A m^2], Table 7.3: <m_r> = 5 mA m^2, 3 sigma 2 mA m^2.
//   solar         flat-plate absorption/reflection model (Markley & Crassidis
//   radiation     2014 Sec. 3.3.6.3 simplified to one effective plate):
//                 F = -P_sun C_r A s_B (nu the sunlit fraction), P_sun =
//                 1361 W/m^2 / c = 4.54e-6 N/m^2 at 1 au, tau = r_cp x F.
//                 Seed 001 has no SRP figure; at 0.01 m^2 and 0.01 m the
//                 maximum is ~6e-10 N m, 400 times below the residual dipole.
//   gravity       core/attitude/rigid_body.h gravityGradientTorque.
//   gradient

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ogns::adcs {

// Aerodynamic force and torque of seed 001 Eq. 3.9a with the ballistic
// coefficient: F_d = -1/2 rho (C_d A) |v| v, C_d A = beta * m.
// C_d A implied by seed 001 Table 7.2: F / (1/2 rho V^2) = 0.02655 m^2 in all
// three columns (the ballistic coefficient 0.03 m^2/kg times 0.885 kg; the
// table's density row is printed in reverse order of its height row:
// 3.0354e-12 kg/m^3 belongs to 400 km, 1.026e-10 to 200 km).
inline constexpr double kTable72DragArea_m2 = 0.02655;

struct AeroParameters {
  double drag_area_m2 = kTable72DragArea_m2;  // C_d * A [m^2]
  Eigen::Vector3d r_cp_B = Eigen::Vector3d(0.01, 0.0, 0.0);  // centre of pressure - centre of mass [m]
  // Seed 001 Eq. 3.12a moving centre of pressure (used by the ADCS simulator
  // when true): r_cp = r_d0 [cos(w_x t + l1), cos(w_y t + l2), cos(w_z t + l3)]
  // with w = omega_BN_B, r_d0 = |r_cp_B| and l = l0 + (0, 120, 240) deg.
  bool moving_cp_eq312a = false;
  double cp_phase_rad = 0.0;  // l0 [rad] (the seed draws it at random)
};

// Eq. 3.12a centre of pressure at time t [s] for body rate omega_B [rad/s] [m].
Eigen::Vector3d movingCentreOfPressure(const AeroParameters& p, const Eigen::Vector3d& omega_B, double t_s);

// F_d [N] in the frame of v_rel (any frame), rho [kg/m^3], v_rel [m/s].
Eigen::Vector3d aerodynamicForce(double rho_kgpm3, double drag_area_m2, const Eigen::Vector3d& v_rel);
// tau_d = r_cp_B x F_d_B [N m]; v_rel_B the air-relative velocity in B [m/s].
Eigen::Vector3d aerodynamicTorque(double rho_kgpm3, const AeroParameters& p, const Eigen::Vector3d& v_rel_B);
// Same with an explicit centre of pressure r_cp_B [m] (Eq. 3.12a's moving one).
Eigen::Vector3d aerodynamicTorqueAt(double rho_kgpm3, double drag_area_m2, const Eigen::Vector3d& r_cp_B,
                                    const Eigen::Vector3d& v_rel_B);

// tau = m_r x B [N m], m_r [A m^2], B [T] (seed 001 Eq. 3.8).
Eigen::Vector3d residualDipoleTorque(const Eigen::Vector3d& m_r_B, const Eigen::Vector3d& B_B);

struct SrpParameters {
  double area_m2 = 0.01;            // effective sunlit area [m^2]
  double reflectivity_cr = 1.3;     // C_r = 1 + reflectivity [-]
  Eigen::Vector3d r_cp_B = Eigen::Vector3d(0.01, 0.0, 0.0);  // centre of pressure offset [m]
  double pressure_npm2 = 1361.0 / 299792458.0;  // solar pressure at 1 au [N/m^2]
};
// s_B: unit vector to the Sun in B; sunlit_fraction in [0, 1] (earth_shadow.h);
// sun_distance_au scales the pressure as 1/d^2. Returns tau [N m].
Eigen::Vector3d solarRadiationTorque(const SrpParameters& p, const Eigen::Vector3d& s_B, double sunlit_fraction,
                                     double sun_distance_au = 1.0);

// Circular-orbit speed of seed 001 Table 7.2: sqrt(mu / (R + h)) with the
// mean Earth radius R = 6371 km the table uses (7672.54 m/s at 400 km).
double circularSpeedTable72(double height_m);

}  // namespace ogns::adcs
