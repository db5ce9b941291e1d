// The imaging planner (core/imaging/imaging_planner.h) on SGP4 (GRACE-FO,
// 2020-12-01 TLE) over the 23 cities of tests/data/targets/cities23.csv.
// What a plan must satisfy: every slew within its eigenaxis limits and fitted
// between the previous image and the image start (settle included); every
// imageable flyby's boresight on the target to rounding at the profile
// level; off-nadir windows bounded by the limit; a contiguous timeline.

#include "core/imaging/imaging_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/attitude/sun_direction.h"
#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/frames/geodetic.h"
#include "tests/core/flyby/grace_truth.h"
#include "tests/core/imaging/plan_checks.h"

namespace ogns::imaging {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sgp4::MeanElements graceFo() {
  // 1 43476U 18047A   20335.81807184  .00000770  00000-0  30295-4 0  9991
  // 2 43476  88.9826 115.2737 0017012 357.1452   2.9695 15.24120600140558
  sgp4::MeanElements e;
  e.catalog_number = 43476;
  e.setTleEpoch(20, 335, 0.81807184);
  e.mean_motion_rev_per_day = 15.24120600;
  e.eccentricity = 0.0017012;
  e.inclination_deg = 88.9826;
  e.raan_deg = 115.2737;
  e.arg_perigee_deg = 357.1452;
  e.mean_anomaly_deg = 2.9695;
  e.bstar_per_earth_radius = 0.30295e-4;
  return e;
}

ImagingConfig cubesat() {
  ImagingConfig c;
  // A 6U-class platform with the seed-000 wheel (Sec. 5.2.7).
  c.agility.inertia_kgm2 = Eigen::Vector3d(0.08, 0.10, 0.05).asDiagonal();
  c.agility.wheel_momentum_nms = 1.906e-3 * 10;
  c.agility.wheel_torque_nm = 1.157e-3;
  c.max_off_nadir_rad = 45 * kDeg;
  c.image_duration_s = 60.0;
  c.min_image_s = 10.0;
  c.settle_s = 5.0;
  return c;
}

struct Fixture {
  Instant t0 = Instant::fromUtc(2020, 12, 2);
  Instant t1 = t0 + Duration::days(1);
  Sgp4Ephemeris eph{graceFo(), t0 - Duration::hours(1), t1 + Duration::hours(1)};
  std::vector<Target> targets = test::loadCities23(30 * kDeg);
  std::vector<Pass> passes = findPassesExact(eph, targets, t0, t1);
};

TEST(ImagingPlanner, GraceFoDayOverCities23) {
  Fixture fx;
  ASSERT_GT(fx.passes.size(), 10u);
  const ImagingConfig c = cubesat();
  const PointingGeometry geo(fx.eph, EarthOrientation{}, c.pointing);
  const ImagingPlan plan = planImaging(geo, fx.passes, fx.targets, fx.t0, fx.t1, c);
  EXPECT_EQ(plan.flybys.size(), fx.passes.size());
  EXPECT_GT(plan.imageable, 5u);
  test::checkImagingPlan(geo, plan, fx.passes, fx.targets);
  std::size_t off_nadir = 0;
  for (const auto& f : plan.flybys) off_nadir += f.status == ImagingStatus::kOffNadirTooLarge;
  std::printf("GRACE-FO day, cities23 at 30 deg: %zu flybys, %zu imageable, %zu off-nadir > 45 deg, %.0f s imaged\n",
              plan.flybys.size(), plan.imageable, off_nadir, plan.image_seconds);
}

TEST(ImagingPlanner, SecondaryTowardTheSunAndSampledProfile) {
  Fixture fx;
  ImagingConfig c = cubesat();
  c.pointing.secondary = SecondaryReference::kSun;
  c.pointing.boresight_B = Eigen::Vector3d(0, 0, -1);
  c.pointing.secondary_B = Eigen::Vector3d(0, 1, 0);
  const PointingGeometry geo(fx.eph, EarthOrientation{}, c.pointing);
  const Instant t1 = fx.t0 + Duration::hours(6);
  const ImagingPlan plan = planImaging(geo, fx.passes, fx.targets, fx.t0, t1, c);
  test::checkImagingPlan(geo, plan, fx.passes, fx.targets);
  const auto samples = sampleAttitude(geo, plan, fx.targets, 10.0);
  ASSERT_GT(samples.size(), 2160u);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    ASSERT_LT(samples[k - 1].t, samples[k].t);
    EXPECT_NEAR(samples[k].q_BN.norm(), 1.0, 1e-12);
  }
  // at rest the boresight is on nadir and the secondary as close to the Sun as it can be
  const AttitudeSample a = samples.front();
  ASSERT_EQ(a.kind, SegmentKind::kRest);
  const SatelliteGeometry g = geo.at(a.t);
  EXPECT_LT(((a.q_BN.conjugate() * c.pointing.boresight_B) + g.r_gcrs_m.normalized()).norm(), 1e-12);
  const Eigen::Vector3d sun = attitude::sunDirectionFromSatellite(a.t, g.r_gcrs_m);
  const Eigen::Vector3d nadir = -g.r_gcrs_m.normalized();
  const Eigen::Vector3d sun_perp = (sun - sun.dot(nadir) * nadir).normalized();
  EXPECT_LT(((a.q_BN.conjugate() * c.pointing.secondary_B) - sun_perp).norm(), 1e-9);
}

TEST(ImagingPlanner, NearbyTargetsOverlapAndASlowPlatformCannotSlew) {
  Fixture fx;
  // The first imageable city and a point 5 km east of it: the second
  // flyby is the same pass.
  const PointingGeometry geo0(fx.eph, EarthOrientation{}, cubesat().pointing);
  const ImagingPlan all = planImaging(geo0, fx.passes, fx.targets, fx.t0, fx.t1, cubesat());
  std::size_t city = 0;
  for (const auto& f : all.flybys) {
    if (f.status == ImagingStatus::kImageable) {
      city = f.target;
      break;
    }
  }
  std::vector<Target> two = {fx.targets[city], fx.targets[city]};
  two[1].name = fx.targets[city].name + " east";
  two[1].site.lon_rad += 5000.0 / (6378137.0 * std::cos(two[0].site.lat_rad));
  const auto passes = findPassesExact(fx.eph, two, fx.t0, fx.t1);
  ImagingConfig c = cubesat();
  c.image_duration_s = 0.0;  // whole windows
  const PointingGeometry geo(fx.eph, EarthOrientation{}, c.pointing);
  const ImagingPlan plan = planImaging(geo, passes, two, fx.t0, fx.t1, c);
  test::checkImagingPlan(geo, plan, passes, two);
  std::size_t overlaps = 0;
  for (const auto& f : plan.flybys) {
    if (f.status == ImagingStatus::kOverlapsTarget) {
      ++overlaps;
      ASSERT_TRUE(f.conflicting_flyby.has_value());
      EXPECT_NE(f.reason.find(fx.targets[city].name), std::string::npos) << f.reason;
    }
  }
  EXPECT_GT(overlaps, 0u);

  // A wheel 100x weaker: slews of tens of degrees take minutes.
  ImagingConfig slow = cubesat();
  slow.agility.wheel_torque_nm /= 1000.0;
  slow.agility.wheel_momentum_nms /= 100.0;
  const ImagingPlan p2 = planImaging(geo, fx.passes, fx.targets, fx.t0, fx.t1, slow);
  test::checkImagingPlan(geo, p2, fx.passes, fx.targets);
  std::size_t too_long = 0;
  for (const auto& f : p2.flybys) {
    if (f.status == ImagingStatus::kSlewTooLong) {
      ++too_long;
      ASSERT_TRUE(f.slew.has_value());
      EXPECT_GT(f.slew->slew.duration(), 60.0);
    }
  }
  EXPECT_GT(too_long, 0u);
}

TEST(ImagingPlanner, ProfileSamplesUpToTheEndOfTheEphemeris) {
  const Instant t0 = Instant::fromUtc(2020, 12, 2), t1 = t0 + Duration::hours(3);
  const Sgp4Ephemeris eph(graceFo(), t0, t1);  // the plan spans the whole ephemeris
  const std::vector<Target> targets = test::loadCities23(30 * kDeg);
  const auto passes = findPassesExact(eph, targets, t0, t1);
  const PointingGeometry geo(eph, EarthOrientation{}, cubesat().pointing);
  const ImagingPlan plan = planImaging(geo, passes, targets, t0, t1, cubesat());
  std::vector<AttitudeSample> s;
  ASSERT_NO_THROW(s = sampleAttitude(geo, plan, targets, 60.0));
  EXPECT_NEAR((s.back().t - t1).toSeconds(), 0.0, 1e-9);
  EXPECT_LT(s.back().omega_BN_B.norm(), 0.1);  // rest: about the orbit rate
}

TEST(ImagingPlanner, BadConfigurationsNameTheField) {
  Fixture fx;
  auto field = [&](ImagingConfig c) {
    try {
      const PointingGeometry geo(fx.eph, EarthOrientation{}, c.pointing);
      planImaging(geo, fx.passes, fx.targets, fx.t0, fx.t1, c);
    } catch (const Error& e) {
      return e.context().field;
    }
    return std::string("none");
  };
  ImagingConfig c = cubesat();
  c.max_off_nadir_rad = -0.1;
  EXPECT_EQ(field(c), "max_off_nadir_deg");
  c = cubesat();
  c.pointing.secondary_B = c.pointing.boresight_B;
  EXPECT_EQ(field(c), "secondary_axis");
  c = cubesat();
  c.agility.inertia_kgm2(0, 0) = 0.0;
  EXPECT_EQ(field(c), "inertia_kgm2");
  c = cubesat();
  c.settle_s = -1;
  EXPECT_EQ(field(c), "settle_s");
}

}  // namespace
}  // namespace ogns::imaging
