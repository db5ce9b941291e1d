// Bulk speed of the system of record (issue 6), on a database file in /tmp
// with the production settings (WAL, synchronous=FULL: one fsync per file):
//   BM_IngestTleCatalog        the 20,348-TLE catalog, whole pipeline (hash,
//                              detect, parse, insert, gzip archive, commit)
//   BM_IngestGraceADay         graa0800.07o.gz, 8,640 epochs, the same
//   BM_ReadGraceADay           one day of one satellite read back and decoded
//                              into ObservationEpoch (what SPS/RDEKF consume)
// and what the settings and choices cost, measured rather than argued:
//   .../archive_level:6        zlib level 6 instead of 1 for non-gzip input
//   .../cache_64MiB            PRAGMA cache_size = 64 MiB instead of 2 MB
//   .../sync_normal            synchronous=NORMAL instead of FULL
// plus the floors: BM_ParseTleCatalogOnly, BM_ParseGraceADayOnly (the readers
// alone, no database). Each iteration starts from a fresh migrated database
// (not timed). Results: bench/RESULTS.md, section "Storage".
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "api/ingest_pipeline.h"
#include "ingest/rinex_obs_reader.h"
#include "ingest/tle.h"
#include "storage/database.h"
#include "storage/observation_store.h"
#include "storage/satellite_store.h"

namespace {

namespace fs = std::filesystem;
using ogns::storage::Database;

const std::string kGraceDay = std::string(OGNS_SHARED_DATA_DIR) + "/grace-a-2007-080/graa0800.07o.gz";
const std::string kTleCatalog = "/usr/share/rtklib/TLE_20201201txt.txt";

struct Variant {
  int archive_level = 1;
  bool big_cache = false;
  bool sync_normal = false;
};

std::string freshDb(const char* tag) {
  const fs::path p = fs::temp_directory_path() / (std::string("ogns_storage_bench_") + tag + ".db");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p.string() + ext);
  Database db = Database::open(p.string());
  ogns::storage::SatelliteRecord s;
  s.name = "GRACE-A";
  ogns::storage::SatelliteStore(db).create(s);
  return p.string();
}

void ingest(benchmark::State& st, const std::string& file, const char* tag, Variant v, std::int64_t expected) {
  if (!fs::exists(file)) {
    st.SkipWithError(("missing " + file).c_str());
    return;
  }
  for (auto _ : st) {
    st.PauseTiming();
    const std::string path = freshDb(tag);
    st.ResumeTiming();
    Database db = Database::open(path);
    if (v.big_cache) db.execConstant("PRAGMA cache_size = -65536");
    if (v.sync_normal) db.execConstant("PRAGMA synchronous = NORMAL");
    ogns::api::IngestOptions o;
    o.archive_gzip_level = v.archive_level;
    const auto r = ogns::api::ingestFile(db, file, o);
    if (r.file.record_count != expected) {
      st.SkipWithError(("unexpected record count " + std::to_string(r.file.record_count)).c_str());
      return;
    }
  }
  st.counters["records"] = static_cast<double>(expected);
}

void BM_IngestTleCatalog(benchmark::State& st) { ingest(st, kTleCatalog, "tle", {}, 20348); }
void BM_IngestTleCatalog_archive_level6(benchmark::State& st) { ingest(st, kTleCatalog, "tle", {.archive_level = 6}, 20348); }
void BM_IngestTleCatalog_cache_64MiB(benchmark::State& st) { ingest(st, kTleCatalog, "tle", {.big_cache = true}, 20348); }
void BM_IngestTleCatalog_sync_normal(benchmark::State& st) { ingest(st, kTleCatalog, "tle", {.sync_normal = true}, 20348); }
void BM_IngestGraceADay(benchmark::State& st) { ingest(st, kGraceDay, "obs", {}, 8640); }
void BM_IngestGraceADay_cache_64MiB(benchmark::State& st) { ingest(st, kGraceDay, "obs", {.big_cache = true}, 8640); }
void BM_IngestGraceADay_sync_normal(benchmark::State& st) { ingest(st, kGraceDay, "obs", {.sync_normal = true}, 8640); }

void BM_ReadGraceADay(benchmark::State& st) {
  if (!fs::exists(kGraceDay)) {
    st.SkipWithError("missing GRACE-A day");
    return;
  }
  const std::string path = freshDb("read");
  Database db = Database::open(path);
  ogns::api::ingestFile(db, kGraceDay);
  const auto t0 = ogns::Instant::fromUtc(2007, 3, 20);
  const auto t1 = ogns::Instant::fromUtc(2007, 3, 22);
  std::size_t epochs = 0;
  for (auto _ : st) {
    const ogns::storage::ObservationWindow w = ogns::storage::ObservationStore(db).readWindow(1, t0, t1);
    epochs = w.epochs.size();
    benchmark::DoNotOptimize(w.epochs.data());
  }
  st.counters["epochs"] = static_cast<double>(epochs);
}

// Streaming form: one reused ObservationEpoch (no vector of 8,640 epochs).
void BM_ReadGraceADayStreaming(benchmark::State& st) {
  if (!fs::exists(kGraceDay)) {
    st.SkipWithError("missing GRACE-A day");
    return;
  }
  const std::string path = freshDb("read2");
  Database db = Database::open(path);
  ogns::api::ingestFile(db, kGraceDay);
  const auto t0 = ogns::Instant::fromUtc(2007, 3, 20);
  const auto t1 = ogns::Instant::fromUtc(2007, 3, 22);
  std::size_t n = 0;
  for (auto _ : st) {
    n = 0;
    ogns::storage::ObservationStore(db).forEachEpoch(
        1, t0, t1, [&](const ogns::ObservationEpoch& ep, const ogns::storage::ObsTypeSet&, std::int64_t) {
          n += ep.size();
        });
    benchmark::DoNotOptimize(n);
  }
  st.counters["satellite_epochs"] = static_cast<double>(n);
}

void BM_ParseTleCatalogOnly(benchmark::State& st) {
  if (!fs::exists(kTleCatalog)) {
    st.SkipWithError("missing catalog");
    return;
  }
  for (auto _ : st) benchmark::DoNotOptimize(ogns::ingest::readTleFile(kTleCatalog).size());
}

void BM_ParseGraceADayOnly(benchmark::State& st) {
  if (!fs::exists(kGraceDay)) {
    st.SkipWithError("missing GRACE-A day");
    return;
  }
  for (auto _ : st) {
    auto r = ogns::ingest::RinexObsReader::open(kGraceDay);
    ogns::ObservationEpoch ep;
    std::size_t n = 0;
    while (r.next(ep)) ++n;
    benchmark::DoNotOptimize(n);
  }
}

BENCHMARK(BM_IngestTleCatalog)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IngestTleCatalog_archive_level6)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IngestTleCatalog_cache_64MiB)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IngestTleCatalog_sync_normal)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IngestGraceADay)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IngestGraceADay_cache_64MiB)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IngestGraceADay_sync_normal)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadGraceADay)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadGraceADayStreaming)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParseTleCatalogOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParseGraceADayOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
