#pragma once
// Dilution of precision of a single-point solution.
//
// With the linearised pseudorange model of thesis Eq. 3.5, G has one row
// [-1_i^T  1] per satellite (1_i the unit line of sight receiver -> satellite,
// ITRF), and Q = (G^T G)^-1 (unweighted, the classical definition: Misra &
// Enge, "Global Positioning System", 2nd ed., section 6.1.3). The position
// block of Q is rotated into the local east/north/up axes of the receiver
// (geodetic normal at its position) before the horizontal and vertical parts
// are taken:
//   GDOP = sqrt(tr Q), PDOP = sqrt(Q_ee + Q_nn + Q_uu), HDOP = sqrt(Q_ee + Q_nn),
//   VDOP = sqrt(Q_uu), TDOP = sqrt(Q_tt)   (Q_tt in metres of c*dt per metre of range).
// For a receiver in orbit "up" is the ellipsoid normal below it, so VDOP is
// the radial dilution and HDOP the along/cross-track one.

#include <Eigen/Core>
#include <span>

namespace ogns {

struct Dops {
  double gdop = 0.0, pdop = 0.0, hdop = 0.0, vdop = 0.0, tdop = 0.0;
  bool valid = false;  // false: fewer than 4 lines of sight or a singular geometry
};

// DOPs for unit lines of sight `los_itrf` (receiver -> satellite) seen from
// `r_receiver_itrf_m` (used only for the east/north/up axes).
Dops computeDops(std::span<const Eigen::Vector3d> los_itrf, const Eigen::Vector3d& r_receiver_itrf_m);
// The same with the receiver's east/north/up rows already at hand (enuRotation()).
Dops computeDops(std::span<const Eigen::Vector3d> los_itrf, const Eigen::Matrix3d& enu_rows);

// Rows are the east, north and up unit vectors (ITRF) at a position, from
// its geodetic latitude and longitude.
Eigen::Matrix3d enuRotation(const Eigen::Vector3d& r_itrf_m);

}  // namespace ogns
