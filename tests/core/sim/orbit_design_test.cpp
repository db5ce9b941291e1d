// Mission orbit design: elements <-> state, Sun-synchronous inclination,
// frozen eccentricity, LTAN, and the 2U CubeSat's numbers.

#include "core/sim/orbit_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/orbit/orbit_constants.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(OrbitDesign, KeplerRoundTrip) {
  const KeplerElements k{7000e3, 0.01, 51.6 * kDeg, 123.0 * kDeg, 45.0 * kDeg, 300.0 * kDeg};
  const StateEci s = keplerToState(k, orbit::kGmEgm96);
  // Vis-viva.
  EXPECT_NEAR(s.v_mps.squaredNorm(), orbit::kGmEgm96 * (2.0 / s.r_m.norm() - 1.0 / k.a_m), 1e-6);
  const KeplerElements b = stateToKepler(s, orbit::kGmEgm96);
  EXPECT_NEAR(b.a_m, k.a_m, 1e-6);
  EXPECT_NEAR(b.e, k.e, 1e-12);
  EXPECT_NEAR(b.i_rad, k.i_rad, 1e-12);
  EXPECT_NEAR(b.raan_rad, k.raan_rad, 1e-12);
  EXPECT_NEAR(b.argp_rad, k.argp_rad, 1e-10);
  EXPECT_NEAR(b.mean_anomaly_rad, k.mean_anomaly_rad, 1e-10);
  EXPECT_THROW(keplerToState({-1.0, 0.0, 0, 0, 0, 0}, orbit::kGmEgm96), Error);
  EXPECT_THROW(keplerToState({7e6, 1.0, 0, 0, 0, 0}, orbit::kGmEgm96), Error);
}

// Reference: the Sun-synchronous inclinations of circular orbits quoted in
// mission-design texts (Wertz & Larson, Space Mission Analysis and Design,
// 3rd ed. 1999, ch. 6; Vallado 2013 ch. 11): 500 km -> 97.4 deg, 800 km ->
// 98.6 deg, 1000 km -> 99.5 deg. Tolerance 0.05 deg: the texts round to
// 0.1 deg and use slightly different J2 and R.
TEST(OrbitDesignRef, SunSynchronousInclinations) {
  EXPECT_NEAR(sunSynchronousInclination(6378137.0 + 500e3, 0.0) / kDeg, 97.4, 0.05);
  EXPECT_NEAR(sunSynchronousInclination(6378137.0 + 800e3, 0.0) / kDeg, 98.6, 0.05);
  EXPECT_NEAR(sunSynchronousInclination(6378137.0 + 1000e3, 0.0) / kDeg, 99.5, 0.05);
  EXPECT_THROW(sunSynchronousInclination(15000e3, 0.0), Error);
}

TEST(OrbitDesign, SunSynchronousDesignAndLtan) {
  const Instant t = Instant::fromCalendar({2025, 3, 20, 0, 0, 0.0}, TimeScale::kGps);
  SunSynchronousOrbit d;
  const KeplerElements k = sunSynchronousElements(d, t);
  EXPECT_NEAR(k.a_m, 6878137.0, 1e-6);
  EXPECT_NEAR(k.i_rad / kDeg, 97.40, 0.02);
  EXPECT_NEAR(k.e, 0.00108, 0.00002);  // -J3/(2 J2) (R/a) sin i
  EXPECT_NEAR(k.argp_rad / kDeg, 90.0, 1e-12);
  // RAAN - mean Sun RA = (LTAN - 12 h) * 15 deg/h = -22.5 deg.
  double diff = (k.raan_rad - meanSunRightAscensionCio(t)) / kDeg;
  diff = std::remainder(diff, 360.0);
  EXPECT_NEAR(diff, -22.5, 1e-9);
  // At the March equinox the mean Sun's RA is near 0 (the equation of time
  // is ~ -7.5 min = ~ -1.9 deg then; the CIO/equinox offset ~ -0.35 deg).
  EXPECT_NEAR(std::remainder(meanSunRightAscensionCio(t) / kDeg, 360.0), 0.0, 3.0);
  // At the start the satellite is at the ascending node (argument of latitude 0).
  const StateEci s = keplerToState(k, orbit::kGmEgm96);
  EXPECT_NEAR(s.r_m.z(), 0.0, 1e-6);
  EXPECT_GT(s.v_mps.z(), 0.0);
  d.altitude_m = 50e3;
  EXPECT_THROW(sunSynchronousElements(d, t), Error);
}

TEST(OrbitDesign, CubeSat2UBallisticCoefficient) {
  const SpacecraftModel s = cubeSat2U();
  EXPECT_NEAR(s.drag_area_m2, 0.0277, 1e-4);
  EXPECT_NEAR(s.dragB(), 2.2 * 0.0277 / 2.66, 1e-4);  // 0.0229 m^2/kg
  EXPECT_FALSE(s.source.empty());
}

}  // namespace
}  // namespace ogns::sim
