#pragma once
// Fills ReferenceVectors (reference_vectors.h) from a GCRS position and the
// environment models: IGRF-14 at the ITRF position rotated to GCRS
// (gcrs.h), the satellite->Sun direction (sun_direction.h) and the conical
// sunlit fraction (earth_shadow.h).
//
// referenceVectors: one instant, every model evaluated exactly (~60 us: the
//   IAU 2006/2000A matrix ~33 us and eraEpv00 ~25 us dominate; IGRF ~1 us).
// referenceVectorsAlong: many instants of one arc (a day of 1 Hz telemetry):
//   Q (celestial-to-intermediate) and the geocentric Sun are evaluated at
//   knots every kEnvironmentKnotSeconds; each sample uses Q of its nearest
//   knot (< 5e-9 rad, gcrs.h) and the Sun interpolated linearly between its
//   two knots (the Sun turns 0.04 deg/h: chord error (w dt)^2/8 ~ 2e-9 rad;
//   its distance changes < 2e-6 relative per 10 min); ERA, polar motion,
//   IGRF and the shadow are exact per sample. Agreement with the exact path
//   is tested to 2e-8 rad.
//
// EOP: one EarthOrientation for the whole call (UT1-UTC drifts by ~1 ms/day:
//   7e-8 rad of Earth rotation).

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/attitude/igrf.h"
#include "core/attitude/reference_vectors.h"
#include "core/time/earth_orientation.h"
#include "core/time/instant.h"

namespace ogns::attitude {

inline constexpr double kEnvironmentKnotSeconds = 600.0;

// The held-Q path's knots: Q (GCRS -> CIRS, gcrs.h celestialToIntermediateMatrix)
// and the geocentric Sun (GCRS, sunPositionGcrsPrecise) at origin + k *
// kEnvironmentKnotSeconds, each evaluated once on first use. For t: Q of the
// nearest knot, the Sun interpolated linearly between the two knots around t.
// Used by referenceVectorsAlong and the attitude job (attitude_job.h).
class EnvironmentKnots {
 public:
  explicit EnvironmentKnots(const Instant& origin) : origin_(origin) {}
  struct At {
    Eigen::Matrix3d q_cirs_gcrs;  // Q of the nearest knot
    Eigen::Vector3d sun_N;        // geocentric Sun position, GCRS [m]
  };
  At at(const Instant& t);

 private:
  struct Knot {
    Eigen::Matrix3d q;
    Eigen::Vector3d sun;
  };
  const Knot& knot(long k);
  Instant origin_;
  std::vector<std::pair<long, Knot>> knots_;  // few (one per 10 min), searched from the back
};

// r_N, v_N: satellite position [m] and velocity [m/s] in GCRS at t.
ReferenceVectors referenceVectors(const Instant& t, const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N,
                                  const IgrfModel& igrf, const EarthOrientation& eop);

// The same for many samples (any order; sizes must match, else
// Error(kInvalidArgument)).
std::vector<ReferenceVectors> referenceVectorsAlong(const std::vector<Instant>& t,
                                                    const std::vector<Eigen::Vector3d>& r_N,
                                                    const std::vector<Eigen::Vector3d>& v_N, const IgrfModel& igrf,
                                                    const EarthOrientation& eop);

}  // namespace ogns::attitude
