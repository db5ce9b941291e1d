// Speed of the sequential attitude estimators (core/attitude): one day of 1 Hz
// telemetry (86,400 samples: magnetometer, five CSS of seed 001's layout,
// gyro) through the MEKF with the smoother's record, then the RTS smoother
// (issue 14 budget: <= 0.1 s on one core for both), and the GT-1 EKF.
// The telemetry is synthesised once outside the timed loop (a constant-rate
// tumble on a circular ISS orbit, dipole field, cylindrical shadow).
// Timed region of the MEKF / smoother benchmarks: the estimators only. The
// reference vectors (model field, Sun, shadow) are inputs, precomputed once,
// as the attitude job computes them before the filter (attitude_job.h); their
// cost is measured separately below (BM_JobReferenceVectorsHour*).
// Results: bench/RESULTS.md, section "attitude estimators". Nothing is asserted.
//
//   build/bench/attitude_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <utility>

#include "core/attitude/attitude_job.h"
#include "core/attitude/environment.h"
#include "core/attitude/gt1_ekf.h"
#include "core/attitude/igrf.h"
#include "core/attitude/mekf.h"
#include "core/attitude/mekf_smoother.h"

namespace {

using namespace ogns;
using namespace ogns::attitude;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Day {
  std::vector<TelemetrySample> samples;
  std::vector<ReferenceVectors> refs;
};

const Day& day() {
  static const Day d = [] {
    Day out;
    constexpr double kMu = 3.986004418e14, kRe = 6378137.0, a = 6790.76e3;
    const double n = std::sqrt(kMu / (a * a * a)), inc = 51.96 * kDeg, raan = 125.8 * kDeg;
    const Eigen::Vector3d P(std::cos(raan), std::sin(raan), 0.0);
    const Eigen::Vector3d Q(-std::sin(raan) * std::cos(inc), std::cos(raan) * std::cos(inc), std::sin(inc));
    const Eigen::Vector3d sun = Eigen::Vector3d(0.77, 0.58, 0.25).normalized();
    const Eigen::Vector3d m(0.16, 0.0, -0.99);
    const Eigen::Vector3d w(1.2 * kDeg, -1.0 * kDeg, 1.2 * kDeg), bias(0.005, -0.003, 0.007);
    const auto css = istsat1CoarseSunSensors();
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, 1.0);
    Quaternion q = Quaternion::Identity();
    const Instant t0 = Instant::fromGpsSeconds(1.4e9);
    for (int k = 0; k < 86400; ++k) {
      ReferenceVectors r;
      r.t = t0 + Duration::seconds(k);
      const double u = n * k;
      r.r_N = a * (std::cos(u) * P + std::sin(u) * Q);
      const Eigen::Vector3d uh = r.r_N.normalized();
      r.B_N = 3e-5 * std::pow(6371.2e3 / a, 3) * (3.0 * m.dot(uh) * uh - m);
      r.s_sun_N = sun;
      const double along = r.r_N.dot(sun);
      r.sunlit_fraction = (along < 0.0 && (r.r_N - along * sun).norm() < kRe) ? 0.0 : 1.0;
      TelemetrySample s;
      s.t = r.t;
      const Eigen::Matrix3d A = dcm(q);
      s.B_meas_B = A * r.B_N + 200e-9 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      s.omega_meas_B = w + bias + 1.745e-4 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      for (const auto& c : css) s.css.push_back(std::max(0.0, cssOutput(c, A * sun, r.sunlit_fraction) + 0.005 * g(rng)));
      out.samples.push_back(s);
      out.refs.push_back(r);
      q = propagate(q, w, 1.0);
    }
    return out;
  }();
  return d;
}

MekfConfig config() {
  MagnetometerModel mag;
  mag.noise_sigma_T = 200e-9;
  GyroModel gyro;
  gyro.sigma_arw = 1.745e-4;
  gyro.sigma_rrw = 2e-6;
  auto css = istsat1CoarseSunSensors();
  for (auto& c : css) c.noise_sigma = 0.005;
  MekfConfig cfg = MekfConfig::fromSensorModels(css, mag, gyro);
  cfg.store_for_smoother = true;
  return cfg;
}

void BM_MekfDay(benchmark::State& st) {
  const Day& d = day();
  MekfConfig cfg = config();
  cfg.store_for_smoother = false;
  for (auto _ : st) benchmark::DoNotOptimize(runMekf(d.samples, d.refs, cfg));
}
BENCHMARK(BM_MekfDay)->Unit(benchmark::kMillisecond);

void BM_MekfWithSmootherRecordDay(benchmark::State& st) {
  const Day& d = day();
  const MekfConfig cfg = config();
  for (auto _ : st) benchmark::DoNotOptimize(runMekf(d.samples, d.refs, cfg));
}
BENCHMARK(BM_MekfWithSmootherRecordDay)->Unit(benchmark::kMillisecond);

void BM_SmootherOnlyDay(benchmark::State& st) {
  const Day& d = day();
  const MekfResult r = runMekf(d.samples, d.refs, config());
  for (auto _ : st) benchmark::DoNotOptimize(smoothMekf(r));
}
BENCHMARK(BM_SmootherOnlyDay)->Unit(benchmark::kMillisecond);

void BM_MekfPlusSmootherDay(benchmark::State& st) {
  const Day& d = day();
  const MekfConfig cfg = config();
  for (auto _ : st) {
    MekfResult r = runMekf(d.samples, d.refs, cfg);
    benchmark::DoNotOptimize(smoothMekf(std::move(r)));
  }
}
BENCHMARK(BM_MekfPlusSmootherDay)->Unit(benchmark::kMillisecond);

void BM_Gt1EkfDay(benchmark::State& st) {
  const Day& d = day();
  Gt1EkfConfig cfg;
  cfg.css = config().css;
  for (auto _ : st) benchmark::DoNotOptimize(runGt1Ekf(d.samples, d.refs, cfg));
}
BENCHMARK(BM_Gt1EkfDay)->Unit(benchmark::kMillisecond);

// The attitude job's reference vectors (attitude_job.h referenceVectorsAt)
// over one hour at 1 Hz: per-sample ERFA (eraC2t06a + eraEpv00) against the
// held-Q path the job uses (Q and the Sun from 10-minute knots). Field: an
// axial dipole (the IGRF sum, ~1 us, is not what differs).
IgrfModel dipoleModel() {
  IgrfCoefficients c;
  for (double y : {2020.0, 2025.0}) {
    IgrfCoefficients::Epoch e;
    e.year = y;
    e.g_nt[IgrfCoefficients::index(1, 0)] = -30000.0;
    c.epochs.push_back(e);
  }
  return IgrfModel(c);
}

template <bool kHeldQ>
void BM_JobReferenceVectorsHour(benchmark::State& st) {
  static const IgrfModel igrf = dipoleModel();
  AttitudeEnvironment env;
  env.igrf = &igrf;
  const Instant t0 = Instant::fromUtc(2025, 3, 20, 12, 0, 0.0);
  for (auto _ : st) {
    EnvironmentKnots knots(t0);
    for (int k = 0; k < 3600; ++k) {
      const Instant t = t0 + Duration::seconds(k);
      StateItrf s;
      const double u = 1.1e-3 * k;
      s.r_m = 6.9e6 * Eigen::Vector3d(std::cos(u), 0.6 * std::sin(u), 0.8 * std::sin(u));
      if constexpr (kHeldQ) {
        benchmark::DoNotOptimize(referenceVectorsAt(t, s, env, knots));
      } else {
        benchmark::DoNotOptimize(referenceVectorsAt(t, s, env));
      }
    }
  }
}
BENCHMARK(BM_JobReferenceVectorsHour<false>)->Name("BM_JobReferenceVectorsHourExactErfa")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JobReferenceVectorsHour<true>)->Name("BM_JobReferenceVectorsHourHeldQ")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
