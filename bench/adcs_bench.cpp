// Speed of the closed-loop ADCS simulation (issue 15 "Done when": 7 orbits at
// a 0.5 s control step with every disturbance <= 1 s on one core).
//
//   BM_AdcsSevenOrbitsLoop         the loop alone (simulateAdcs) over a
//                                  prebuilt seed-001 environment: 7 ISS orbits,
//                                  0.5 s period (~80 000 periods x 5 RK4 steps),
//                                  PD pointing, gravity gradient, residual
//                                  dipole, aerodynamic (arg 0: fixed r_cp,
//                                  1: Eq. 3.12a moving r_cp), SRP; arg 2: ogns's
//                                  tuned loop with the least-squares dipole
//                                  estimate, 3: the same with the MEKF on
//                                  simulated sensors in the loop.
//   BM_AdcsSevenOrbitsEndToEnd     the same including building the environment
//                                  (orbit, IGRF-14 degree 13, Sun, shadow at
//                                  every 0.5 s sample) -- what `ogns adcs-sim`
//                                  would pay.
//   BM_SlewTables11                the seed-000 slew run (20 deg there-and-back,
//                                  10 ms step, ~8 000 steps x 4 RK4).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/adcs/adcs_simulator.h"
#include "core/adcs/slew_controller.h"
#include "core/attitude/rigid_body.h"
#include "ingest/igrf_coefficients_reader.h"
#include "tests/support/adcs_environment.h"

namespace {

using namespace ogns;

const attitude::IgrfModel* igrf() {
  static const attitude::IgrfModel* m = [] {
    try {
      return new attitude::IgrfModel(
          ingest::readIgrfCoefficients(std::string(std::getenv("OGNS_SHARED_DATA") ? std::getenv("OGNS_SHARED_DATA") : OGNS_SHARED_DATA_DIR) + "/igrf/igrf14coeffs.txt"));
    } catch (...) {
      return static_cast<attitude::IgrfModel*>(nullptr);
    }
  }();
  return m;
}

// variant 0: the seed's PD (default gains), fixed r_cp; 1: Eq. 3.12a moving
// r_cp; 2: ogns's tuned loop (nadir-only PD 7e-8/2e-5, least-squares dipole
// estimate), truth estimator; 3: the same with the MEKF on simulated sensors.
adcs::AdcsScenario scenario(const test::AdcsEnvironment& E, std::int64_t variant) {
  const bool moving_cp = variant == 1;
  adcs::AdcsScenario sc;
  sc.inertia_B = attitude::istsat1InertiaStowed();
  sc.residual_dipole_B = Eigen::Vector3d(0.005, 0.0, 0.0);
  sc.start_in_pointing = true;
  sc.q0_BN = attitude::quaternionFromRotationVector(Eigen::Vector3d(0.2, -0.3, 0.4)) *
             adcs::lvlhAttitude(E.env[0].r_N, E.env[0].v_N);
  sc.omega0_BN_B = Eigen::Vector3d(1, 1, -1).normalized() * (3.14159265358979323846 / 180.0);
  sc.aero.moving_cp_eq312a = moving_cp;
  if (variant >= 2) {
    sc.pd_nadir_only = true;
    sc.pd_gains = {7e-8, 2e-5};
    sc.dipole_estimator = adcs::DipoleEstimatorKind::kLeastSquares;
  }
  if (variant == 3) sc.estimator = adcs::AttitudeEstimatorKind::kMekf;
  return sc;
}

void BM_AdcsSevenOrbitsLoop(benchmark::State& st) {
  if (igrf() == nullptr) { st.SkipWithError("igrf/igrf14coeffs.txt absent (set OGNS_SHARED_DATA)"); return; }
  static const test::AdcsEnvironment E = test::seed001Environment(*igrf(), 7.0, 0.5);
  const adcs::AdcsScenario sc = scenario(E, st.range(0));
  for (auto _ : st) {
    const adcs::AdcsResult r = adcs::simulateAdcs(sc, E.env, E.orbital_period_s, adcs::valladoDensity);
    benchmark::DoNotOptimize(r.summary.mean_power_W);
  }
  st.counters["periods"] = static_cast<double>(E.env.size());
}
BENCHMARK(BM_AdcsSevenOrbitsLoop)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_AdcsSevenOrbitsEndToEnd(benchmark::State& st) {
  if (igrf() == nullptr) { st.SkipWithError("igrf/igrf14coeffs.txt absent (set OGNS_SHARED_DATA)"); return; }
  adcs::AdcsSummary s;
  for (auto _ : st) {
    const test::AdcsEnvironment E = test::seed001Environment(*igrf(), 7.0, 0.5);
    s = adcs::simulateAdcs(scenario(E, 0), E.env, E.orbital_period_s, adcs::valladoDensity).summary;
    benchmark::ClobberMemory();
  }
  std::fprintf(stderr, "run: E %.4g J peak %.4g W mean %.4f mW, within 20 deg %.4f, within 10 deg %.4f\n", s.total_energy_J, s.peak_power_W,
               1e3 * s.mean_power_W, s.within20_after_first_orbit, s.within10_after_first_orbit);
}
BENCHMARK(BM_AdcsSevenOrbitsEndToEnd)->Unit(benchmark::kMillisecond)->Iterations(2);

// End to end with the environment built at 5 s and interpolated to the 0.5 s
// control period (interpolateEnvironment). Printed: the run's mean power and
// share within 20 deg, to compare with the direct table (BM_..EndToEnd).
void BM_AdcsSevenOrbitsEndToEndInterpolated(benchmark::State& st) {
  if (igrf() == nullptr) { st.SkipWithError("igrf/igrf14coeffs.txt absent (set OGNS_SHARED_DATA)"); return; }
  adcs::AdcsSummary s;
  for (auto _ : st) {
    test::AdcsEnvironment E = test::seed001Environment(*igrf(), 7.0, 5.0);
    E.env = adcs::interpolateEnvironment(E.env, 10);
    s = adcs::simulateAdcs(scenario(E, 0), E.env, E.orbital_period_s, adcs::valladoDensity).summary;
    benchmark::ClobberMemory();
  }
  std::fprintf(stderr, "run: E %.4g J peak %.4g W mean %.4f mW, within 20 deg %.4f, within 10 deg %.4f\n", s.total_energy_J, s.peak_power_W,
               1e3 * s.mean_power_W, s.within20_after_first_orbit, s.within10_after_first_orbit);
}
BENCHMARK(BM_AdcsSevenOrbitsEndToEndInterpolated)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SlewTables11(benchmark::State& st) {
  const adcs::SlewReference ref = adcs::slewTrajectoryEq516({});
  adcs::SlewRunOptions o;
  o.delay_samples = 4;
  for (auto _ : st) {
    const adcs::SlewRunResult r = adcs::simulateSlewP(adcs::SlewPlant{}, ref, o);
    benchmark::DoNotOptimize(r.max_error_rad);
  }
}
BENCHMARK(BM_SlewTables11)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
