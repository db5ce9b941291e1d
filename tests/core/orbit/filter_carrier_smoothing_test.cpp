// Carrier smoothing (core/orbit/filter_carrier_smoothing.h) on synthetic
// code and phase: noise reduction, arc restarts on every slip cause, sigma.

#include "core/orbit/filter_carrier_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"

namespace ogns::orbit {
namespace {

const Instant kT0 = Instant::fromGpsWeekTow(1419, 259200.0);
const SatelliteId kSat{GnssSystem::kGps, 7};

// Range rho(t) = 2.2e7 + 500 t [m]; code = rho + noise; phase = rho + N.
MeasurementEpoch epochAt(double t, double noise, double ambiguity, double gf = std::nan("")) {
  MeasurementEpoch e;
  e.t = kT0 + Duration::seconds(t);
  PseudorangeObservation o;
  o.sat = kSat;
  const double rho = 2.2e7 + 500.0 * t;
  o.pseudorange_m = rho + noise;
  o.phase_m = rho + ambiguity;
  o.geometry_free_phase_m = gf;
  e.pseudoranges.push_back(o);
  return e;
}

TEST(CarrierSmoothing, AveragesTheCodeNoiseOverTheWindow) {
  CarrierSmoothingConfig c;
  c.window_s = 300.0;
  c.sigma_raw_m = 2.0;
  c.sigma_floor_m = 0.3;
  CarrierSmoother cs(c, 10.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 2.0);
  double sum_raw = 0.0, sum_smoothed = 0.0;
  int k = 0;
  for (int i = 0; i < 200; ++i) {
    const double t = 10.0 * i;
    const double noise = n(rng);
    MeasurementEpoch e = epochAt(t, noise, 1234.5);
    cs.apply(e);
    const double err = e.pseudoranges[0].pseudorange_m - (2.2e7 + 500.0 * t);
    if (i >= 60) {
      sum_raw += noise * noise;
      sum_smoothed += err * err;
      ++k;
      // sigma = 2 / sqrt(30) = 0.365 (30 epochs in the window), above the floor
      EXPECT_NEAR(e.pseudoranges[0].sigma_m, 2.0 / std::sqrt(30.0), 1e-12);
    }
  }
  const double rms_raw = std::sqrt(sum_raw / k), rms_s = std::sqrt(sum_smoothed / k);
  EXPECT_LT(rms_s, rms_raw / 3.5) << rms_s << " vs " << rms_raw;
  EXPECT_EQ(cs.stats().arcs_started, 1);
  EXPECT_EQ(cs.stats().raw, 1);
}

TEST(CarrierSmoothing, EverySlipRestartsTheArc) {
  CarrierSmoother cs(CarrierSmoothingConfig{}, 10.0);
  double t = 0.0;
  auto feed = [&](double ambiguity, bool lli = false, double gf = std::nan("")) {
    MeasurementEpoch e = epochAt(t, 0.0, ambiguity, gf);
    e.pseudoranges[0].phase_slip = lli;
    cs.apply(e);
    t += 10.0;
    return e.pseudoranges[0];
  };
  feed(0.0);
  feed(0.0);
  EXPECT_EQ(cs.stats().smoothed, 1);
  feed(0.0, true);  // loss-of-lock flag
  EXPECT_EQ(cs.stats().slips_lli, 1);
  feed(0.0);
  feed(40.0);  // phase jumped by 40 m: code minus phase off its mean
  EXPECT_EQ(cs.stats().slips_code, 1);
  t += 60.0;  // a 70 s gap
  feed(40.0);
  EXPECT_EQ(cs.stats().gaps, 1);
  feed(40.0, false, 1.0);
  feed(40.0, false, 1.5);  // geometry-free phase jumped by 0.5 m
  EXPECT_EQ(cs.stats().slips_gf, 1);
  cs.reset();  // receiver off
  const PseudorangeObservation after = feed(40.0, false, 1.5);
  EXPECT_EQ(after.sigma_m, 0.0);  // first epoch of an arc: raw, default sigma
  EXPECT_EQ(cs.stats().arcs_started, 6);
}

TEST(CarrierSmoothing, ObservationsWithoutPhasePassUnchanged) {
  CarrierSmoother cs(CarrierSmoothingConfig{}, 10.0);
  MeasurementEpoch e = epochAt(0.0, 3.0, 0.0);
  e.pseudoranges[0].phase_m = std::nan("");
  const double before = e.pseudoranges[0].pseudorange_m;
  cs.apply(e);
  EXPECT_EQ(e.pseudoranges[0].pseudorange_m, before);
  EXPECT_EQ(cs.stats().raw, 1);
  EXPECT_THROW(CarrierSmoother(CarrierSmoothingConfig{0.0}, 10.0), Error);
}

}  // namespace
}  // namespace ogns::orbit
