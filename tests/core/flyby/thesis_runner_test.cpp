// The thesis's coarse + fine predictor (Algorithms 4.1-4.3) run along the
// real GRACE-A orbit of 2007-03-21 at 1 s, scored against the reference
// passes (the exact predictor on the same truth orbit, tests/core/flyby/
// truth_passes_test.cpp). The final figures (bench/RESULTS.md) drive it with
// the fitted-TLE SGP4 instead; this test pins the algorithm's own behaviour
// on the real orbit (J2 nodal regression, eccentricity), without navigation
// error.

#include "core/flyby/thesis_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/pass_comparison.h"
#include "tests/core/flyby/grace_truth.h"

namespace ogns {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ThesisRunnerRef, ThesisPredictorOnTheGraceTruthOrbit) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const auto truth = test::loadGraceTruth();
  const Instant t0 = test::graceDayStart(), t1 = test::graceDayStop();
  for (double mask_deg : {0.0, 30.0}) {
    const std::vector<Target> targets = test::loadCities23(mask_deg * kDeg);
    const std::vector<Pass> ref = findPassesExact(*truth, targets, t0, t1);
    for (bool spherical : {false, true}) {
      ThesisPredictorConfig cfg;
      cfg.spherical = spherical;
      ThesisRunStats st;
      auto pred = runThesisPredictor(*truth, targets, t0, t1, 1.0, cfg, &st);
      EXPECT_EQ(st.steps, 86401u);
      // Predictions made today for tomorrow's first orbit are out of the scored span.
      std::erase_if(pred, [&](const ThesisPrediction& p) { return !(p.pass.rise < t1); });
      const PassComparison c = comparePasses(ref, passesOf(pred));
      std::printf(
          "[ thesis ] mask %2.0f deg %-9s: %3zu of %3zu detected (%.1f %%), %zu false; |rise err| median %.1f p95 %.1f "
          "max %.1f s; |set err| median %.1f p95 %.1f max %.1f s\n",
          mask_deg, spherical ? "spherical" : "thesis", c.detected, c.reference_count, 100.0 * c.detectionRate(),
          c.false_alarms, c.rise.median_abs_s, c.rise.p95_abs_s, c.rise.max_abs_s, c.set.median_abs_s, c.set.p95_abs_s,
          c.set.max_abs_s);
      EXPECT_EQ(c.false_alarms, 0u);
      // After the start-up (no P_s before two crossings of a direction, the
      // first band pass with a P_s may start mid-band, plus the orbit
      // predicted ahead: 5 h here) the spherical variant predicts
      // every pass (at 0 deg: every pass above 2 deg) to within 3 s; the
      // thesis's degree-space cone misses passes at its east/west edges.
      if (spherical) {
        for (const PassMatch& m : c.matches) {
          const Pass& r = ref[m.reference];
          if (r.rise < t0 + Duration::hours(5.0) || (mask_deg == 0.0 && r.max_elevation_rad < 2.0 * kDeg)) continue;
          EXPECT_GE(m.candidate, 0) << targets[r.target].name << " " << r.rise.toIso8601(0);
          if (m.candidate >= 0) {
            const std::string what = targets[r.target].name + " " + r.rise.toIso8601(0);
            EXPECT_TRUE(!m.rise_valid || std::abs(m.rise_error_s) < 3.0) << what << " rise " << m.rise_error_s;
            EXPECT_TRUE(!m.set_valid || std::abs(m.set_error_s) < 3.0) << what << " set " << m.set_error_s;
          }
        }
      }
      if (std::getenv("OGNS_DEBUG")) {
        const std::vector<Pass> cand = passesOf(pred);
        for (const PassMatch& m : c.matches) {
          const Pass& r = ref[m.reference];
          std::printf("  %-14s %s dur %5.0f maxel %4.1f %s %7.1f %7.1f\n", targets[r.target].name.c_str(),
                      r.rise.toIso8601(0).c_str(), r.durationSeconds(), r.max_elevation_rad / kDeg,
                      m.candidate < 0 ? "MISS" : "hit ", m.rise_error_s, m.set_error_s);
        }
        std::vector<bool> used(cand.size());
        for (const PassMatch& m : c.matches)
          if (m.candidate >= 0) used[static_cast<std::size_t>(m.candidate)] = true;
        for (std::size_t j = 0; j < cand.size(); ++j)
          if (!used[j])
            std::printf("  FALSE %-14s %s .. %s (made %s)\n", targets[cand[j].target].name.c_str(),
                        cand[j].rise.toIso8601(0).c_str(), cand[j].set.toIso8601(0).c_str(),
                        pred[j].predicted_at.toIso8601(0).c_str());
      }
    }
  }
}

TEST(ThesisRunner, RefusesABadStep) {
  OGNS_REQUIRE_SHARED(test::kGraceTruthSp3);
  const auto truth = test::loadGraceTruth();
  const std::vector<Target> targets = test::loadCities23();
  EXPECT_THROW(runThesisPredictor(*truth, targets, test::graceDayStart(), test::graceDayStop(), 0.0, {}), Error);
}

}  // namespace
}  // namespace ogns
