// Cost of single-point positioning (core/gnss/sps) on the real GRACE-A day:
// the 8,640 epochs are read once into memory, then each benchmark iteration
// runs a fresh solver over the whole day (best mode with iono-free
// smoothing, RAIM/FDE and TDCP velocity; thesis mode; best mode without
// RAIM and velocity), so file reading is not in the figure (the whole-
// process comparison with RTKLIB, reading included, is bench/sps_peer.sh).
// Results in bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "ingest/rinex_nav.h"
#include "ingest/rinex_obs_reader.h"

namespace {

const std::string kDir = std::string(OGNS_SHARED_DATA_DIR) + "/grace-a-2007-080/";

struct Day {
  ogns::BroadcastEphemerisStore store{[] {
    ogns::BroadcastStoreOptions o;
    o.fit_margin_s = 60.0;
    return o;
  }()};
  std::optional<ogns::KlobucharCoefficients> klob;
  std::vector<ogns::SpsEpoch> epochs;
  ogns::SpsAvailability avail;
  std::size_t sat_epochs = 0;
  Day() {
    const ogns::ingest::NavFile nav = ogns::ingest::readNavigationFile(kDir + "brdc0800.07n.gz");
    store.add(nav.gps);
    store.rejectInconsistent();
    klob = nav.gps_klobuchar;
    auto reader = ogns::ingest::RinexObsReader::open(kDir + "graa0800.07o.gz");
    const ogns::SpsMeasurementExtractor ex(reader.header());
    avail = ex.availability();
    ogns::ObservationEpoch ep;
    while (reader.next(ep)) {
      epochs.emplace_back();
      ex.extract(ep, epochs.back());
      sat_epochs += epochs.back().sats.size();
    }
  }
};

Day& day() {
  static Day d;
  return d;
}

void runDay(benchmark::State& st, const ogns::SpsOptions& opt) {
  Day& d = day();
  ogns::SpsSolution sol;
  for (auto _ : st) {
    ogns::SpsSolver solver(d.store, opt, d.avail, d.klob);
    std::int64_t fixes = 0;
    for (const ogns::SpsEpoch& ep : d.epochs) fixes += solver.solve(ep, sol) ? 1 : 0;
    benchmark::DoNotOptimize(fixes);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * d.epochs.size()));
  st.counters["epochs"] = static_cast<double>(d.epochs.size());
  st.counters["sat_epochs"] = static_cast<double>(d.sat_epochs);
}

void BM_SpsBestDay(benchmark::State& st) { runDay(st, ogns::SpsOptions{}); }

void BM_SpsBestDayNoRaimNoVelocity(benchmark::State& st) {
  ogns::SpsOptions o;
  o.raim.enabled = false;
  o.velocity = ogns::VelocityMethod::kNone;
  runDay(st, o);
}

void BM_SpsThesisDay(benchmark::State& st) {
  ogns::SpsOptions o;
  o.mode = ogns::SpsMode::kThesis;
  runDay(st, o);
}

BENCHMARK(BM_SpsBestDay)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpsBestDayNoRaimNoVelocity)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpsThesisDay)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
