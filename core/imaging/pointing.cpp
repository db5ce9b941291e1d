#include "core/imaging/pointing.h"

#include <cmath>

#include "core/attitude/sun_direction.h"
#include "core/error.h"
#include "core/frames/earth_rotation.h"
#include "core/frames/gcrs.h"

namespace ogns::imaging {

namespace {

constexpr double kQNodeS = 600.0;  // Q once per 10 minutes (gcrs.h: < 5e-9 rad within +-5 min)

Eigen::Matrix3d triad(const Eigen::Vector3d& first, const Eigen::Vector3d& second) {
  Eigen::Matrix3d m;
  const Eigen::Vector3d t1 = first.normalized();
  const Eigen::Vector3d t2 = t1.cross(second).normalized();
  m.col(0) = t1;
  m.col(1) = t2;
  m.col(2) = t1.cross(t2);
  return m;
}

void requireAxis(const Eigen::Vector3d& v, const char* field) {
  if (!v.allFinite() || !(v.norm() > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, std::string(field) + " must be a non-zero finite body vector", {.field = field});
  }
}

}  // namespace

const char* secondaryReferenceName(SecondaryReference r) {
  return r == SecondaryReference::kSun ? "sun" : "velocity";
}

void validatePointing(const PointingConfig& c) {
  requireAxis(c.boresight_B, "boresight");
  requireAxis(c.secondary_B, "secondary_axis");
  const double s = c.boresight_B.normalized().cross(c.secondary_B.normalized()).norm();
  if (s < std::sin(3.14159265358979323846 / 180.0)) {
    throw Error(ErrorCode::kInvalidArgument, "secondary axis must not be parallel to the boresight",
                {.field = "secondary_axis", .expected = "at least 1 deg from the boresight"});
  }
}

PointingGeometry::PointingGeometry(const ItrfEphemeris& eph, const EarthOrientation& eop, const PointingConfig& config)
    : eph_(eph), eop_(eop), config_(config), node_origin_(eph.begin()) {
  validatePointing(config_);
  config_.boresight_B.normalize();
  config_.secondary_B.normalize();
}

const Eigen::Matrix3d& PointingGeometry::celestialToIntermediate(const Instant& t) const {
  const long long k = std::llround((t - node_origin_).toSeconds() / kQNodeS);
  auto it = q_nodes_.find(k);
  if (it == q_nodes_.end()) {
    const Instant node = node_origin_ + Duration::seconds(static_cast<double>(k) * kQNodeS);
    it = q_nodes_.emplace(k, celestialToIntermediateMatrix(node)).first;
  }
  return it->second;
}

SatelliteGeometry PointingGeometry::at(const Instant& t) const {
  SatelliteGeometry g;
  g.t = t;
  const StateItrf s = eph_.stateAt(t);
  g.r_itrf_m = s.r_m;
  g.v_itrf_mps = s.v_mps;
  g.itrf_to_gcrs = gcrsToItrfMatrix(t, eop_, celestialToIntermediate(t)).transpose();
  g.r_gcrs_m = g.itrf_to_gcrs * s.r_m;
  const Eigen::Vector3d omega(0.0, 0.0, kEraRate);
  g.v_gcrs_mps = g.itrf_to_gcrs * (s.v_mps + omega.cross(s.r_m));
  return g;
}

Eigen::Vector3d PointingGeometry::lineOfSight(const SatelliteGeometry& g, const Eigen::Vector3d& site_itrf_m) const {
  return (g.itrf_to_gcrs * (site_itrf_m - g.r_itrf_m)).normalized();
}

attitude::Quaternion PointingGeometry::pointAlong(const SatelliteGeometry& g, const Eigen::Vector3d& p_N) const {
  Eigen::Vector3d s_N = config_.secondary == SecondaryReference::kSun
                            ? attitude::sunDirectionFromSatellite(g.t, g.r_gcrs_m)
                            : g.v_gcrs_mps.normalized();
  const Eigen::Vector3d p = p_N.normalized();
  if (p.cross(s_N).norm() < 1e-6) s_N = g.r_gcrs_m.cross(g.v_gcrs_mps).normalized();  // orbit normal
  const Eigen::Matrix3d body = triad(config_.boresight_B, config_.secondary_B);
  const Eigen::Matrix3d inertial = triad(p, s_N);
  return attitude::dcmToQuaternion(body * inertial.transpose());
}

attitude::Quaternion PointingGeometry::targetAttitude(const Instant& t, const Eigen::Vector3d& site_itrf_m) const {
  const SatelliteGeometry g = at(t);
  return pointAlong(g, lineOfSight(g, site_itrf_m));
}

attitude::Quaternion PointingGeometry::restAttitude(const Instant& t) const {
  const SatelliteGeometry g = at(t);
  return pointAlong(g, -g.r_gcrs_m);
}

double PointingGeometry::offNadir(const Instant& t, const Eigen::Vector3d& site_itrf_m) const {
  const Eigen::Vector3d r = eph_.stateAt(t).r_m;
  const Eigen::Vector3d los = site_itrf_m - r;
  return std::atan2(los.cross(-r).norm(), los.dot(-r));
}

}  // namespace ogns::imaging
