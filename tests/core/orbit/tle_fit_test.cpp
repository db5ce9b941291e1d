// TLE fitting (core/orbit/tle_fit.h).
//
// Closed-loop references: samples made by SGP4 itself from a known element
// set must give that element set back (position RMS below 1 mm, B* to 1 %),
// from no a priori elements, for a near-polar LEO (GRACE-FO 1), a
// near-circular near-equatorial orbit (the equinoctial unknowns' reason) and
// with noise and gross outliers (rejected and counted).

#include "core/orbit/tle_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "core/frames/teme.h"
#include "core/sgp4/sgp4.h"

namespace ogns::orbit {
namespace {

sgp4::MeanElements graceFo() {
  // GRACE-FO 1, 2020-12-01 (Debian rtklib TLE_20201201txt.txt).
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

std::vector<TleFitSample> samplesFrom(const sgp4::MeanElements& el, const Instant& t0, double hours, double step_s,
                                      bool velocity, double noise_m = 0.0, unsigned seed = 1) {
  const sgp4::Sgp4 sat(el);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_m);
  std::vector<TleFitSample> out;
  for (double s = 0; s <= hours * 3600.0 + 1e-9; s += step_s) {
    const Instant t = t0 + Duration::seconds(s);
    const StateItrf x = temeToItrf(sat.propagate(t).state, t, EarthOrientation{});
    TleFitSample smp{t, x.r_m, std::nullopt};
    if (noise_m > 0) smp.r_itrf_m += Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (velocity) smp.v_itrf_mps = x.v_mps;
    out.push_back(smp);
  }
  return out;
}

double positionDifferenceRms(const sgp4::MeanElements& a, const sgp4::MeanElements& b, const Instant& t0,
                             double hours) {
  const sgp4::Sgp4 sa(a), sb(b);
  double s = 0;
  int n = 0;
  for (double m = 0; m <= hours * 60; m += 5, ++n)
    s += (sa.propagate(t0 + Duration::minutes(m)).state.r_m - sb.propagate(t0 + Duration::minutes(m)).state.r_m)
             .squaredNorm();
  return std::sqrt(s / n);
}

TEST(TleFitRef, RecoversTheElementSetThatMadeTheSamples) {
  const sgp4::MeanElements truth = graceFo();
  const Instant t0 = truth.epoch() - Duration::hours(1);
  for (bool vel : {false, true}) {
    const auto smp = samplesFrom(truth, t0, 3.0, 30.0, vel);
    TleFitOptions o;
    o.epoch = truth.epoch();
    o.identity.catalog_number = 43476;
    const TleFitResult r = fitTle(smp, o);
    EXPECT_TRUE(r.converged);
    EXPECT_LT(r.residuals.rms_position_m, 1e-3) << vel;
    EXPECT_EQ(r.rejected_count, 0u);
    EXPECT_NEAR(r.elements.mean_motion_rev_per_day, truth.mean_motion_rev_per_day, 1e-9);
    EXPECT_NEAR(r.elements.inclination_deg, truth.inclination_deg, 1e-7);
    EXPECT_NEAR(r.elements.raan_deg, truth.raan_deg, 1e-7);
    EXPECT_NEAR(r.elements.eccentricity, truth.eccentricity, 1e-8);
    EXPECT_NEAR(r.elements.bstar_per_earth_radius, truth.bstar_per_earth_radius, 0.01 * truth.bstar_per_earth_radius);
    EXPECT_EQ(r.elements.catalog_number, 43476);
    // The same trajectory a day later.
    EXPECT_LT(positionDifferenceRms(r.elements, truth, t0, 24.0), 0.5);
  }
}

TEST(TleFitRef, NearCircularNearEquatorialOrbitIsNotSingular) {
  sgp4::MeanElements el = graceFo();
  el.eccentricity = 2e-6;
  el.inclination_deg = 0.02;
  const auto smp = samplesFrom(el, el.epoch(), 2.0, 60.0, false);
  TleFitOptions o;
  o.epoch = el.epoch();
  o.fit_bstar = false;
  o.bstar_initial = el.bstar_per_earth_radius;
  const TleFitResult r = fitTle(smp, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residuals.rms_position_m, 1e-3);
  EXPECT_LT(positionDifferenceRms(r.elements, el, el.epoch(), 12.0), 0.05);
}

TEST(TleFitRef, NoiseAndOutliersAreHandledAndCounted) {
  const sgp4::MeanElements truth = graceFo();
  auto smp = samplesFrom(truth, truth.epoch() - Duration::hours(3), 3.0, 10.0, false, 5.0);
  // Gross errors like an SPS fix with a bad satellite.
  for (std::size_t i : {17u, 400u, 401u, 900u}) smp[i].r_itrf_m += Eigen::Vector3d(3000.0, -2000.0, 1500.0);
  TleFitOptions o;  // epoch: the last sample
  const TleFitResult r = fitTle(smp, o);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.rejected_count, 4u);
  EXPECT_TRUE(r.rejected[17] && r.rejected[400] && r.rejected[401] && r.rejected[900]);
  EXPECT_NEAR(r.residuals.rms_position_m, 5.0 * std::sqrt(3.0), 1.0);  // 3D of 5 m per axis
  EXPECT_LT(positionDifferenceRms(r.elements, truth, truth.epoch() - Duration::hours(3), 6.0), 10.0);
  EXPECT_GT(r.sigma_bstar, 0.0);
  EXPECT_NE(r.describe().find("4 rejected"), std::string::npos);
  // Epoch at the last sample, rounded to 1e-8 day.
  EXPECT_LT(std::abs((r.elements.epoch() - smp.back().t).toSeconds()), 0.000432 + 1e-6);
}

TEST(TleFit, RefusesTooFewOrUnsortedSamples) {
  const sgp4::MeanElements el = graceFo();
  auto smp = samplesFrom(el, el.epoch(), 0.05, 60.0, false);
  ASSERT_EQ(smp.size(), 4u);
  EXPECT_NO_THROW(fitTle(smp));
  smp.pop_back();
  EXPECT_THROW(fitTle(smp), Error);
  smp = samplesFrom(el, el.epoch(), 1.0, 60.0, false);
  std::swap(smp[3], smp[4]);
  EXPECT_THROW(fitTle(smp), Error);
}

}  // namespace
}  // namespace ogns::orbit
