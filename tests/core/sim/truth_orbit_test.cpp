// The simulated truth orbit: integration with the full force model, the
// quintic Hermite interpolation between samples, and the Sun-synchronous
// node drift the design promises.

#include "core/sim/truth_orbit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/orbit/orbit_constants.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Fixture {
  Instant t0 = Instant::fromCalendar({2025, 3, 20, 0, 0, 0.0}, TimeScale::kGps);
  orbit::ArcFrame frame{t0, EarthOrientation{}};
  orbit::ForceModel model{truthForceModel(cubeSat2U()), frame};
  StateEci s0 = keplerToState(sunSynchronousElements({}, t0), orbit::kGmEgm96);
};

TEST(TruthOrbit, InterpolationMatchesDirectIntegration) {
  Fixture f;
  TruthOrbitOptions opt;
  opt.step_s = 30.0;
  const TruthOrbit t = integrateTruthOrbit(f.model, f.s0, 0.0, 0.0, 3 * 3600.0, opt);
  ASSERT_EQ(t.samples().size(), 361u);
  // At samples: the samples themselves.
  const StateEci at = t.eciAt(900.0);
  EXPECT_EQ(at.r_m, t.samples()[30].s.r_m);
  // Between samples: against integrating straight to that time.
  double worst_r = 0.0, worst_v = 0.0;
  for (double tau : {15.0, 1234.5, 5000.1, 10799.0}) {
    orbit::Vector6d y;
    y << f.s0.r_m, f.s0.v_mps;
    y = orbit::propagateDp87(f.model, 0.0, y, tau, opt.dp87);
    const StateEci s = t.eciAt(tau);
    worst_r = std::max(worst_r, (s.r_m - y.head<3>()).norm());
    worst_v = std::max(worst_v, (s.v_mps - y.tail<3>()).norm());
  }
  EXPECT_LT(worst_r, 1e-3);   // quintic Hermite at 30 s: ~1e-6 m, integrator differences dominate
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_THROW(t.eciAt(-1.0), Error);
  EXPECT_THROW(t.eciAt(3 * 3600.0 + 1.0), Error);
  // ITRF view and the ephemeris interface.
  const StateItrf i = t.stateAt(f.t0 + Duration::seconds(100.0));
  EXPECT_NEAR(i.r_m.norm(), t.eciAt(100.0).r_m.norm(), 1e-6);
  EXPECT_LT(t.minRadius(), 6378137.0 + 500e3);
  EXPECT_GT(t.maxRadius(), 6378137.0 + 500e3);
}

TEST(TruthOrbit, SunSynchronousNodeFollowsTheSun) {
  Fixture f;
  TruthOrbitOptions opt;
  opt.step_s = 60.0;
  const double day = 86400.0;
  const TruthOrbit t = integrateTruthOrbit(f.model, f.s0, 0.0, 0.0, day, opt);
  // Compare the node at the ascending-node crossing nearest the end with the
  // start (both at argument of latitude ~0, so short-period terms cancel).
  double best = 1e9, raan_end = 0.0, tau_end = 0.0;
  for (const TruthSample& s : t.samples()) {
    if (s.tau_s < day - 6000.0) continue;
    const KeplerElements k = stateToKepler(s.s, orbit::kGmEgm96);
    const double u = std::remainder(k.argp_rad + k.mean_anomaly_rad, 2 * std::numbers::pi);
    if (std::abs(u) < best) {
      best = std::abs(u);
      raan_end = k.raan_rad;
      tau_end = s.tau_s;
    }
  }
  const double raan0 = stateToKepler(f.s0, orbit::kGmEgm96).raan_rad;
  const double rate_deg_day = std::remainder(raan_end - raan0, 2 * std::numbers::pi) / kDeg / (tau_end / day);
  EXPECT_NEAR(rate_deg_day, 0.9856, 0.02);  // 360 deg / 365.2422 days
  // Drag at 500 km for a 2U CubeSat: the orbit decays, by metres to tens of
  // metres per day (B = 0.0229 m^2/kg, Vallado density ~7e-13 kg/m^3).
  EXPECT_GT(t.stats().steps, 1000);
}

TEST(TruthOrbit, ReentryIsAnError) {
  Fixture f;
  const StateEci low = keplerToState({6378137.0 + 90e3, 0.0, 97 * kDeg, 0, 0, 0}, orbit::kGmEgm96);
  EXPECT_THROW(integrateTruthOrbit(f.model, low, 0.0, 0.0, 600.0), Error);
  EXPECT_THROW(integrateTruthOrbit(f.model, f.s0, 0.0, 10.0, 5.0), Error);
}

}  // namespace
}  // namespace ogns::sim
