#include "core/adcs/disturbance_torques.h"

#include <cmath>

#include "core/error.h"

namespace ogns::adcs {

Eigen::Vector3d aerodynamicForce(double rho_kgpm3, double drag_area_m2, const Eigen::Vector3d& v_rel) {
  if (rho_kgpm3 < 0.0 || drag_area_m2 < 0.0)
    throw Error(ErrorCode::kInvalidArgument, "aerodynamicForce: density and C_d A must be >= 0");
  return -0.5 * rho_kgpm3 * drag_area_m2 * v_rel.norm() * v_rel;
}

Eigen::Vector3d aerodynamicTorque(double rho_kgpm3, const AeroParameters& p, const Eigen::Vector3d& v_rel_B) {
  return p.r_cp_B.cross(aerodynamicForce(rho_kgpm3, p.drag_area_m2, v_rel_B));
}

Eigen::Vector3d aerodynamicTorqueAt(double rho, double cda, const Eigen::Vector3d& r_cp_B, const Eigen::Vector3d& v_rel_B) {
  return r_cp_B.cross(aerodynamicForce(rho, cda, v_rel_B));
}

Eigen::Vector3d movingCentreOfPressure(const AeroParameters& p, const Eigen::Vector3d& w, double t) {
  constexpr double k120 = 2.0 * 3.14159265358979323846 / 3.0;
  const double r0 = p.r_cp_B.norm();
  return r0 * Eigen::Vector3d(std::cos(w.x() * t + p.cp_phase_rad), std::cos(w.y() * t + p.cp_phase_rad + k120),
                              std::cos(w.z() * t + p.cp_phase_rad + 2.0 * k120));
}

Eigen::Vector3d residualDipoleTorque(const Eigen::Vector3d& m_r_B, const Eigen::Vector3d& B_B) {
  return m_r_B.cross(B_B);
}

Eigen::Vector3d solarRadiationTorque(const SrpParameters& p, const Eigen::Vector3d& s_B, double sunlit_fraction,
                                     double sun_distance_au) {
  if (sunlit_fraction <= 0.0) return Eigen::Vector3d::Zero();
  if (sun_distance_au <= 0.0) throw Error(ErrorCode::kInvalidArgument, "solarRadiationTorque: distance must be > 0");
  const double n = s_B.norm();
  if (n == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d F =
      -(p.pressure_npm2 / (sun_distance_au * sun_distance_au)) * p.reflectivity_cr * p.area_m2 * sunlit_fraction * (s_B / n);
  return p.r_cp_B.cross(F);
}

double circularSpeedTable72(double height_m) {
  constexpr double kMu = 3.986004418e14;    // [m^3/s^2]
  constexpr double kRmean = 6371.0e3;       // [m]
  return std::sqrt(kMu / (kRmean + height_m));
}

}  // namespace ogns::adcs
