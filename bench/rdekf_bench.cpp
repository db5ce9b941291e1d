// RDEKF speed on the GRACE-A day (../shared/data/grace-a-2007-080): a whole
// day at 1 s steps with 10 s measurements, the measurement building
// (Algorithm 3.1 for every epoch), single prediction and update steps.
// Results (medians of repetitions on a shared machine) go to
// bench/RESULTS.md; nothing here asserts a time.
//
//   build/bench/rdekf_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <random>

#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/orbit/rdekf_measurements.h"
#include "core/orbit/rdekf_run.h"
#include "ingest/rinex_nav.h"
#include "ingest/rinex_obs_reader.h"
#include "ingest/sp3.h"

namespace {

using namespace ogns;
using namespace ogns::orbit;

const std::string kDir = std::string(OGNS_SHARED_DATA_DIR) + "/grace-a-2007-080/";

struct Day {
  std::unique_ptr<BroadcastEphemerisStore> store;
  ObservationHeader header;
  std::vector<ObservationEpoch> raw;
  std::vector<MeasurementEpoch> c1;
  std::vector<MeasurementEpoch> iono_free;
  InitialCondition ic;
  ArcFrame frame;
  Instant start, stop;
  bool ok = false;
};

const Day& day() {
  static const Day d = [] {
    Day out;
    if (!std::filesystem::exists(kDir + "graa0800.07o.gz")) return out;
    BroadcastStoreOptions so;
    so.fit_margin_s = 60.0;
    out.store = std::make_unique<BroadcastEphemerisStore>(so);
    out.store->add(ingest::readNavigationFile(kDir + "brdc0800.07n.gz").gps);
    out.store->rejectInconsistent();
    auto reader = ingest::RinexObsReader::open(kDir + "graa0800.07o.gz");
    out.header = reader.header();
    ObservationEpoch ep;
    while (reader.next(ep)) {
      if (ep.hasObservations()) out.raw.push_back(ep);
    }
    MeasurementBuildOptions c1;
    MeasurementBuilder b1(out.header, *out.store, c1);
    MeasurementBuildOptions iff;
    iff.observable = PseudorangeObservable::kIonoFreeP1P2;
    MeasurementBuilder b2(out.header, *out.store, iff);
    for (const ObservationEpoch& e : out.raw) {
      MeasurementEpoch m;
      if (b1.build(e, m)) out.c1.push_back(m);
      if (b2.build(e, m)) out.iono_free.push_back(m);
    }
    out.start = out.c1.front().t;
    out.stop = out.c1.back().t;
    out.frame = ArcFrame(out.start, EarthOrientation{});
    // Truth at the start (JPL SP3) + 10 m / 0.1 m/s, as the tests do.
    const ingest::Sp3File truth = ingest::readSp3File(kDir + "GRAA_07_080.sp3.gz");
    const SatelliteId leo{GnssSystem::kLeo, 9};
    StateItrf s = truth.orbit.at(leo, out.start);
    s.r_m += Eigen::Vector3d(5.77, -5.77, 5.77);
    s.v_mps += Eigen::Vector3d(-0.0577, 0.0577, 0.0577);
    out.ic = initialFromState(out.start, s, 0.0, 10.0, 0.1, 3e5, 0.0, 300.0);
    out.ok = true;
    return out;
  }();
  return d;
}

void runDay(benchmark::State& state, const RdekfConfig& config, bool iono_free, bool smooth, double smoothing_s) {
  const Day& d = day();
  if (!d.ok) {
    state.SkipWithError("shared data absent (../shared/data/grace-a-2007-080)");
    return;
  }
  RdekfRunOptions o;
  o.start = d.start;
  o.stop = d.stop;
  o.smooth = smooth;
  if (smoothing_s > 0.0) {
    CarrierSmoothingConfig cc;
    cc.window_s = smoothing_s;
    o.carrier_smoothing = cc;
  }
  const std::vector<MeasurementEpoch>& epochs = iono_free ? d.iono_free : d.c1;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const RdekfRunResult r = runRdekf(config, d.frame, epochs, MeasurementSchedule::everyEpoch(), d.ic, o);
    steps = r.counters.steps;
    benchmark::DoNotOptimize(r.states.back().s.r_m.x());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

// The speed criterion: 24 h, 1 s steps, 10 s C1 measurements, TBJ2 (thesis set-up).
void BM_RdekfDayTbj2C1(benchmark::State& state) {
  runDay(state, RdekfConfig::forModel(ForceModelConfig::twoBodyJ2(), 1.5), false, false, 0.0);
}
BENCHMARK(BM_RdekfDayTbj2C1)->Unit(benchmark::kMillisecond)->Iterations(3);

// The same with the ionosphere-free, carrier-smoothed observable and the antenna offset.
void BM_RdekfDayTbj2IfSmoothed(benchmark::State& state) {
  RdekfConfig c = RdekfConfig::forModel(ForceModelConfig::twoBodyJ2(), 2.0);
  c.antenna_up_m = 0.45;
  runDay(state, c, true, false, 300.0);
}
BENCHMARK(BM_RdekfDayTbj2IfSmoothed)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RdekfDayTbj2VariationalStm(benchmark::State& state) {
  RdekfConfig c = RdekfConfig::forModel(ForceModelConfig::twoBodyJ2(), 1.5);
  c.stm = StmMethod::kVariational;
  runDay(state, c, false, false, 0.0);
}
BENCHMARK(BM_RdekfDayTbj2VariationalStm)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RdekfDayBestIfSmoothed(benchmark::State& state) {
  RdekfConfig c = RdekfConfig::forModel(ForceModelConfig::sphericalHarmonics(20, 20).withSunMoon(), 2.0);
  c.antenna_up_m = 0.45;
  runDay(state, c, true, false, 300.0);
}
BENCHMARK(BM_RdekfDayBestIfSmoothed)->Unit(benchmark::kMillisecond)->Iterations(1);

// Forward filter + RTS smoother over the day (TBJ2).
void BM_RdekfDayTbj2WithSmoother(benchmark::State& state) {
  runDay(state, RdekfConfig::forModel(ForceModelConfig::twoBodyJ2(), 1.5), false, true, 0.0);
}
BENCHMARK(BM_RdekfDayTbj2WithSmoother)->Unit(benchmark::kMillisecond)->Iterations(1);

// Algorithm 3.1 and observable selection for the 8,640 epochs of the day.
void BM_MeasurementBuildDayC1(benchmark::State& state) {
  const Day& d = day();
  if (!d.ok) {
    state.SkipWithError("shared data absent");
    return;
  }
  for (auto _ : state) {
    MeasurementBuilder b(d.header, *d.store, MeasurementBuildOptions{});
    MeasurementEpoch m;
    std::size_t n = 0;
    for (const ObservationEpoch& e : d.raw) n += b.build(e, m) ? m.pseudoranges.size() : 0;
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_MeasurementBuildDayC1)->Unit(benchmark::kMillisecond)->Iterations(3);

// One 1 s prediction step (RK4 + Taylor STM + frame Jacobians + P = Phi P Phi^T + Q).
void BM_RdekfPredictStepTbj2(benchmark::State& state) {
  const Day& d = day();
  if (!d.ok) {
    state.SkipWithError("shared data absent");
    return;
  }
  Rdekf f(RdekfConfig::forModel(ForceModelConfig::twoBodyJ2()), d.frame);
  f.initialize(0.0, d.ic.x, d.ic.p);
  for (auto _ : state) {
    f.predictStep(1.0);
    benchmark::DoNotOptimize(f.state()[0]);
  }
}
BENCHMARK(BM_RdekfPredictStepTbj2);

// One measurement update with the day's first epoch (re-initialised each time).
void BM_RdekfUpdateEpoch(benchmark::State& state) {
  const Day& d = day();
  if (!d.ok) {
    state.SkipWithError("shared data absent");
    return;
  }
  Rdekf f(RdekfConfig::forModel(ForceModelConfig::twoBodyJ2()), d.frame);
  const MeasurementEpoch& e = d.c1[1];
  f.initialize(0.0, d.ic.x, d.ic.p);
  f.predictTo(d.frame.tau(e.t));
  const RdekfVector x = f.state();
  const RdekfMatrix p = f.covariance();
  const double tau = f.tau();
  for (auto _ : state) {
    f.initialize(tau, x, p);
    const UpdateResult r = f.update(e);
    benchmark::DoNotOptimize(r.nis);
  }
  state.counters["satellites"] = static_cast<double>(e.pseudoranges.size());
}
BENCHMARK(BM_RdekfUpdateEpoch);

}  // namespace

BENCHMARK_MAIN();
