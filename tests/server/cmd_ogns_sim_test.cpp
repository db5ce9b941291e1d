// `ogns ogns-sim` end to end on the GRACE-A day (issue 5 acceptance figures),
// and the flyby predictors on the day's navigation products.
//
// Reference: the exact predictor (core/flyby/exact_predictor.h, root
// refinement to 1 ms) on the JPL truth orbit grace-a-2007-080/GRAA_07_080.sp3.gz
// (60 s, cm-level, Lagrange order 9) — the same reference passes as
// tests/core/flyby/truth_passes_test.cpp — over the 23 targets of
// tests/data/targets/cities23.csv at 0 deg (thesis) and 30 deg (imaging).
// Bounds (the issue's): every scored true flyby covered by the RDEKF (thesis
// 40/42), flyby position RMSE <= 10 m (thesis 24.5 m), single-target duty
// cycle at 30 deg <= 1.5 %; the exact predictor on the RDEKF product within
// 1 s of the truth's rise/set. The fitted-TLE and thesis-predictor figures are
// printed (reported in bench/RESULTS.md), with loose sanity bounds only.
// The coarse navigator is SGP4 from a TLE fitted to the SPS fixes of
// 00:00-03:00 GPST (ogns-sim's default; the day has no NORAD TLE).

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/pass_comparison.h"
#include "core/flyby/sampled_ephemeris.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/flyby/thesis_runner.h"
#include "core/orbit/measurement_schedule.h"
#include "core/orbit/rdekf_run.h"
#include "ingest/tle.h"
#include "server/cmd_rdekf_inputs.h"
#include "server/command_registry.h"
#include "tests/core/flyby/grace_truth.h"
#include "tests/support/cli_run.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using test::runOgns;
using test::slurp;

#define REQUIRE_GRACE_A()                                  \
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz"); \
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz"); \
  OGNS_REQUIRE_SHARED("grace-a-2007-080/GRAA_07_080.sp3.gz")

void printStats(const char* what, const PassComparison& c) {
  std::printf(
      "[ %s ] %zu of %zu detected (%.1f %%), %zu false; |rise err| median %.3f p95 %.3f max %.3f s; |set err| "
      "median %.3f p95 %.3f max %.3f s\n",
      what, c.detected, c.reference_count, 100.0 * c.detectionRate(), c.false_alarms, c.rise.median_abs_s,
      c.rise.p95_abs_s, c.rise.max_abs_s, c.set.median_abs_s, c.set.p95_abs_s, c.set.max_abs_s);
}

TEST(OgnsSimRef, GraceADayRdekfFineNavigatorCoversEveryFlyby) {
  REQUIRE_GRACE_A();
  const std::string dir = test::sharedData("grace-a-2007-080/");
  const std::string tmp = ::testing::TempDir();
  const std::string out = tmp + "/ogns_sim.json", tle = tmp + "/ogns_sim_coarse.tle";
  runOgns({"ogns-sim", "--obs", dir + "graa0800.07o.gz", "--nav", dir + "brdc0800.07n.gz", "--truth",
       dir + "GRAA_07_080.sp3.gz", "--targets", test::testData("targets/cities23.csv"), "--mask", "0", "--mask", "30",
       "--flybys", "--json", "-q", "--write-tle", tle, "-o", out});
  const nlohmann::json j = nlohmann::json::parse(slurp(out));
  std::printf("coarse: %s\nfine: %s\n", j["coarse"].get<std::string>().c_str(), j["fine"].get<std::string>().c_str());
  ASSERT_EQ(j["runs"].size(), 2u * 24u);  // per mask: 23 single-target runs + 1 joint
  std::size_t flybys[2] = {0, 0}, covered[2] = {0, 0};
  double max_single_duty[2] = {0, 0}, sr[2] = {0, 0}, worst_rmse = 0.0, worst_run_rmse = 0.0;
  std::size_t n[2] = {0, 0};
  for (const auto& r : j["runs"]) {
    const int m = r["mask_deg"].get<double>() == 0.0 ? 0 : 1;
    const bool single = r["schedule"] == "single";
    const std::string name = r["targets"][0]["target"];
    // Every scored flyby covered by the fine navigator, and its RMSE.
    EXPECT_EQ(r["covered"], r["flybys"]) << name << " mask " << r["mask_deg"];
    worst_run_rmse = std::max(worst_run_rmse, r["pooled_pos_rmse_m"].get<double>());
    for (const auto& f : r["flyby_list"]) {
      if (f["covered"].get<bool>()) worst_rmse = std::max(worst_rmse, f["pos_rmse_m"].get<double>());
      if (!single) continue;
      sr[m] += std::pow(f["pos_rmse_m"].get<double>(), 2) * f["samples"].get<double>();
      n[m] += f["samples"].get<std::size_t>();
    }
    if (single) {
      flybys[m] += r["flybys"].get<std::size_t>();
      covered[m] += r["covered"].get<std::size_t>();
      max_single_duty[m] = std::max(max_single_duty[m], r["duty_cycle_pct"].get<double>());
    } else {
      std::printf("[ ogns-sim ] mask %2.0f deg, all 23 targets: %zu/%zu covered, %zu windows, on %.1f min, duty %.2f %%, "
                  "RMSE %.2f m, max %.2f m\n",
                  r["mask_deg"].get<double>(), r["covered"].get<std::size_t>(), r["flybys"].get<std::size_t>(),
                  r["windows"].get<std::size_t>(), r["on_min"].get<double>(), r["duty_cycle_pct"].get<double>(),
                  r["pooled_pos_rmse_m"].get<double>(), r["max_pos_m"].get<double>());
    }
  }
  for (int m = 0; m < 2; ++m) {
    std::printf("[ ogns-sim ] mask %2d deg, single-target schedules: %zu/%zu covered, pooled RMSE %.2f m, max duty %.2f %%\n",
                m ? 30 : 0, covered[m], flybys[m], std::sqrt(sr[m] / static_cast<double>(std::max<std::size_t>(n[m], 1))),
                max_single_duty[m]);
    EXPECT_GT(flybys[m], m ? 25u : 100u);  // the reference passes: 110 and 31 over the day
    EXPECT_EQ(covered[m], flybys[m]);
    // The flyby position RMSE (the thesis's 24.5 m is pooled over its flybys).
    EXPECT_LE(std::sqrt(sr[m] / static_cast<double>(std::max<std::size_t>(n[m], 1))), 10.0) << "mask " << (m ? 30 : 0);
  }
  // The 10 m also for every single flyby and every run, not only
  // pooled. Before the navigator validated its IC with the filter's first
  // update, one window (Auckland 07:13 UTC) started from a fix 55 m off and
  // its flyby had 45.9 m RMSE (the run 23.5 m); now the worst flyby is
  // 6.21 m (Reykjavik 06:19 UTC, max elevation 6.8 deg, 0 deg mask) and the
  // worst run 3.22 m (Halifax, 30 deg; bench/RESULTS.md): 10 m holds with a 1.6x margin.
  std::printf("[ ogns-sim ] worst single-flyby RMSE %.2f m, worst single-target run %.2f m\n", worst_rmse, worst_run_rmse);
  EXPECT_LE(worst_rmse, 10.0) << "worst single flyby (6.21 m measured)";
  EXPECT_LE(worst_run_rmse, 10.0) << "worst run (3.22 m measured)";
  // Thesis settings (60 s buffer, 3 min TTFF) at 30 deg: reported (1.55 % on this day).
  std::printf("[ ogns-sim ] thesis settings, mask 30 deg: max single-target duty %.3f %%\n", max_single_duty[1]);

  // Imaging settings: 30 deg mask and a 30 s buffer. The buffer is the
  // RDEKF's convergence time before rise; from an SPS + carrier-phase IC it
  // is below 10 m within 30 s (tests/server/cmd_rdekf_ref_test.cpp), and the
  // flybys' RMSE does not change from the 60 s run. Issue 5: every flyby
  // covered, RMSE <= 10 m, single-target duty cycle <= 1.5 %.
  {
    const std::string out30 = tmp + "/ogns_sim_30.json";
    runOgns({"ogns-sim", "--obs", dir + "graa0800.07o.gz", "--nav", dir + "brdc0800.07n.gz", "--truth",
         dir + "GRAA_07_080.sp3.gz", "--targets", test::testData("targets/cities23.csv"), "--mask", "30", "--buffer",
         "30", "--runs", "single", "--flybys", "--json", "-q", "-o", out30});
    const nlohmann::json j30 = nlohmann::json::parse(slurp(out30));
    std::size_t fb = 0, cov = 0, samples = 0;
    double duty = 0.0, ss = 0.0;
    for (const auto& r : j30["runs"]) {
      fb += r["flybys"].get<std::size_t>();
      cov += r["covered"].get<std::size_t>();
      duty = std::max(duty, r["duty_cycle_pct"].get<double>());
      for (const auto& f : r["flyby_list"]) {
        ss += std::pow(f["pos_rmse_m"].get<double>(), 2) * f["samples"].get<double>();
        samples += f["samples"].get<std::size_t>();
      }
    }
    const double rmse = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(samples, 1)));
    std::printf("[ ogns-sim ] imaging settings (mask 30 deg, buffer 30 s): %zu/%zu covered, pooled RMSE %.2f m, "
                "max single-target duty %.3f %%\n", cov, fb, rmse, duty);
    EXPECT_EQ(cov, fb);
    EXPECT_GT(fb, 25u);
    EXPECT_LE(rmse, 10.0);
    EXPECT_LE(duty, 1.5) << "single-target duty cycle at the 30 deg mask";
  }

  // --- the fitted TLE (from the SPS fixes) as a flyby predictor ----------------
  const std::string text = slurp(tle);
  const auto nl = text.find('\n');
  const ingest::TleRecord rec = ingest::parseTle(text.substr(0, nl), text.substr(nl + 1, 69));
  const auto truth = test::loadGraceTruth();
  const Instant t0 = test::graceDayStart(), t1 = test::graceDayStop();
  const Sgp4Ephemeris eph(rec.elements, t0 - Duration::hours(1.0), t1 + Duration::hours(1.0));
  for (double mask_deg : {0.0, 30.0}) {
    const std::vector<Target> targets = test::loadCities23(mask_deg * kDeg);
    const std::vector<Pass> ref = findPassesExact(*truth, targets, t0, t1);
    const PassComparison c = comparePasses(ref, findPassesExact(eph, targets, t0, t1));
    char what[64];
    std::snprintf(what, sizeof what, "exact on SPS-fitted TLE, mask %2.0f", mask_deg);
    printStats(what, c);
    EXPECT_EQ(c.detected, c.reference_count);
    EXPECT_LT(c.both.max_abs_s, 30.0);  // sanity only: the figure is reported
    // The thesis's coarse + fine predictor on the same SGP4 at 1 s.
    for (bool spherical : {false, true}) {
      ThesisPredictorConfig cfg;
      cfg.spherical = spherical;
      auto pred = runThesisPredictor(eph, targets, t0, t1, 1.0, cfg);
      std::erase_if(pred, [&](const ThesisPrediction& p) { return !(p.pass.rise < t1); });
      const PassComparison tc = comparePasses(ref, passesOf(pred));
      std::snprintf(what, sizeof what, "thesis%s on SPS-fitted TLE, mask %2.0f", spherical ? "-spherical" : "",
                    mask_deg);
      printStats(what, tc);
      for (const char* city : {"Halifax", "Rio de Janeiro", "Mumbai"}) {
        long k = -1;
        for (std::size_t i = 0; i < targets.size(); ++i)
          if (targets[i].name == city) k = static_cast<long>(i);
        ASSERT_GE(k, 0) << city;
        const PassComparison pc = comparePasses(ref, passesOf(pred), k);
        std::printf("    %-15s %zu of %zu, |rise err| max %.2f s, |set err| max %.2f s\n", city, pc.detected,
                    pc.reference_count, pc.rise.max_abs_s, pc.set.max_abs_s);
      }
      if (spherical) {
        EXPECT_GT(tc.detectionRate(), 0.5);
      }
    }
  }
}

// The exact predictor on the RDEKF product (the whole day at 1 s, a GPS
// measurement every 10 s, "our" set-up of tests/server/cmd_rdekf_ref_test.cpp,
// started like that test from the truth + 10 m / 0.1 m/s), interpolated as
// sampled_ephemeris.h advises for 1 s OD output (cubic), against the exact
// predictor on the truth: rise/set within 1 s.
TEST(OgnsSimRef, ExactPredictorOnTheRdekfProductMatchesTheTruthWithinOneSecond) {
  REQUIRE_GRACE_A();
  const std::string dir = test::sharedData("grace-a-2007-080/");
  const auto eph = rdekf::loadEphemeris({{dir + "brdc0800.07n.gz"}, {}, {}});
  const rdekf::Observations obs =
      rdekf::loadObservations(dir + "graa0800.07o.gz", *eph, orbit::PseudorangeObservable::kIonoFreeP1P2);
  const rdekf::Truth truth_sp3 = rdekf::loadTruth(dir + "GRAA_07_080.sp3.gz");
  // The defaults (core/orbit/rdekf_recommended.h) are "our" set-up on this file.
  const rdekf::FilterFlags f;
  const orbit::RdekfMeasurementSetup setup = rdekf::measurementSetup(f, orbit::observationContent(obs.header));
  ASSERT_EQ(setup.observable, orbit::PseudorangeObservable::kIonoFreeP1P2);
  ASSERT_DOUBLE_EQ(setup.antenna_up_m, 0.45);
  ASSERT_DOUBLE_EQ(setup.carrier_smoothing_s, 300.0);
  const orbit::RdekfConfig config = rdekf::buildConfig(f, setup);
  const Instant start = obs.epochs.front().t;
  const orbit::ArcFrame frame(start, EarthOrientation{});
  const orbit::InitialCondition ic = rdekf::truthInitialCondition(truth_sp3, start, 10.0, 0.1);
  orbit::RdekfRunOptions o;
  o.start = start;
  o.stop = obs.epochs.back().t;
  o.carrier_smoothing = setup.carrierSmoothing();
  const orbit::RdekfRunResult r = orbit::runRdekf(config, frame, obs.epochs, orbit::MeasurementSchedule::everyEpoch(),
                                                  ic, o);
  std::vector<TimedStateItrf> states;
  for (const auto& s : r.states) states.push_back({s.t, s.s, true});
  OrbitInterpolationOptions io;
  io.order = 3;
  const SampledEphemeris product(std::move(states), "RDEKF GRACE-A 2007-03-21", io, 1.0);
  const auto truth = test::loadGraceTruth();
  const Instant t0 = std::max(product.begin(), truth->begin()), t1 = std::min(product.end(), truth->end());
  for (double mask_deg : {0.0, 30.0}) {
    const std::vector<Target> targets = test::loadCities23(mask_deg * kDeg);
    const PassComparison c =
        comparePasses(findPassesExact(*truth, targets, t0, t1), findPassesExact(product, targets, t0, t1));
    char what[64];
    std::snprintf(what, sizeof what, "exact on RDEKF product, mask %2.0f", mask_deg);
    printStats(what, c);
    EXPECT_EQ(c.detected, c.reference_count);
    EXPECT_EQ(c.false_alarms, 0u);
    EXPECT_LT(c.both.max_abs_s, 1.0);
  }
}

// Issue 19 item 4: the worst flyby of the day's OGNS runs, Cairo 04:54 UTC
// at the 0 deg mask with a 30 s buffer, was 38.2 m: the window's fresh SPS
// excluded the zenith G07 instead of G02 (PDOP 6.7, the IC 64 m off). With
// the separability check (core/gnss/raim.h separabilityGroup) the IC is
// 2.2 m off and the flyby 2.09 m; over all 23 targets at 0 deg with the
// 30 s buffer the worst flyby is 7.48 m (bench/RESULTS.md). Bound: the
// issue's 10 m, every flyby of the run covered.
TEST(OgnsSimRef, CairoZeroMaskThirtySecondBufferWithinTenMetres) {
  REQUIRE_GRACE_A();
  const std::string dir = test::sharedData("grace-a-2007-080/");
  const std::string out = ::testing::TempDir() + "/ogns_sim_cairo.json";
  runOgns({"ogns-sim", "--obs", dir + "graa0800.07o.gz", "--nav", dir + "brdc0800.07n.gz", "--truth",
           dir + "GRAA_07_080.sp3.gz", "--target", "Cairo:30.0444,31.2357", "--mask", "0", "--buffer", "30", "--runs",
           "single", "--flybys", "--json", "-q", "-o", out});
  const nlohmann::json j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j["runs"].size(), 1u);
  const auto& r = j["runs"][0];
  EXPECT_EQ(r["covered"], r["flybys"]);
  double worst = 0.0;
  for (const auto& f : r["flyby_list"]) {
    std::printf("[ ogns-sim ] Cairo flyby, max elevation %.1f deg: RMSE %.2f m\n", f["max_elevation_deg"].get<double>(),
                f["pos_rmse_m"].get<double>());
    worst = std::max(worst, f["pos_rmse_m"].get<double>());
  }
  EXPECT_LE(worst, 10.0) << "worst Cairo flyby (2.09 m measured; 38.2 m before the separability check)";
  EXPECT_LE(j["runs"][0]["flyby_list"][0]["pos_rmse_m"].get<double>(), 10.0);
}

TEST(OgnsSim, OperatorErrors) {
  EXPECT_THROW(runOgns({"ogns-sim", "--truth", "x.sp3", "--target", "A:1,2", "-q"}), Error);  // no --obs
  EXPECT_THROW(runOgns({"ogns-sim", "--obs", "x.o", "--truth", "x.sp3", "--target", "A:1,2", "--runs", "some", "-q"}),
               Error);
  EXPECT_THROW(runOgns({"ogns-sim", "--obs", "x.o", "--truth", "x.sp3", "--predictor", "magic", "--target", "A:1,2", "-q"}),
               Error);
}

}  // namespace
}  // namespace ogns::server
