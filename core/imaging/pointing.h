#pragma once
// Target-pointing and rest (nadir) attitudes of an imaging satellite
// (issue 16).
//
// Geometry at an instant t: the satellite's ITRF state from any
// ItrfEphemeris; ITRF -> GCRS (N, quaternion.h) by the IAU 2006/2000A
// matrix of core/frames/gcrs.h, with the celestial-to-intermediate matrix Q
// computed once per 10-minute node (its motion over 5 minutes is < 5e-9 rad,
// gcrs.h) and ERA / polar motion per instant. Inertial velocity
// v_N = M^T (v_ITRF + omega_E x r_ITRF) (omega_E along the ITRF z axis; the
// polar-motion tilt of the rotation axis, < 3e-6 rad, is neglected: the
// velocity only steers the secondary axis).
//
// Attitude (a two-vector TRIAD construction, Markley & Crassidis 2014
// Sec. 5.1.1, with the primary vector exact): the boresight body axis b_B is
// put exactly on the primary inertial direction p_N (line of sight to the
// target, or nadir); the secondary body axis s_B is put as close as
// possible to the secondary inertial direction s_N (satellite -> Sun, or the
// inertial velocity). With the orthonormal triads
//   body:     t1 = b_B,  t2 = (b_B x s_B)/|.|,  t3 = t1 x t2
//   inertial: u1 = p_N,  u2 = (p_N x s_N)/|.|,  u3 = u1 x u2
// dcm_BN = [t1 t2 t3] [u1 u2 u3]^T, so dcm_BN p_N = b_B to rounding.
// When s_N is within 1e-6 rad of +-p_N the secondary is undefined: the
// orbit normal (r x v)_N is used instead for that instant.
// Rest attitude: the boresight on the geocentric nadir -r_N/|r|, same
// secondary constraint.
// Off-nadir angle of a target: the angle between the line of sight and the
// geocentric nadir, frame-independent (computed in ITRF).
//
// Not thread-safe (the Q cache); one PointingGeometry per planning call.

#include <Eigen/Core>

#include <map>

#include "core/attitude/quaternion.h"
#include "core/flyby/ephemeris.h"
#include "core/time/earth_orientation.h"
#include "core/time/instant.h"

namespace ogns::imaging {

enum class SecondaryReference { kSun, kVelocity };
const char* secondaryReferenceName(SecondaryReference r);  // "sun" | "velocity"

struct PointingConfig {
  Eigen::Vector3d boresight_B = Eigen::Vector3d::UnitZ();  // camera boresight, body axes (unit)
  Eigen::Vector3d secondary_B = Eigen::Vector3d::UnitX();  // axis steered toward the secondary reference (unit, not parallel to the boresight)
  SecondaryReference secondary = SecondaryReference::kVelocity;
};

// Throws Error(kInvalidArgument) naming "boresight" / "secondary_axis" for
// zero, non-finite or parallel (within 1 deg) axes.
void validatePointing(const PointingConfig& c);

// Satellite geometry at one instant.
struct SatelliteGeometry {
  Instant t;
  Eigen::Vector3d r_itrf_m, v_itrf_mps;
  Eigen::Matrix3d itrf_to_gcrs;  // r_N = itrf_to_gcrs r_ITRF
  Eigen::Vector3d r_gcrs_m, v_gcrs_mps;
};

class PointingGeometry {
 public:
  PointingGeometry(const ItrfEphemeris& eph, const EarthOrientation& eop, const PointingConfig& config);

  const PointingConfig& config() const { return config_; }
  const ItrfEphemeris& ephemeris() const { return eph_; }

  SatelliteGeometry at(const Instant& t) const;
  // Unit line of sight satellite -> site, GCRS.
  Eigen::Vector3d lineOfSight(const SatelliteGeometry& g, const Eigen::Vector3d& site_itrf_m) const;
  // q_BN with the boresight on the GCRS direction p_N (see the header comment).
  attitude::Quaternion pointAlong(const SatelliteGeometry& g, const Eigen::Vector3d& p_N) const;
  attitude::Quaternion targetAttitude(const Instant& t, const Eigen::Vector3d& site_itrf_m) const;
  attitude::Quaternion restAttitude(const Instant& t) const;
  // Off-nadir angle of the site from the satellite [rad], ITRF only.
  double offNadir(const Instant& t, const Eigen::Vector3d& site_itrf_m) const;

 private:
  const Eigen::Matrix3d& celestialToIntermediate(const Instant& t) const;

  const ItrfEphemeris& eph_;
  EarthOrientation eop_;
  PointingConfig config_;
  Instant node_origin_;
  mutable std::map<long long, Eigen::Matrix3d> q_nodes_;
};

}  // namespace ogns::imaging
