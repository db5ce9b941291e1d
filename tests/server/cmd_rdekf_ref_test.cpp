// The RDEKF on the real days (issue 4 acceptance figures), through the same
// inputs `ogns rdekf` uses (server/cmd_rdekf_inputs.h) and core/orbit.
//
// Reference: the precise orbits of the shared data — GRACE-A 2007-03-21
// `grace-a-2007-080/GRAA_07_080.sp3.gz` (JPL, 60 s, centre of mass; accuracy
// of a few cm, far below the bounds here) and GRACE-B 2010-07-27
// `grace-b-2010-208/grcb_truth.csv` (CODE, 10 s). Errors: 3D position and
// velocity RMSE over every 1 s filter state of the day against the truth
// interpolated there (Lagrange order 9), initial transient included. The
// bounds are the acceptance figures (thesis for comparison: TBJ2
// 10 s 22.38 m / 0.390 m/s, TBJ2 810 s 73.7 m, thesis Table 1).
// Initial condition: truth + 10 m / 0.1 m/s (the SPS of issue 3 is not in
// this branch yet), clock unknown.
// "Our" measurement set-up (same for both days, tuned on GRACE-A only): the
// P1/P2 ionosphere-free pseudorange, carrier-smoothed over 300 s while the
// receiver tracks, GPS antenna 0.45 m above the centre of mass (the shared
// data README: "roughly half a metre towards zenith").

#include <gtest/gtest.h>

#include <memory>

#include "core/orbit/rdekf_evaluation.h"
#include "core/orbit/rdekf_run.h"
#include "server/cmd_rdekf_inputs.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

using orbit::ErrorSummary;
using orbit::RdekfRunResult;

struct DayData {
  std::unique_ptr<EphemerisSource> eph;
  rdekf::Observations c1, iono_free;
  rdekf::Truth truth;
};

struct RunSpec {
  std::string model = "tbj2";
  bool thesis_observable = false;  // C1 raw, no antenna offset
  double meas_interval_s = 0.0;
  bool smooth = false;
  std::string stm = "taylor";
};

RdekfRunResult runDay(const DayData& d, const RunSpec& s) {
  rdekf::FilterFlags f;
  f.model = s.model;
  f.stm = s.stm;
  if (!s.thesis_observable) {
    f.observable = "if-p1p2";
    f.antenna_up = 0.45;
    f.smoothing_window = 300.0;
  }
  const orbit::RdekfConfig config = rdekf::buildConfig(f);
  const rdekf::Observations& obs = s.thesis_observable ? d.c1 : d.iono_free;
  const Instant start = obs.epochs.front().t;
  const orbit::ArcFrame frame(start, EarthOrientation{});
  const orbit::InitialCondition ic = rdekf::truthInitialCondition(d.truth, start, 10.0, 0.1);
  orbit::RdekfRunOptions o;
  o.start = start;
  o.stop = obs.epochs.back().t;
  o.smooth = s.smooth;
  o.carrier_smoothing = rdekf::carrierSmoothing(f);
  const orbit::MeasurementSchedule schedule =
      s.meas_interval_s > 0.0 ? orbit::MeasurementSchedule::thesisInterval(s.meas_interval_s, start)
                              : orbit::MeasurementSchedule::everyEpoch();
  return orbit::runRdekf(config, frame, obs.epochs, schedule, ic, o);
}

const DayData& graceA() {
  static const DayData d = [] {
    DayData out;
    const std::string dir = test::sharedData("grace-a-2007-080/");
    out.eph = rdekf::loadEphemeris({{dir + "brdc0800.07n.gz"}, {}, {}});
    out.c1 = rdekf::loadObservations(dir + "graa0800.07o.gz", *out.eph, orbit::PseudorangeObservable::kC1);
    out.iono_free =
        rdekf::loadObservations(dir + "graa0800.07o.gz", *out.eph, orbit::PseudorangeObservable::kIonoFreeP1P2);
    out.truth = rdekf::loadTruth(dir + "GRAA_07_080.sp3.gz");
    return out;
  }();
  return d;
}

const DayData& graceB() {
  static const DayData d = [] {
    DayData out;
    const std::string dir = test::sharedData("grace-b-2010-208/");
    out.eph = rdekf::loadEphemeris({{}, {dir + "COD15941.EPH", dir + "COD15942.EPH", dir + "COD15943.EPH"}, {}});
    out.c1 = rdekf::loadObservations(dir + "GRCB2080.10D", *out.eph, orbit::PseudorangeObservable::kC1);
    out.iono_free =
        rdekf::loadObservations(dir + "GRCB2080.10D", *out.eph, orbit::PseudorangeObservable::kIonoFreeP1P2);
    out.truth = rdekf::loadTruth(dir + "grcb_truth.csv");
    return out;
  }();
  return d;
}

ErrorSummary errors(const DayData& d, const std::vector<orbit::RdekfOutputState>& states) {
  return orbit::summarizeErrors(states, d.truth.function());
}

#define REQUIRE_GRACE_A()                                  \
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz"); \
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz"); \
  OGNS_REQUIRE_SHARED("grace-a-2007-080/GRAA_07_080.sp3.gz")
#define REQUIRE_GRACE_B()                                \
  OGNS_REQUIRE_SHARED("grace-b-2010-208/GRCB2080.10D");  \
  OGNS_REQUIRE_SHARED("grace-b-2010-208/COD15942.EPH");  \
  OGNS_REQUIRE_SHARED("grace-b-2010-208/grcb_truth.csv")

TEST(RdekfGraceARef, Tbj2TenSecondMeasurementsWholeDay) {
  REQUIRE_GRACE_A();
  const RdekfRunResult r = runDay(graceA(), RunSpec{});
  ASSERT_EQ(r.states.size(), 86391u);  // 00:00:00 .. 23:59:50 at 1 s
  const ErrorSummary e = errors(graceA(), r.states);
  EXPECT_EQ(e.samples, 86391);
  EXPECT_LE(e.pos_rmse_m, 2.5) << "3D position RMSE [m]";
  EXPECT_LE(e.vel_rmse_mps, 0.02) << "3D velocity RMSE [m/s]";
  EXPECT_EQ(r.counters.divergences, 0);
  // Every epoch processed, a few rejected or with satellites excluded, all counted.
  EXPECT_EQ(r.counters.epochs_processed, 8639);
  EXPECT_GT(r.counters.epochs_updated, 8600);
  std::printf("GRACE-A TBJ2 10 s (IF, smoothed): %.3f m / %.5f m/s (max %.2f m)\n", e.pos_rmse_m, e.vel_rmse_mps,
              e.pos_max_m);
}

TEST(RdekfGraceARef, Tbj2TenSecondMeasurementsThesisObservable) {
  // The thesis's own observable (raw L1 C/A, no antenna offset): reported.
  // It does not reach the 2.5 m of the acceptance list (the unmodelled
  // ionosphere above 470 km biases the radial by ~1 m); this bound only
  // guards the figure of bench/RESULTS.md (2.87 m / 0.0186 m/s).
  REQUIRE_GRACE_A();
  RunSpec s;
  s.thesis_observable = true;
  const ErrorSummary e = errors(graceA(), runDay(graceA(), s).states);
  EXPECT_LE(e.pos_rmse_m, 3.0);
  EXPECT_LE(e.vel_rmse_mps, 0.02);
  EXPECT_GT(e.radial_mean_m, 0.8);  // the ionospheric (+ antenna) radial bias of raw C1
  std::printf("GRACE-A TBJ2 10 s (C1 raw): %.3f m / %.5f m/s\n", e.pos_rmse_m, e.vel_rmse_mps);
}

TEST(RdekfGraceARef, BestModelAt810SecondsDutyCycle) {
  REQUIRE_GRACE_A();
  RunSpec s;
  s.model = "best";
  s.meas_interval_s = 810.0;  // 22.2 % duty cycle (thesis Eq. 3.17)
  const RdekfRunResult r = runDay(graceA(), s);
  EXPECT_EQ(r.epochs_scheduled, 106);
  EXPECT_NEAR(r.duty_cycle, 180.0 / 810.0, 1e-12);
  const ErrorSummary e = errors(graceA(), r.states);
  EXPECT_LE(e.pos_rmse_m, 20.0);
  std::printf("GRACE-A best 810 s: %.3f m / %.5f m/s (max %.2f m)\n", e.pos_rmse_m, e.vel_rmse_mps, e.pos_max_m);
}

TEST(RdekfGraceARef, SmootherTenSecondMeasurements) {
  REQUIRE_GRACE_A();
  RunSpec s;
  s.model = "best";
  s.smooth = true;
  const RdekfRunResult r = runDay(graceA(), s);
  ASSERT_EQ(r.smoothed.size(), r.states.size());
  const ErrorSummary ef = errors(graceA(), r.states);
  const ErrorSummary es = errors(graceA(), r.smoothed);
  EXPECT_LE(es.pos_rmse_m, 1.5);
  EXPECT_LT(es.pos_rmse_m, ef.pos_rmse_m);
  std::printf("GRACE-A best 10 s: filter %.3f m, smoother %.3f m / %.5f m/s\n", ef.pos_rmse_m, es.pos_rmse_m,
              es.vel_rmse_mps);
}

TEST(RdekfGraceARef, TaylorAndVariationalStmOnTheRealDay) {
  // Thesis Eq. 3.10 against integrated variational equations, TBJ2, the day.
  REQUIRE_GRACE_A();
  RunSpec a;
  const RdekfRunResult ra = runDay(graceA(), a);
  a.stm = "variational";
  const RdekfRunResult rb = runDay(graceA(), a);
  ASSERT_EQ(ra.states.size(), rb.states.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < ra.states.size(); ++i) {
    worst = std::max(worst, (ra.states[i].s.r_m - rb.states[i].s.r_m).norm());
  }
  const ErrorSummary ea = errors(graceA(), ra.states), eb = errors(graceA(), rb.states);
  EXPECT_LT(std::abs(ea.pos_rmse_m - eb.pos_rmse_m), 0.01);
  EXPECT_LT(worst, 0.5);
  std::printf("Taylor vs variational: RMSE %.6f vs %.6f m, largest state difference %.3e m\n", ea.pos_rmse_m,
              eb.pos_rmse_m, worst);
}

TEST(RdekfGraceBRef, SameConfigurationWithoutTuning) {
  // GRACE-B 2010-07-27 (no broadcast file: CODE SP3 orbits and clocks), the
  // configuration of the GRACE-A tests unchanged.
  REQUIRE_GRACE_B();
  const DayData& d = graceB();
  const ErrorSummary tbj2 = errors(d, runDay(d, RunSpec{}).states);
  EXPECT_LE(tbj2.pos_rmse_m, 2.5);
  EXPECT_LE(tbj2.vel_rmse_mps, 0.02);
  RunSpec best810;
  best810.model = "best";
  best810.meas_interval_s = 810.0;
  const ErrorSummary e810 = errors(d, runDay(d, best810).states);
  EXPECT_LE(e810.pos_rmse_m, 20.0);
  RunSpec smooth;
  smooth.model = "best";
  smooth.smooth = true;
  const ErrorSummary es = errors(d, runDay(d, smooth).smoothed);
  EXPECT_LE(es.pos_rmse_m, 1.5);
  std::printf("GRACE-B: TBJ2 10 s %.3f m / %.5f m/s; best 810 s %.3f m; smoother %.3f m\n", tbj2.pos_rmse_m,
              tbj2.vel_rmse_mps, e810.pos_rmse_m, es.pos_rmse_m);
}

}  // namespace
}  // namespace ogns::server
