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
// Initial condition: SPS position + carrier-phase velocity (core/gnss/sps.h
// best mode, RAIM-validated, TDCP; core/orbit/rdekf_sps.h) at the second
// epoch of the day; the states (and errors) start there.
// "Our" measurement set-up (same for both days, tuned on GRACE-A only): the
// P1/P2 ionosphere-free pseudorange, carrier-smoothed over 300 s while the
// receiver tracks, GPS antenna 0.45 m above the centre of mass (the shared
// data README: "roughly half a metre towards zenith"). It is the default
// (the recommended set-up of core/orbit/rdekf_recommended.h for these files,
// as `ogns rdekf` derives it from the header): the runs below take it from
// rdekf::measurementSetup with default flags, and the thesis's set-up from
// the --thesis preset.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/orbit/rdekf_evaluation.h"
#include "core/orbit/rdekf_job.h"
#include "core/orbit/rdekf_run.h"
#include "core/orbit/rdekf_sps.h"
#include "ingest/rinex_obs_reader.h"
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
  f.thesis = s.thesis_observable;
  const rdekf::Observations& obs = s.thesis_observable ? d.c1 : d.iono_free;
  const orbit::RdekfMeasurementSetup setup = rdekf::measurementSetup(f, orbit::observationContent(obs.header));
  // The observations were read with the observable the defaults pick.
  EXPECT_EQ(orbit::pseudorangeObservableName(setup.observable), obs.observable);
  EXPECT_DOUBLE_EQ(setup.antenna_up_m, s.thesis_observable ? 0.0 : 0.45);
  EXPECT_DOUBLE_EQ(setup.carrier_smoothing_s, s.thesis_observable ? 0.0 : 300.0);
  const orbit::RdekfConfig config = rdekf::buildConfig(f, setup);
  const Instant start = obs.epochs.front().t;
  const orbit::ArcFrame frame(start, EarthOrientation{});
  // SPS position + carrier-phase velocity of the first epochs (as `ogns rdekf --ic sps-tdcp`).
  orbit::SpsFixOptions so;
  so.antenna_up_m = config.antenna_up_m;
  const orbit::InitialCondition ic = orbit::spsInitialCondition(obs.sps_epochs, 0, obs.sps_availability, *d.eph, so,
                                                                orbit::InitialConditionKind::kSpsCarrierPhase);
  orbit::RdekfRunOptions o;
  o.start = start;
  o.stop = obs.epochs.back().t;
  o.smooth = s.smooth;
  o.carrier_smoothing = setup.carrierSmoothing();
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
  ASSERT_EQ(r.states.size(), 86381u);  // 00:00:10 (the IC) .. 23:59:50 at 1 s
  const ErrorSummary e = errors(graceA(), r.states);
  EXPECT_EQ(e.samples, 86381);
  EXPECT_LE(e.pos_rmse_m, 2.5) << "3D position RMSE [m]";
  EXPECT_LE(e.vel_rmse_mps, 0.02) << "3D velocity RMSE [m/s]";
  EXPECT_EQ(r.counters.divergences, 0);
  // Every epoch processed, a few rejected or with satellites excluded, all counted.
  EXPECT_EQ(r.counters.epochs_processed, 8638);  // every epoch after the IC's (the second of the day)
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

// --- SPS initial condition (issue 4: "with SPS position + carrier-phase
// velocity as IC, error below 10 m within 60 s"), through the file-free
// entry point of the API layer (core/orbit/rdekf_job.h). Reference: the
// truth orbits above. The error is measured at every 1 s state from the
// IC's epoch on; "below 10 m within 60 s" = the error drops below 10 m no
// later than 60 s after the IC and stays below it for the rest of the hour.

struct JobDay {
  ObservationHeader header;
  std::vector<ObservationEpoch> epochs;
};

JobDay readEpochs(const std::string& path) {
  JobDay d;
  ingest::RinexObsReader reader = ingest::RinexObsReader::open(path);
  d.header = reader.header();
  ObservationEpoch ep;
  while (reader.next(ep)) d.epochs.push_back(ep);
  return d;
}

orbit::RdekfJobConfig oursJobConfig(const std::string& model) {
  rdekf::FilterFlags f;
  f.model = model;
  f.observable = "if-p1p2";
  f.antenna_up = 0.45;
  f.smoothing_window = 300.0;
  const orbit::RdekfMeasurementSetup setup = rdekf::measurementSetup(f, orbit::ObservationContent{});
  orbit::RdekfJobConfig c;
  c.filter = rdekf::buildConfig(f, setup);
  c.observable = setup.observable;
  c.carrier_smoothing = setup.carrierSmoothing();
  c.initial = orbit::InitialConditionKind::kSpsCarrierPhase;
  return c;
}

void expectSpsConvergence(const char* name, const orbit::RdekfJobResult& r, const rdekf::Truth& truth,
                          const Instant& first_epoch) {
  ASSERT_FALSE(r.run.states.empty());
  EXPECT_EQ(r.run.initial.kind, orbit::InitialConditionKind::kSpsCarrierPhase);
  StateItrf t_ic;
  ASSERT_TRUE(truth.at(r.run.initial.t, t_ic));
  const double ic_pos = (r.run.initial.x.segment<3>(orbit::kIdxPos) - t_ic.r_m).norm();
  const double ic_vel = (r.run.initial.x.segment<3>(orbit::kIdxVel) - t_ic.v_mps).norm();
  // The states start at the IC, within 20 s of the first epoch (the second
  // epoch gives the first carrier-phase velocity).
  EXPECT_LE(std::abs((r.run.initial.t - r.run.states.front().t).toSeconds()), 1e-6);
  EXPECT_LE((r.run.initial.t - first_epoch).toSeconds(), 20.0);
  const double span_s = (r.run.states.back().t - r.run.states.front().t).toSeconds();
  const orbit::ConvergenceTime c = orbit::convergenceTime(r.run.states, truth.function(), 10.0, span_s - 60.0);
  EXPECT_TRUE(c.converged);
  EXPECT_GE(c.stays_below_s, 0.0);
  EXPECT_LE(c.stays_below_s, 60.0) << "seconds after the IC until the error stays below 10 m";
  double worst_after_60 = 0.0;
  for (const orbit::RdekfOutputState& s : r.run.states) {
    StateItrf t;
    if ((s.t - r.run.initial.t).toSeconds() >= 60.0 && truth.at(s.t, t)) {
      worst_after_60 = std::max(worst_after_60, (s.s.r_m - t.r_m).norm());
    }
  }
  EXPECT_LT(worst_after_60, 10.0);
  const orbit::ErrorSummary e = orbit::summarizeErrors(r.run.states, truth.function());
  std::printf("%s SPS+TDCP IC: IC error %.3f m / %.4f m/s; below 10 m from %.0f s; max after 60 s %.3f m; "
              "1 h RMSE %.3f m / %.5f m/s; %s\n",
              name, ic_pos, ic_vel, c.stays_below_s, worst_after_60, e.pos_rmse_m, e.vel_rmse_mps,
              r.sps.description.c_str());
}

TEST(RdekfGraceARef, SpsCarrierPhaseInitialConditionBelow10mWithin60s) {
  REQUIRE_GRACE_A();
  const std::string dir = test::sharedData("grace-a-2007-080/");
  const JobDay day = readEpochs(dir + "graa0800.07o.gz");
  orbit::RdekfJobConfig c = oursJobConfig("tbj2");
  c.stop = day.epochs.front().t + Duration::hours(1.0);
  const orbit::RdekfJobResult r = orbit::runRdekfJob(day.header, day.epochs, *graceA().eph, c);
  EXPECT_EQ(r.run.counters.divergences, 0);
  expectSpsConvergence("GRACE-A", r, graceA().truth, day.epochs.front().t);
}

TEST(RdekfGraceBRef, SpsCarrierPhaseInitialConditionBelow10mWithin60s) {
  // The same on GRACE-B with the SP3 ephemeris, no tuning.
  REQUIRE_GRACE_B();
  const std::string dir = test::sharedData("grace-b-2010-208/");
  const JobDay day = readEpochs(dir + "GRCB2080.10D");
  orbit::RdekfJobConfig c = oursJobConfig("tbj2");
  c.stop = day.epochs.front().t + Duration::hours(1.0);
  const orbit::RdekfJobResult r = orbit::runRdekfJob(day.header, day.epochs, *graceB().eph, c);
  EXPECT_EQ(r.run.counters.divergences, 0);
  expectSpsConvergence("GRACE-B", r, graceB().truth, day.epochs.front().t);
}

}  // namespace
}  // namespace ogns::server
