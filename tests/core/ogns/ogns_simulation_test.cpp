// The OGNS switching run (core/ogns/ogns_simulation.h) with stand-in
// navigators on the real GRACE-A truth orbit of 2007-03-21: the coarse
// navigator is the truth shifted by a few seconds along track (a TLE's
// timing error), the fine navigator returns the truth plus known noise from
// the first fix on. The bookkeeping (windows, coverage, errors per flyby,
// duty cycle) must come out as constructed.

#include "core/ogns/ogns_simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"
#include "tests/core/flyby/grace_truth.h"

namespace ogns {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The truth `shift_s` seconds ahead: r(t) = truth(t + shift).
class ShiftedEphemeris final : public ItrfEphemeris {
 public:
  ShiftedEphemeris(const ItrfEphemeris& e, double shift_s) : e_(e), shift_(shift_s) {}
  StateItrf stateAt(const Instant& t) const override { return e_.stateAt(t + Duration::seconds(shift_)); }
  Instant begin() const override { return e_.begin() - Duration::seconds(shift_) + Duration::seconds(60); }
  Instant end() const override { return e_.end() - Duration::seconds(shift_) - Duration::seconds(60); }
  double minRadius() const override { return e_.minRadius(); }
  double maxRadius() const override { return e_.maxRadius(); }

 private:
  const ItrfEphemeris& e_;
  double shift_;
};

// Truth + white noise of sigma per axis from the first fix to GPS_OFF; no
// fix at all in windows starting within `blind` of the day start.
class NoisyTruthNavigator final : public FineNavigator {
 public:
  NoisyTruthNavigator(const ItrfEphemeris& truth, const Instant& start, double sigma_m)
      : truth_(truth), start_(start), sigma_(sigma_m), rng_(7) {}
  FineArc run(const Instant& gps_on, const Instant& first_fix, const Instant& gps_off, double step_s) override {
    ++calls;
    FineArc a;
    EXPECT_NEAR((first_fix - gps_on).toSeconds(), 180.0, 1e-6);  // TTFF
    if (fail_next) {
      fail_next = false;
      a.note = "no fix";
      return a;
    }
    std::normal_distribution<double> n(0.0, sigma_);
    const double k0 = std::ceil((first_fix - start_).toSeconds() / step_s - 1e-9);
    for (double k = k0;; k += 1.0) {
      const Instant t = start_ + Duration::seconds(k * step_s);
      if (gps_off < t) break;
      StateItrf s = truth_.stateAt(t);
      s.r_m += Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
      a.states.push_back({t, s, true});
    }
    a.ok = !a.states.empty();
    a.initialised = a.ok ? a.states.front().t : first_fix;
    return a;
  }
  std::string describe() const override { return "truth + noise"; }
  int calls = 0;
  bool fail_next = false;

 private:
  const ItrfEphemeris& truth_;
  Instant start_;
  double sigma_;
  std::mt19937 rng_;
};

TEST(OgnsSimulation, EveryFlybyServedWithTheFineNavigatorsAccuracy) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const auto truth = test::loadGraceTruth();
  const ShiftedEphemeris coarse(*truth, 3.0);  // coarse navigator 3 s (~22 km) ahead
  std::vector<Target> all = test::loadCities23();
  const std::vector<Target> targets(all.begin(), all.begin() + 3);  // Halifax, Rio, Mumbai
  OgnsConfig c;
  c.start = test::graceDayStart();
  c.stop = test::graceDayStop();
  NoisyTruthNavigator fine(*truth, c.start, 2.0);
  const OgnsRunResult r = runOgns(coarse, fine, *truth, targets, c, "shifted truth");
  EXPECT_EQ(static_cast<std::size_t>(fine.calls), r.schedule.windows.size());
  ASSERT_GT(r.flyby_count, 8u);
  EXPECT_EQ(r.covered_count, r.flyby_count);
  for (const FlybyResult& f : r.flybys) {
    EXPECT_TRUE(f.predicted);
    EXPECT_NEAR(f.rise_error_s, -3.0, 0.2);  // the coarse navigator runs 3 s early
    EXPECT_TRUE(f.covered);
    EXPECT_EQ(f.fine_samples, f.samples);
    // Predicted 3 s early: the fine states lead the rise by the buffer (60 s)
    // plus 3 s, less the 1 s output grid (more where windows merged).
    EXPECT_GE(f.fine_lead_s, 60.0 + 3.0 - 1.0 - 1e-6);
    EXPECT_NEAR(f.pos_rmse_m, 2.0 * std::sqrt(3.0), 1.0);
  }
  EXPECT_NEAR(r.pooled_pos_rmse_m, 2.0 * std::sqrt(3.0), 0.3);
  // Duty cycle: GPS_ON to GPS_OFF, TTFF included, over the day.
  double on = 0.0;
  for (const ReceiverWindow& w : r.schedule.windows) on += (w.gps_off - w.gps_on).toSeconds();
  EXPECT_NEAR(r.schedule.on_seconds, on, 1e-6);
  ASSERT_EQ(r.targets.size(), 3u);
  EXPECT_NEAR(r.targets[0].duty_cycle, on / 86400.0, 1e-12);
  EXPECT_NEAR(r.targets[0].on_min + r.targets[0].off_min, 1440.0, 1e-9);
}

TEST(OgnsSimulation, AWindowWithoutAFixLeavesItsFlybyMissedOnTheCoarseNavigator) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const auto truth = test::loadGraceTruth();
  const ShiftedEphemeris coarse(*truth, 2.0);
  std::vector<Target> all = test::loadCities23(30.0 * kDeg);
  const std::vector<Target> targets = {all[0]};  // Halifax at 30 deg
  OgnsConfig c;
  c.start = test::graceDayStart();
  c.stop = test::graceDayStop();
  NoisyTruthNavigator fine(*truth, c.start, 1.0);
  fine.fail_next = true;  // the first window gets no fix
  const OgnsRunResult r = runOgns(coarse, fine, *truth, targets, c, "shifted truth");
  ASSERT_GE(r.flyby_count, 1u);
  EXPECT_FALSE(r.flybys.front().covered);
  EXPECT_EQ(r.flybys.front().fine_samples, 0);
  // On the coarse navigator (2 s ahead at ~7 km/s): kilometres of error.
  EXPECT_GT(r.flybys.front().pos_rmse_m, 5000.0);
  EXPECT_EQ(r.targets[0].missed, 1u);
  EXPECT_EQ(r.covered_count + 1, r.flyby_count);
}

TEST(OgnsSimulation, ThesisPredictorDrivesTheScheduleToo) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const auto truth = test::loadGraceTruth();
  const ShiftedEphemeris coarse(*truth, 0.5);
  std::vector<Target> all = test::loadCities23();
  const std::vector<Target> targets = {all[0]};
  OgnsConfig c;
  c.start = test::graceDayStart();
  c.stop = test::graceDayStop();
  c.predictor = FlybyPredictorKind::kThesisSpherical;
  c.coarse_period_s = 5640.0;  // about GRACE's period: removes part of the start-up blind spot
  NoisyTruthNavigator fine(*truth, c.start, 1.0);
  const OgnsRunResult r = runOgns(coarse, fine, *truth, targets, c, "shifted truth");
  EXPECT_GT(r.covered_count, 0u);
  EXPECT_LE(r.covered_count, r.flyby_count);
  EXPECT_THROW(runOgns(coarse, fine, *truth, targets, OgnsConfig{}, "x"), Error);
}

}  // namespace
}  // namespace ogns
