// Exact flyby search from SGP4 (core/flyby/exact_predictor.h on
// core/flyby/sgp4_ephemeris.h), the workloads of issue 5:
//   BM_OneSatManyTargets/D   1 satellite (GRACE-FO 1 of 2020-12-01) x 100
//                            targets x D days (7: the target of <= 50 ms on
//                            one core; 1: the Orekit 650 ms / Brahe 142 ms
//                            anchor for 100 stations x 1 satellite x 1 day)
//   BM_Catalog/threads       the 20,348-satellite catalog of Debian rtklib
//                            (/usr/share/rtklib/TLE_20201201txt.txt) x 1
//                            target (Halifax) x 1 day (<= 5 s on 2 cores);
//                            std::thread over satellite ranges here (core/
//                            owns no threads)
//   BM_LeoPerSatelliteDay    the first 200 near-Earth satellites of that
//                            catalog x 1 site x 4 days at 0 deg, the workload
//                            Skyfield was measured on (bench/flyby_skyfield_peer.py,
//                            which selects the same satellites)
// Counters: passes found, satellites skipped (SGP4 errors), ms per
// satellite-day. Element sets are parsed outside the timed loop; SGP4
// initialisation and the whole search are inside it.
// Run: build/bench/flyby_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "ingest/tle.h"

namespace {

using namespace ogns;

const char* kCatalog = "/usr/share/rtklib/TLE_20201201txt.txt";

const std::vector<sgp4::MeanElements>& catalog() {
  static const std::vector<sgp4::MeanElements> sets = [] {
    std::vector<sgp4::MeanElements> out;
    std::ifstream f(kCatalog, std::ios::binary);
    if (!f) return out;
    std::stringstream ss;
    ss << f.rdbuf();
    for (auto& r : ingest::readTleText(kCatalog, ss.str())) out.push_back(std::move(r.elements));
    return out;
  }();
  return sets;
}

const sgp4::MeanElements* bySatnum(std::int64_t n) {
  for (const auto& e : catalog())
    if (e.catalog_number == n) return &e;
  return nullptr;
}

// 100 sites spread evenly over the globe between 75 S and 75 N (a Fibonacci
// lattice), so the searches see the mix of targets an operator has.
std::vector<Target> hundredTargets() {
  std::vector<Target> t;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < 100; ++i) {
    const double z = std::sin(75.0 * std::numbers::pi / 180.0) * (1.0 - 2.0 * (i + 0.5) / 100.0);
    const double lat = std::asin(z), lon = std::remainder(golden * i, 2.0 * std::numbers::pi);
    t.push_back({"site" + std::to_string(i), {lat, lon, 0.0}, 0.0, std::nullopt});
  }
  return t;
}

Target halifax() { return {"Halifax", Geodetic::fromDegrees(44.6488, -63.5752, 0.0), 0.0, std::nullopt}; }

const Instant kStart = Instant::fromUtc(2020, 12, 1);

void BM_OneSatManyTargets(benchmark::State& st) {
  const sgp4::MeanElements* el = bySatnum(43476);  // GRACE-FO 1
  if (!el) return st.SkipWithError("catalog absent: install Debian rtklib");
  const std::vector<Target> targets = hundredTargets();
  const double days = static_cast<double>(st.range(0));
  std::size_t passes = 0;
  for (auto _ : st) {
    const Sgp4Ephemeris eph(*el, kStart, kStart + Duration::days(days));
    passes = findPassesExact(eph, targets, kStart, kStart + Duration::days(days)).size();
    benchmark::DoNotOptimize(passes);
  }
  st.counters["passes"] = static_cast<double>(passes);
}
BENCHMARK(BM_OneSatManyTargets)->Arg(7)->Arg(1)->Unit(benchmark::kMillisecond);

// Satellites [a, b) of `sets` over one target and `days`; returns passes, counts skips.
std::size_t searchRange(const std::vector<sgp4::MeanElements>& sets, std::size_t a, std::size_t b,
                        const Target& target, double days, std::size_t& skipped) {
  std::size_t passes = 0;
  for (std::size_t i = a; i < b; ++i) {
    try {
      const Sgp4Ephemeris eph(sets[i], kStart, kStart + Duration::days(days));
      passes += findPassesExact(eph, std::span(&target, 1), kStart, kStart + Duration::days(days)).size();
    } catch (const Error&) {
      ++skipped;  // SGP4 init error or an error during the day (decay, eccentricity)
    }
  }
  return passes;
}

void BM_Catalog(benchmark::State& st) {
  const auto& sets = catalog();
  if (sets.empty()) return st.SkipWithError("catalog absent: install Debian rtklib");
  const Target target = halifax();
  const auto threads = static_cast<std::size_t>(st.range(0));
  std::size_t passes = 0, skipped = 0;
  for (auto _ : st) {
    // Interleaved satellite assignment (i % threads) balances the deep-space mix.
    std::atomic<std::size_t> total{0}, skips{0};
    auto work = [&](std::size_t k) {
      std::size_t p = 0, s = 0;
      const std::size_t chunk = 64;
      for (std::size_t a = k * chunk; a < sets.size(); a += threads * chunk) {
        p += searchRange(sets, a, std::min(a + chunk, sets.size()), target, 1.0, s);
      }
      total += p;
      skips += s;
    };
    std::vector<std::thread> pool;
    for (std::size_t k = 1; k < threads; ++k) pool.emplace_back(work, k);
    work(0);
    for (auto& t : pool) t.join();
    passes = total;
    skipped = skips;
  }
  st.counters["passes"] = static_cast<double>(passes);
  st.counters["skipped_sats"] = static_cast<double>(skipped);
  st.counters["satellites"] = static_cast<double>(sets.size());
}
BENCHMARK(BM_Catalog)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// The first 200 near-Earth satellites (mean motion > 11.25 rev/day, SGP4
// initialises), as bench/flyby_skyfield_peer.py selects them.
std::vector<sgp4::MeanElements> firstLeo(std::size_t n) {
  std::vector<sgp4::MeanElements> out;
  for (const auto& e : catalog()) {
    if (out.size() >= n) break;
    if (e.mean_motion_rev_per_day <= 11.25 || sgp4::Sgp4(e).initError() != 0) continue;
    out.push_back(e);
  }
  return out;
}

void BM_LeoPerSatelliteDay(benchmark::State& st) {
  const std::vector<sgp4::MeanElements> sets = firstLeo(200);
  if (sets.empty()) return st.SkipWithError("catalog absent: install Debian rtklib");
  const Target target = halifax();
  const double days = 4.0;
  std::size_t passes = 0, skipped = 0;
  for (auto _ : st) {
    skipped = 0;
    passes = searchRange(sets, 0, sets.size(), target, days, skipped);
    benchmark::DoNotOptimize(passes);
  }
  st.counters["passes"] = static_cast<double>(passes);
  st.counters["skipped_sats"] = static_cast<double>(skipped);
  st.counters["ms_per_sat_day"] = benchmark::Counter(static_cast<double>(sets.size()) * days * 1e-3,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
BENCHMARK(BM_LeoPerSatelliteDay)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
