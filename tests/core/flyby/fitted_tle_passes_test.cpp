// The GRACE-A day has no NORAD TLE: ogns fits one (core/orbit/tle_fit.h)
// and predicts flybys from it with SGP4. Here the fit uses the truth
// positions of 00:00-03:00 GPS (60 s); the product figures (bench/RESULTS.md)
// use the SPS fixes of the same hours. Reference: the exact predictor on the
// truth orbit (tests/core/flyby/truth_passes_test.cpp).
// Measured (this fit): 172 m RMS over the fit span; over the day every pass
// of the 23 targets is found at 0 and 30 deg, rise/set within 1.7 s, the
// error growing with the distance from the fit span (along-track drift of the
// 3 h mean motion, ~11 km by 24 h). Bounds asserted with margin: 250 m, 3 s.

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "core/flyby/exact_predictor.h"
#include "core/flyby/pass_comparison.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/orbit/tle_fit.h"
#include "tests/core/flyby/grace_truth.h"

namespace ogns {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(FittedTlePassesRef, TleFittedToThreeHoursOfTruthPredictsEveryPassOfTheDay) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const auto truth = test::loadGraceTruth();
  const Instant t0 = test::graceDayStart(), t1 = test::graceDayStop();
  std::vector<orbit::TleFitSample> smp;
  for (int s = 0; s <= 3 * 3600; s += 60) {
    const Instant t = t0 + Duration::seconds(s);
    smp.push_back({t, truth->stateAt(t).r_m, std::nullopt});
  }
  orbit::TleFitOptions o;
  o.fit_bstar = false;  // 3 h do not determine drag (the CLI's auto policy)
  o.identity.catalog_number = 27391;
  const orbit::TleFitResult fit = orbit::fitTle(smp, o);
  ASSERT_TRUE(fit.converged);
  EXPECT_LT(fit.residuals.rms_position_m, 250.0);
  const Sgp4Ephemeris eph(fit.elements, t0, t1);
  for (double mask_deg : {0.0, 30.0}) {
    const std::vector<Target> targets = test::loadCities23(mask_deg * kDeg);
    const PassComparison c =
        comparePasses(findPassesExact(*truth, targets, t0, t1), findPassesExact(eph, targets, t0, t1));
    std::printf(
        "[ fitted TLE ] mask %2.0f deg: %zu of %zu passes, %zu false; |rise err| median %.2f p95 %.2f max %.2f s; "
        "|set err| median %.2f p95 %.2f max %.2f s\n",
        mask_deg, c.detected, c.reference_count, c.false_alarms, c.rise.median_abs_s, c.rise.p95_abs_s,
        c.rise.max_abs_s, c.set.median_abs_s, c.set.p95_abs_s, c.set.max_abs_s);
    EXPECT_EQ(c.detected, c.reference_count);
    EXPECT_EQ(c.false_alarms, 0u);
    EXPECT_LT(c.both.max_abs_s, 3.0);
  }
}

}  // namespace
}  // namespace ogns
