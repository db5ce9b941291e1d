// MissionSimulator (core/sim/mission_simulator.h): the scenario checks name
// their field, each orbit source starts the truth where it says, the
// receiver clock look-up follows the samples, and the navigation header.

#include "core/sim/mission_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/frames/teme.h"
#include "core/orbit/orbit_constants.h"
#include "core/sgp4/sgp4.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string fieldOf(const MissionScenario& sc) {
  try {
    MissionSimulator sim(sc);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    return e.context().field;
  }
  return "";
}

TEST(MissionSimulator, ScenarioErrorsNameTheirField) {
  MissionScenario sc;
  EXPECT_EQ(fieldOf(sc), "");
  sc.hours = 0.0;
  EXPECT_EQ(fieldOf(sc), "hours");
  sc = {};
  sc.hours = 24.0 * 40.0;
  EXPECT_EQ(fieldOf(sc), "hours");
  sc = {};
  sc.receiver.interval_s = 0.0;
  EXPECT_EQ(fieldOf(sc), "interval");
  sc = {};
  sc.truth.step_s = 200.0;
  EXPECT_EQ(fieldOf(sc), "truth_step");
  sc = {};
  sc.spacecraft.mass_kg = 0.0;
  EXPECT_EQ(fieldOf(sc), "spacecraft");
}

TEST(MissionSimulator, RunsOnceOnly) {
  MissionScenario sc;
  sc.hours = 0.1;
  MissionSimulator sim(sc);
  sim.run([](const ObservationEpoch&, const EpochTruth&) {});
  try {
    sim.run([](const ObservationEpoch&, const EpochTruth&) {});
    FAIL() << "second run accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConflict);
  }
}

TEST(MissionSimulator, ElementsAtTheStartAreTheInitialState) {
  MissionScenario sc;
  sc.hours = 0.2;
  sc.orbit = OrbitSource::kElements;
  sc.elements = {6878.137e3, 0.0011, 97.4 * kDeg, 120.0 * kDeg, 90.0 * kDeg, 270.0 * kDeg};
  sc.elements_epoch = sc.start;
  MissionSimulator sim(sc);
  sim.run([](const ObservationEpoch&, const EpochTruth&) {});
  const StateEci s0 = keplerToState(sc.elements, orbit::kGmEgm96);
  // The truth at tau = 0 is the integration's first state (interpolation
  // error ~1e-5 m at 10-30 s samples).
  EXPECT_LT((sim.initialState().r_m - s0.r_m).norm(), 1e-3);
  EXPECT_LT((sim.initialState().v_mps - s0.v_mps).norm(), 1e-6);
  EXPECT_NEAR(sim.initialElements().a_m, sc.elements.a_m, 1e-3);
  EXPECT_NEAR(sim.initialElements().i_rad, sc.elements.i_rad, 1e-10);
}

TEST(MissionSimulator, TleStateAtItsEpochStartsTheTruth) {
  sgp4::MeanElements tle;
  tle.catalog_number = 99999;
  tle.epoch_jd = 2460754.5;  // 2025-03-20 00:00 UTC
  tle.epoch_jd_frac = 0.25;  // 06:00 UTC
  tle.mean_motion_rev_per_day = 15.2;
  tle.eccentricity = 0.0012;
  tle.inclination_deg = 97.4;
  tle.raan_deg = 150.0;
  tle.arg_perigee_deg = 80.0;
  tle.mean_anomaly_deg = 280.0;
  tle.bstar_per_earth_radius = 2e-4;
  MissionScenario sc;
  sc.orbit = OrbitSource::kTle;
  sc.tle = tle;
  sc.start = tle.epoch() - Duration::hours(1.0);  // the epoch inside the span, away from its start
  sc.hours = 2.0;
  MissionSimulator sim(sc);
  sim.run([](const ObservationEpoch&, const EpochTruth&) {});
  const sgp4::Sgp4 sgp(tle);
  const sgp4::Sgp4Result r = sgp.propagate(0.0);
  ASSERT_EQ(r.error, 0);
  const StateItrf x = temeToItrf(r.state, tle.epoch(), EarthOrientation{});
  const StateItrf t = sim.truth().itrfAt(tle.epoch());
  EXPECT_LT((t.r_m - x.r_m).norm(), 1e-2);
  EXPECT_LT((t.v_mps - x.v_mps).norm(), 1e-5);
}

TEST(MissionSimulator, ReceiverClockLookupAndNavigationHeader) {
  MissionScenario sc;
  sc.hours = 0.5;
  MissionSimulator sim(sc);
  sim.run([](const ObservationEpoch&, const EpochTruth&) {});
  const auto& clock = sim.receiverClock();
  ASSERT_GT(clock.size(), 100u);
  // At a sample: the sample; between samples: the earlier one extrapolated with its drift.
  const ClockSample& c = clock[50];
  EXPECT_DOUBLE_EQ(sim.receiverClockAt(c.t_rx).bias_s, c.bias_s);
  const Instant mid = c.t_rx + Duration::seconds(3.0);
  EXPECT_NEAR(sim.receiverClockAt(mid).bias_s, c.bias_s + 3.0 * c.drift_sps, 1e-18);
  EXPECT_DOUBLE_EQ(sim.receiverClockAt(mid).drift_sps, c.drift_sps);
  // Millisecond steering keeps |b| <= 0.5 ms.
  for (const ClockSample& s : clock) EXPECT_LE(std::abs(s.bias_s), 0.5e-3 + 1e-12);
  const NavHeader h = sim.navHeader();
  ASSERT_TRUE(h.gps_klobuchar.has_value());
  EXPECT_EQ(h.gps_klobuchar->alpha, sc.receiver.ionosphere.klobuchar.alpha);
  ASSERT_TRUE(h.leap_seconds.has_value());
  EXPECT_EQ(h.leap_seconds->current_s, 18);  // GPS - UTC in 2025
  EXPECT_TRUE(sim.referenceConstellation());
  EXPECT_GE(sim.gpsStore().satellites().size(), 24u);
}

}  // namespace
}  // namespace ogns::sim
