#include "core/gnss/dop.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/frames/geodetic.h"

namespace ogns {

Eigen::Matrix3d enuRotation(const Eigen::Vector3d& r_itrf_m) {
  const Geodetic g = itrfToGeodetic(r_itrf_m);
  const double sl = std::sin(g.lat_rad), cl = std::cos(g.lat_rad);
  const double so = std::sin(g.lon_rad), co = std::cos(g.lon_rad);
  Eigen::Matrix3d r;
  r << -so, co, 0.0,            // east
      -sl * co, -sl * so, cl,   // north
      cl * co, cl * so, sl;     // up
  return r;
}

Dops computeDops(std::span<const Eigen::Vector3d> los_itrf, const Eigen::Vector3d& r_receiver_itrf_m) {
  if (los_itrf.size() < 4) return Dops{};
  return computeDops(los_itrf, enuRotation(r_receiver_itrf_m));
}

Dops computeDops(std::span<const Eigen::Vector3d> los_itrf, const Eigen::Matrix3d& r) {
  Dops d;
  if (los_itrf.size() < 4) return d;
  Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector3d& e : los_itrf) {
    const Eigen::Vector4d g(-e.x(), -e.y(), -e.z(), 1.0);
    n.noalias() += g * g.transpose();
  }
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(n);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return d;
  const Eigen::Matrix4d q = ldlt.solve(Eigen::Matrix4d::Identity());
  if (!q.allFinite() || q.diagonal().minCoeff() <= 0.0) return d;
  const Eigen::Matrix3d q_enu = r * q.topLeftCorner<3, 3>() * r.transpose();
  d.hdop = std::sqrt(q_enu(0, 0) + q_enu(1, 1));
  d.vdop = std::sqrt(q_enu(2, 2));
  d.pdop = std::sqrt(q_enu.trace());
  d.tdop = std::sqrt(q(3, 3));
  d.gdop = std::sqrt(q.trace());
  // Conditioning guard: a geometry whose DOP exceeds 1e6 is numerically singular.
  d.valid = std::isfinite(d.gdop) && d.gdop < 1e6;
  return d;
}

}  // namespace ogns
