// Single-frequency GRAPHIC on the simulator (issue 19 item 3, "simulator day
// with the single-frequency ionosphere: RDEKF better than SPS").
//
// The default scenario (`ogns simulate` without options: 2U CubeSat, 500 km
// SSO, zenith L1 C/A receiver with the LEO ionosphere of leo_ionosphere.h,
// TCXO with millisecond steering, seed 1), 6 h at 10 s. Three solutions,
// each compared with the simulated truth after 30 min of convergence:
//   SPS       core/gnss/sps.h with the `ogns sps` defaults (C1, Hatch 10
//             epochs, elevation weights, RAIM/FDE): the ionosphere stays in
//             every fix as a mostly radial bias;
//   RDEKF C1  `ogns rdekf --model best --observable c1` (C1 with 300 s
//             carrier smoothing, which the ionosphere's code-carrier
//             divergence limits);
//   GRAPHIC   `ogns rdekf --model best`: the file has C1 and L1 only, so the
//             recommended set-up (rdekf_recommended.h) picks GRAPHIC
//             (C1 + L1)/2 with float ambiguities per arc (rdekf_config.h).
// Asserted: GRAPHIC below SPS and below RDEKF C1, and the smoothed GRAPHIC
// below the filtered one. Tolerance source: the target is the
// ordering (GRAPHIC better than SPS); the margins are the measured figures
// (bench/RESULTS.md, "Single-frequency GRAPHIC": SPS 2.92 m, RDEKF C1
// 2.77 / 1.77 m, GRAPHIC 1.29 / 0.43 m filter / smoother on this span) with
// a third of margin.
// SimGraphicIntegration: ~5 s.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "core/orbit/rdekf_job.h"
#include "core/orbit/rdekf_recommended.h"
#include "core/sim/mission_simulator.h"

namespace ogns::sim {
namespace {

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

struct Day {
  std::unique_ptr<MissionSimulator> sim;
  ObservationHeader header;
  std::vector<ObservationEpoch> epochs;
  std::vector<EpochTruth> truth;
};

Day simulateDay(double hours) {
  MissionScenario sc;  // `ogns simulate` defaults: L1 only, ionosphere on
  sc.hours = hours;
  sc.truth.step_s = 10.0;
  Day d;
  d.sim = std::make_unique<MissionSimulator>(sc);
  d.sim->run([&](const ObservationEpoch& e, const EpochTruth& t) {
    d.epochs.push_back(e);
    d.truth.push_back(t);
  });
  d.header.version = 3.04;
  d.header.major_version = 3;
  d.header.types = {d.sim->observationTypes()};
  d.header.interval_s = sc.receiver.interval_s;
  d.header.time_system = ObsTimeSystem::kGps;
  d.header.marker_name = "OGNS-SIM 2U";
  if (!d.epochs.empty()) d.header.time_of_first_obs = d.epochs.front().t;
  return d;
}

double spsRmse(const Day& d) {
  SpsOptions opt;
  SpsMeasurementExtractor ex(d.header);
  SpsSolver solver(d.sim->gpsStore(), opt, ex.availability(), d.sim->navHeader().gps_klobuchar);
  SpsEpoch se;
  SpsSolution sol;
  std::vector<double> err;
  for (std::size_t k = 0; k < d.epochs.size(); ++k) {
    ex.extract(d.epochs[k], se);
    solver.solve(se, sol);
    if (!sol.has_position || (d.epochs[k].t - d.epochs.front().t).toSeconds() < 1800.0) continue;
    err.push_back((sol.r_itrf_m - d.truth[k].r_antenna_itrf_m).norm());
  }
  return rms(err);
}

struct RdekfFigures {
  double filter_m = 0.0, smoother_m = 0.0;
  std::int64_t clock_resets = 0;
};

RdekfFigures rdekfRmse(const Day& d, const orbit::RdekfMeasurementSetup& setup) {
  orbit::RdekfJobConfig c;
  c.filter = setup.filterConfig(orbit::ForceModelConfig::sphericalHarmonics(20, 20).withSunMoon());
  c.observable = setup.observable;
  c.carrier_smoothing = setup.carrierSmoothing();
  c.smooth = true;
  const orbit::RdekfJobResult r = orbit::runRdekfJob(d.header, d.epochs, d.sim->gpsStore(), c);
  auto pick = [&](const std::vector<orbit::RdekfOutputState>& states) {
    std::vector<double> e;
    for (const orbit::RdekfOutputState& s : states) {
      if ((s.t - states.front().t).toSeconds() < 1800.0) continue;
      e.push_back((s.s.r_m - d.sim->truth().itrfAt(s.t).r_m).norm());
    }
    return rms(e);
  };
  return {pick(r.run.states), pick(r.run.smoothed), r.run.counters.clock_resets};
}

TEST(SimGraphicIntegration, GraphicBeatsSpsAndC1UnderTheIonosphere) {
  const Day d = simulateDay(6.0);
  ASSERT_GT(d.epochs.size(), 2000u);
  const orbit::ObservationContent content = orbit::observationContent(d.header);
  ASSERT_TRUE(content.c1 && content.l1 && !content.p2);  // single frequency
  const orbit::RdekfMeasurementSetup graphic = orbit::recommendedRdekfSetup(content);
  ASSERT_EQ(graphic.observable, orbit::PseudorangeObservable::kGraphicC1);
  orbit::RdekfSetupOverrides o;
  o.observable = orbit::PseudorangeObservable::kC1;
  const orbit::RdekfMeasurementSetup c1 = orbit::recommendedRdekfSetup(content, orbit::RdekfPreset::kRecommended, o);

  const double sps = spsRmse(d);
  const RdekfFigures rc1 = rdekfRmse(d, c1);
  const RdekfFigures rg = rdekfRmse(d, graphic);
  std::printf("simulated 6 h, L1 + ionosphere, after 30 min: SPS %.3f m, RDEKF C1 %.3f / %.3f m, "
              "GRAPHIC %.3f / %.3f m (filter / smoother), %lld clock resets\n",
              sps, rc1.filter_m, rc1.smoother_m, rg.filter_m, rg.smoother_m,
              static_cast<long long>(rg.clock_resets));
  EXPECT_GT(rg.clock_resets, 0);  // the millisecond steering happened and was followed
  EXPECT_LT(rg.filter_m, 0.67 * sps);
  EXPECT_LT(rg.filter_m, 0.67 * rc1.filter_m);
  EXPECT_LT(rg.smoother_m, rg.filter_m);
  EXPECT_LT(rg.smoother_m, 0.67 * rc1.smoother_m);
}

}  // namespace
}  // namespace ogns::sim
