// Simulator self-check (issue 8, "done when"): on a simulated stretch of the
// default scenario (2U CubeSat, 500 km SSO, LTAN 10:30, zenith L1 C/A
// receiver, TCXO with millisecond steering, 24-slot reference constellation,
// 10 s epochs, seed 1) the navigation algorithms of ogns recover the
// simulated truth to the accuracy the noise model implies, and OGNS covers
// every flyby.
//
// What the noise model implies. A least-squares fix from the pseudoranges of
// one epoch is off by dx = (G^T W G)^-1 G^T W e (G rows [-los^T, 1], e the
// range errors the simulator injected: InjectedErrors::codeL1 = ionosphere +
// signal-in-space + multipath + DLL noise; the part of e common to all
// satellites goes into the clock). The test evaluates this on the simulated
// geometry, epoch by epoch, with
//   W = I                                  -> K_eq  (RMS of |dr| over the span)
//   W = elevation weights of core/gnss/sps -> K_w
// and the same for the ionosphere alone (K_iono_eq, K_iono_w). For errors of
// equal variance this is the textbook PDOP sigma_UERE; with the default model
// (DLL noise 0.5 m at 47 dB-Hz .. 1.9 m at 35 dB-Hz, Kaplan & Hegarty 2006
// ch. 5; multipath 1 m exp(-E / 15 deg), tau 2 min; SIS 0.6 m, tau 1 h;
// LEO ionosphere: Klobuchar column x 36 % above 500 km x thin-shell mapping,
// leo_ionosphere.h) K_eq ~ 4.0 m, of which the ionosphere ~2.7 m: a
// single-frequency receiver in orbit has no correction for it (Klobuchar is
// for ground users), so it stays in every solution as a mostly radial bias.
//
//  1. SPS (core/gnss/sps.h, best mode with the `ogns sps` defaults: C1 with a
//     10-epoch Hatch filter, elevation weights, RAIM/FDE). Smoothing only
//     lowers the noise part, so: RMSE <= 1.1 K_w (10 % for the finite
//     sample) and RMSE >= 0.8 K_iono_w (the ionosphere cannot be removed).
//  2. RDEKF (core/orbit/rdekf_job.h, `ogns rdekf --model best`: JGM-3 20x20
//     + Sun/Moon, neither drag nor SRP in the filter while the truth has
//     both, sigma_rho 1.5 m, every pseudorange with equal weight, SPS +
//     Doppler initial condition), after 30 min of convergence. The dynamics
//     average the white noise but not the ionosphere's bias: RMSE <= 1.1 K_eq
//     and >= 0.8 K_iono_eq.
//     Without the ionosphere (the noise model's random part alone: what a
//     dual-frequency or corrected receiver sees) the filter must beat single
//     epochs: RMSE <= 0.6 K_eq (sqrt of the ~3x noise reduction the 10 s
//     epochs allow against the 2 min multipath and 1 h SIS correlation) and
//     below the SPS RMSE.
//  3. OGNS (core/ogns/ogns_simulation.h): coarse navigator SGP4 from a TLE
//     fitted to the first 90 min of the truth (as ogns makes TLEs for
//     satellites without one), flybys of six cities by the exact predictor,
//     the duty-cycle schedule (buffer 60 s, TTFF 180 s), the receiver
//     re-simulated with exactly those on windows (so the TTFF and fresh
//     tracking arcs come from the simulator), and the fine navigator of
//     core/ogns/rdekf_fine_navigator.h (RDEKF from the first validated SPS
//     fix of each window, as `ogns ogns-sim` runs it). Asserted: every scored flyby of
//     the truth orbit (exact predictor on it) is covered by fine states, and
//     their pooled position RMSE <= 1.25 K_eq (the filter has run only the
//     60 s buffer and the timing margin when a flyby starts, so it is still
//     near the kinematic error; 25 % for its first minutes).
// Measured figures: bench/RESULTS.md, "Simulator self-check (issue 8)".
// SimulatorSelfCheckIntegration: one day at 10 s, seed 1 (~5 s each);
// SimulatorSelfCheckSlow: the same day with seeds 7 and 42.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/flyby/target_list.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "core/ogns/duty_cycle_schedule.h"
#include "core/ogns/ogns_simulation.h"
#include "core/ogns/rdekf_fine_navigator.h"
#include "core/orbit/rdekf_job.h"
#include "core/orbit/rdekf_measurements.h"
#include "core/orbit/tle_fit.h"
#include "core/sim/mission_simulator.h"
#include "tests/core/flyby/grace_truth.h"

namespace ogns::sim {
namespace {

struct SimulatedDay {
  std::unique_ptr<MissionSimulator> sim;
  ObservationHeader header;
  std::vector<ObservationEpoch> epochs;
  std::vector<EpochTruth> truth;
};

SimulatedDay simulate(double hours, bool ionosphere, std::uint64_t seed, const std::vector<OnWindow>& on_windows = {}) {
  MissionScenario sc;  // the defaults: what `ogns simulate` writes without options
  sc.hours = hours;
  sc.truth.step_s = 10.0;  // as `ogns simulate` (--truth-step 10)
  sc.receiver.ionosphere.enabled = ionosphere;
  sc.seed = seed;
  sc.receiver.on_windows = on_windows;
  SimulatedDay d;
  d.sim = std::make_unique<MissionSimulator>(sc);
  d.sim->run([&](const ObservationEpoch& e, const EpochTruth& t) {
    d.epochs.push_back(e);
    d.truth.push_back(t);
  });
  // The header `ogns simulate` writes (the fields the readers use).
  d.header.version = 3.04;
  d.header.major_version = 3;
  d.header.types = {d.sim->observationTypes()};
  d.header.interval_s = sc.receiver.interval_s;
  d.header.time_system = ObsTimeSystem::kGps;
  if (!d.epochs.empty()) d.header.time_of_first_obs = d.epochs.front().t;
  return d;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// K_eq, K_w, K_iono_eq, K_iono_w of the header: the RMS over the epochs of
// the 3D position error of a one-epoch least-squares fix made of the
// injected errors alone.
struct ImpliedAccuracy {
  double k_eq_m = 0.0, k_w_m = 0.0, k_iono_eq_m = 0.0, k_iono_w_m = 0.0;
  double pdop_rms = 0.0, sigma_uere_m = 0.0;  // for the record: RMS PDOP, RMS of e about its epoch mean
};

ImpliedAccuracy impliedAccuracy(const SimulatedDay& d) {
  const double min_weight_elevation = SpsOptions{}.min_weight_elevation_rad;
  std::vector<double> eq, w_all, iono_eq, iono_w, pdop, dev;
  for (const EpochTruth& t : d.truth) {
    const auto n = static_cast<Eigen::Index>(t.observations.size());
    if (n < 4) continue;
    Eigen::MatrixXd g(n, 4);
    Eigen::VectorXd e(n), ei(n), w(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const SimulatedObservation& o = t.observations[static_cast<std::size_t>(i)];
      const Eigen::Vector3d los = (o.r_sat_m - t.r_antenna_itrf_m).normalized();
      g.row(i) << -los.transpose(), 1.0;
      e(i) = o.errors.codeL1();
      ei(i) = o.errors.iono_l1_m;
      // core/gnss/sps.h: sigma^2 = sigma0^2 (1/2 + 1/(2 sin^2 E)), E clamped at 5 deg.
      const double sin_e = std::sin(std::max(o.elevation_rad, min_weight_elevation));
      w(i) = 1.0 / (0.5 + 0.5 / (sin_e * sin_e));
    }
    const Eigen::Matrix4d n_eq = g.transpose() * g;
    const Eigen::Matrix4d n_w = g.transpose() * w.asDiagonal() * g;
    eq.push_back(n_eq.ldlt().solve(g.transpose() * e).head<3>().norm());
    iono_eq.push_back(n_eq.ldlt().solve(g.transpose() * ei).head<3>().norm());
    w_all.push_back(n_w.ldlt().solve(g.transpose() * w.asDiagonal() * e).head<3>().norm());
    iono_w.push_back(n_w.ldlt().solve(g.transpose() * w.asDiagonal() * ei).head<3>().norm());
    pdop.push_back(std::sqrt(n_eq.inverse().topLeftCorner<3, 3>().trace()));
    const double mean = e.mean();
    for (Eigen::Index i = 0; i < n; ++i) dev.push_back(e(i) - mean);
  }
  return {rms(eq), rms(w_all), rms(iono_eq), rms(iono_w), rms(pdop), rms(dev)};
}

struct SpsCheck {
  std::size_t epochs = 0, fixes = 0;
  double rmse_3d_m = 0.0, max_3d_m = 0.0;
};

SpsCheck runSps(const SimulatedDay& d) {
  SpsOptions opt;  // `ogns sps` defaults (best mode)
  SpsMeasurementExtractor ex(d.header);
  SpsSolver solver(d.sim->gpsStore(), opt, ex.availability(), d.sim->navHeader().gps_klobuchar);
  SpsEpoch se;
  SpsSolution sol;
  std::vector<double> err;
  SpsCheck c;
  for (std::size_t k = 0; k < d.epochs.size(); ++k) {
    ex.extract(d.epochs[k], se);
    solver.solve(se, sol);
    ++c.epochs;
    if (!sol.has_position) continue;
    ++c.fixes;
    // The fix is the antenna at the GPS time of reception (t_tag - b).
    err.push_back((sol.r_itrf_m - d.truth[k].r_antenna_itrf_m).norm());
  }
  c.rmse_3d_m = rms(err);
  c.max_3d_m = err.empty() ? 0.0 : *std::max_element(err.begin(), err.end());
  return c;
}

orbit::RdekfJobConfig rdekfConfig() {
  orbit::RdekfJobConfig c;
  // `ogns rdekf --model best`: JGM-3 20x20 + Sun/Moon, sigma_rho 1.5 m.
  c.filter = orbit::RdekfConfig::forModel(orbit::ForceModelConfig::sphericalHarmonics(20, 20).withSunMoon(), 1.5);
  c.observable = orbit::PseudorangeObservable::kC1;
  return c;
}

struct RdekfCheck {
  std::size_t states = 0;
  double rmse_3d_m = 0.0, max_3d_m = 0.0, vel_rmse_mps = 0.0;
  std::int64_t reinitialisations = 0;
};

RdekfCheck runRdekf(const SimulatedDay& d) {
  const orbit::RdekfJobResult r = orbit::runRdekfJob(d.header, d.epochs, d.sim->gpsStore(), rdekfConfig());
  RdekfCheck c;
  std::vector<double> er, ev;
  for (const orbit::RdekfOutputState& s : r.run.states) {
    // The filter's first 30 min converge from the SPS initial condition.
    if ((s.t - r.run.states.front().t).toSeconds() < 1800.0) continue;
    const StateItrf x = d.sim->truth().itrfAt(s.t);
    er.push_back((s.s.r_m - x.r_m).norm());
    ev.push_back((s.s.v_mps - x.v_mps).norm());
  }
  c.states = er.size();
  c.rmse_3d_m = rms(er);
  c.max_3d_m = er.empty() ? 0.0 : *std::max_element(er.begin(), er.end());
  c.vel_rmse_mps = rms(ev);
  c.reinitialisations = r.run.counters.reinitialisations;
  return c;
}

// The inputs of core/ogns/rdekf_fine_navigator.h, as `ogns ogns-sim` reads
// them from a file: SPS epochs and RDEKF measurement epochs (C1).
struct FineInputs {
  std::vector<SpsEpoch> sps;
  SpsAvailability availability;
  std::vector<orbit::MeasurementEpoch> epochs;
};

FineInputs fineInputs(const SimulatedDay& d) {
  FineInputs in;
  const SpsMeasurementExtractor ex(d.header);
  in.availability = ex.availability();
  orbit::MeasurementBuildOptions mo;
  mo.observable = orbit::PseudorangeObservable::kC1;
  orbit::MeasurementBuilder builder(d.header, d.sim->gpsStore(), mo);
  SpsEpoch se;
  orbit::MeasurementEpoch me;
  for (const ObservationEpoch& e : d.epochs) {
    ex.extract(e, se);
    if (!se.sats.empty()) in.sps.push_back(se);
    if (builder.build(e, me)) in.epochs.push_back(me);
  }
  return in;
}

std::vector<Target> sixCities() {
  const std::vector<Target> all = test::loadCities23();
  // Spread over latitude and longitude so that a few hours hold flybys.
  std::vector<Target> t;
  for (const char* name : {"Halifax", "Rio de Janeiro", "Mumbai", "Tokyo", "Nairobi", "Sydney"}) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const Target& x) { return x.name == name; });
    if (it != all.end()) t.push_back(*it);
  }
  return t;
}

struct OgnsCheck {
  std::size_t windows = 0, flybys = 0, covered = 0, unscored = 0;
  double duty_cycle = 0.0, pooled_pos_rmse_m = 0.0, max_pos_m = 0.0;
};

OgnsCheck runOgnsOn(const SimulatedDay& day) {
  const Instant start = day.sim->scenario().start, stop = day.sim->stop();
  // Coarse navigator: a TLE fitted to the first 90 min of the truth, epoch = start.
  std::vector<orbit::TleFitSample> samples;
  for (double s = 0.0; s <= 5400.0; s += 60.0) {
    const Instant t = start + Duration::seconds(s);
    const StateItrf x = day.sim->truth().itrfAt(t);
    samples.push_back({t, x.r_m, x.v_mps});
  }
  orbit::TleFitOptions fo;
  fo.epoch = start;
  const orbit::TleFitResult tle = orbit::fitTle(samples, fo);
  EXPECT_TRUE(tle.converged) << tle.describe();
  const Sgp4Ephemeris coarse(tle.elements, start - Duration::hours(1.0), stop + Duration::hours(1.0));
  const std::vector<Target> targets = sixCities();
  EXPECT_EQ(targets.size(), 6u);

  OgnsConfig c;
  c.start = start;
  c.stop = stop;
  c.output_step_s = 1.0;
  // A fresh TLE (core/ogns/duty_cycle_schedule.h: ~0.1 s + 0.2 s/day, 3 sigma).
  c.schedule.timing = {0.1, 0.2, 0.0, 3.0};
  c.schedule.ephemeris_epoch = start;
  c.schedule.ttff_s = day.sim->scenario().receiver.ttff_s;
  // The schedule runOgns will make (same predictor, lead and parameters),
  // to switch the simulated receiver on exactly then.
  const double lead_s = c.schedule.buffer_s + c.schedule.ttff_s + c.schedule.timing.marginAt(30.0);
  const std::vector<Pass> predicted =
      findPassesExact(coarse, targets, std::max(start - Duration::seconds(lead_s), coarse.begin()),
                      std::min(stop + Duration::seconds(lead_s), coarse.end()));
  const DutyCycleSchedule plan = buildDutyCycleSchedule(predicted, targets, start, stop, c.schedule);
  std::vector<OnWindow> on;
  for (const ReceiverWindow& w : plan.windows) on.push_back({w.gps_on, w.gps_off});
  EXPECT_FALSE(on.empty());
  const SimulatedDay windowed =
      simulate(day.sim->scenario().hours, day.sim->scenario().receiver.ionosphere.enabled, day.sim->scenario().seed, on);
  EXPECT_GT(windowed.sim->observationStats().epochs_ttff, 0);

  // Fine navigator: core/ogns/rdekf_fine_navigator.h (as `ogns ogns-sim`),
  // the self-check's RDEKF configuration, one measurement epoch per 10 s.
  const FineInputs in = fineInputs(windowed);
  RdekfFineNavigatorConfig fc;
  fc.filter = rdekfConfig().filter;
  fc.measurement_interval_s = 10.0;
  fc.grid_start = start;
  RdekfFineNavigator fine(windowed.sim->gpsStore(), in.sps, in.availability, in.epochs, fc);
  const OgnsRunResult r = runOgns(coarse, fine, windowed.sim->truth(), targets, c, tle.elements.object_name);
  EXPECT_EQ(r.schedule.windows.size(), plan.windows.size());
  OgnsCheck o;
  o.windows = r.schedule.windows.size();
  o.flybys = r.flyby_count;
  o.covered = r.covered_count;
  o.unscored = r.unscored.size();
  o.duty_cycle = r.schedule.duty_cycle;
  o.pooled_pos_rmse_m = r.pooled_pos_rmse_m;
  o.max_pos_m = r.max_pos_m;
  for (const FlybyResult& f : r.flybys) {
    EXPECT_TRUE(f.covered) << targets[f.target].name << " flyby at " << f.truth.rise.toIso8601(0) << " (window "
                           << f.window << ", fine lead " << f.fine_lead_s << " s)";
  }
  for (std::size_t k = 0; k < r.arcs.size(); ++k) EXPECT_TRUE(r.arcs[k].ok) << "window " << k << ": " << r.arcs[k].note;
  return o;
}

void selfCheck(double hours, bool ionosphere, std::uint64_t seed = 1) {
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedDay day = simulate(hours, ionosphere, seed);
  const auto t1 = std::chrono::steady_clock::now();
  ASSERT_GT(day.epochs.size(), static_cast<std::size_t>(hours * 3600.0 / 10.0 * 0.99));

  const ImpliedAccuracy k = impliedAccuracy(day);
  const SpsCheck sps = runSps(day);
  const auto t2 = std::chrono::steady_clock::now();
  const RdekfCheck rdekf = runRdekf(day);
  const auto t3 = std::chrono::steady_clock::now();
  const OgnsCheck og = runOgnsOn(day);
  const auto t4 = std::chrono::steady_clock::now();
  auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  const char* what = ionosphere ? "default" : "no iono";
  std::printf("self-check %.0f h %s: seed %llu\n", hours, what, static_cast<unsigned long long>(seed));
  std::printf("self-check %.0f h %s: implied K_eq %.3f m, K_w %.3f m, K_iono_eq %.3f m, K_iono_w %.3f m "
              "(PDOP_rms %.2f, sigma_UERE %.3f m)\n",
              hours, what, k.k_eq_m, k.k_w_m, k.k_iono_eq_m, k.k_iono_w_m, k.pdop_rms, k.sigma_uere_m);
  std::printf("self-check %.0f h %s: SPS %zu/%zu fixes, 3D RMSE %.3f m (max %.2f m)\n", hours, what, sps.fixes,
              sps.epochs, sps.rmse_3d_m, sps.max_3d_m);
  std::printf("self-check %.0f h %s: RDEKF %zu states, 3D RMSE %.3f m (max %.2f m), velocity RMSE %.4f m/s, "
              "re-initialisations %lld\n",
              hours, what, rdekf.states, rdekf.rmse_3d_m, rdekf.max_3d_m, rdekf.vel_rmse_mps,
              static_cast<long long>(rdekf.reinitialisations));
  std::printf("self-check %.0f h %s: OGNS %zu windows, duty cycle %.3f, flybys %zu covered %zu (unscored %zu), "
              "pooled RMSE %.3f m, max %.2f m\n",
              hours, what, og.windows, og.duty_cycle, og.flybys, og.covered, og.unscored, og.pooled_pos_rmse_m,
              og.max_pos_m);
  std::printf("self-check %.0f h %s: simulate %.2f s, implied + SPS %.2f s, RDEKF %.2f s, OGNS (with the "
              "re-simulation) %.2f s\n",
              hours, what, sec(t0, t1), sec(t1, t2), sec(t2, t3), sec(t3, t4));

  // 1. SPS.
  EXPECT_GT(static_cast<double>(sps.fixes), 0.99 * static_cast<double>(sps.epochs));
  EXPECT_LE(sps.rmse_3d_m, 1.1 * k.k_w_m);
  EXPECT_GE(sps.rmse_3d_m, 0.8 * k.k_iono_w_m);
  // 2. RDEKF.
  ASSERT_GT(rdekf.states, 0u);
  EXPECT_EQ(rdekf.reinitialisations, 0);
  EXPECT_LE(rdekf.rmse_3d_m, 1.1 * k.k_eq_m);
  EXPECT_GE(rdekf.rmse_3d_m, 0.8 * k.k_iono_eq_m);
  if (!ionosphere) {
    EXPECT_LE(rdekf.rmse_3d_m, 0.6 * k.k_eq_m);
    EXPECT_LT(rdekf.rmse_3d_m, sps.rmse_3d_m);
  }
  // 3. OGNS.
  EXPECT_GE(og.flybys, static_cast<std::size_t>(hours / 2.0));
  EXPECT_EQ(og.covered, og.flybys);
  EXPECT_LE(og.pooled_pos_rmse_m, 1.25 * k.k_eq_m);
}

TEST(SimulatorSelfCheckIntegration, OneDayDefaultScenario) { selfCheck(24.0, true); }
TEST(SimulatorSelfCheckIntegration, OneDayWithoutTheIonosphere) { selfCheck(24.0, false); }
// Other noise realisations of the same day. (Not longer spans: the coarse TLE
// is fitted once, to the first 90 min, and for this drag-dominated CubeSat
// its along-track timing error outgrows the 60 s buffer during the second
// day, so multi-day OGNS runs need the TLE refreshed, as operations would.)
TEST(SimulatorSelfCheckSlow, OneDayDefaultScenarioOtherSeeds) {
  for (std::uint64_t seed : {7u, 42u}) selfCheck(24.0, true, seed);
}
TEST(SimulatorSelfCheckSlow, OneDayWithoutTheIonosphereOtherSeeds) {
  for (std::uint64_t seed : {7u, 42u}) selfCheck(24.0, false, seed);
}

}  // namespace
}  // namespace ogns::sim
