// Crash safety of the ingest: `ogns ingest` on the GRACE-A observation day
// (8,640 epochs) runs as a child process and is killed with SIGKILL at
// random points (seeded; 20 runs spread over the whole ingest, from process
// start to after the commit). After every kill the database must open,
// pass PRAGMA integrity_check and the ogns invariants (storage/maintenance:
// no ingested row without its completed archive, no data without an
// ingested file, archive checksums), hold the file completely or not at all
// (never a partial row), keep the file ingested before, and take the file
// again: re-ingest succeeds (or says it is already there) with exactly one
// copy of the 8,640 epochs.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "api/ingest_pipeline.h"
#include "storage/database.h"
#include "storage/maintenance.h"
#include "storage/satellite_store.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;

std::string ognsBinary() {
  const char* dir = std::getenv("OGNS_BINARY_DIR");
  return dir ? std::string(dir) + "/server/ogns" : std::string();
}

pid_t spawnIngest(const std::string& bin, const std::string& db, const std::string& file) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execl(bin.c_str(), "ogns", "ingest", "--quiet", "--db", db.c_str(), file.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Exit status of a child run to its end.
int runIngest(const std::string& bin, const std::string& db, const std::string& file) {
  const pid_t pid = spawnIngest(bin, db, file);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::int64_t count(storage::Database& db, const char* sql) {
  storage::Statement q = db.prepare(sql);
  q.step();
  return q.int64(0);
}

TEST(IngestCrashIntegration, SigkillAtRandomPointsNeverLeavesAPartialFile) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz");
  const std::string bin = ognsBinary();
  if (bin.empty() || !fs::exists(bin)) GTEST_SKIP() << "ogns binary not found (OGNS_BINARY_DIR unset: run through ctest)";
  const std::string obs = ogns::test::sharedData("grace-a-2007-080/graa0800.07o.gz");
  const std::string nav = ogns::test::sharedData("grace-a-2007-080/brdc0800.07n.gz");
  const fs::path dir = fs::temp_directory_path() / ("ogns_crash_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  // The database every run starts from: migrated, GRACE-A registered, the
  // day's navigation file already ingested (it must survive every crash).
  const std::string tmpl = (dir / "template.db").string();
  std::int64_t nav_records = 0;
  {
    storage::Database db = storage::Database::open(tmpl);
    storage::SatelliteRecord s;
    s.name = "GRACE-A";
    storage::SatelliteStore(db).create(s);
    nav_records = api::ingestFile(db, nav).file.record_count;
    db.execConstant("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  ASSERT_GT(nav_records, 0);

  // How long an uninterrupted ingest takes here (the kill points are spread over it).
  const std::string probe = (dir / "probe.db").string();
  fs::copy_file(tmpl, probe);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(runIngest(bin, probe, obs), 0);
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937 rng(20070321);
  // Kill points: 3 right after start, 14 inside the probe's duration
  // (0.9 x: a loaded machine can make the probe slower than the runs), 3
  // around and after its end (to land after the commit). With the earlier
  // single 0..1.15 x spread a loaded run once had only 9 of 20 kills land.
  std::uniform_real_distribution<double> during(0.0, 0.9 * full_s), late(0.9 * full_s, 1.3 * full_s);
  int killed = 0, completed_before_kill = 0, empty_after = 0, complete_after = 0;
  const int kRuns = 20;
  for (int run = 0; run < kRuns; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const std::string db_path = (dir / ("run" + std::to_string(run) + ".db")).string();
    fs::copy_file(tmpl, db_path);
    // A few kills right after start (opening, hashing), the rest anywhere.
    const double delay = run < 3 ? 0.002 * run : (run < 17 ? during(rng) : late(rng));
    const pid_t pid = spawnIngest(bin, db_path, obs);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) {
      ++killed;
    } else {
      ++completed_before_kill;
    }

    {
      storage::Database db = storage::Database::open(db_path);  // opens (and recovers the WAL)
      const storage::CheckReport r = storage::checkDatabase(db);
      ASSERT_TRUE(r.ok()) << r.problems[0];
      const std::int64_t files = count(db, "SELECT count(*) FROM input_files WHERE format = 'rinex_obs'");
      const std::int64_t epochs = count(db, "SELECT count(*) FROM obs_epochs");
      // All or nothing: no row without its 8,640 epochs, no epoch without its row.
      ASSERT_TRUE((files == 0 && epochs == 0) || (files == 1 && epochs == 8640)) << files << " rows, " << epochs << " epochs";
      (files == 0 ? empty_after : complete_after)++;
      ASSERT_EQ(count(db, "SELECT count(*) FROM gps_ephemerides"), nav_records);
    }
    // Re-ingest: succeeds (exit 0: ingested, or already ingested when the killed run had committed).
    ASSERT_EQ(runIngest(bin, db_path, obs), 0);
    {
      storage::Database db = storage::Database::open(db_path);
      EXPECT_EQ(count(db, "SELECT count(*) FROM input_files WHERE format = 'rinex_obs' AND status = 'ingested'"), 1);
      EXPECT_EQ(count(db, "SELECT count(*) FROM obs_epochs"), 8640);
      EXPECT_TRUE(storage::checkDatabase(db).ok());
    }
    fs::remove(db_path);
    fs::remove(db_path + "-wal");
    fs::remove(db_path + "-shm");
  }
  // The seeded kill points must really have interrupted ingests, and some late enough to land after the commit.
  std::printf("[ crash runs ] %d killed, %d finished first; afterwards %d without the file, %d with it complete "
              "(uninterrupted ingest %.2f s)\n", killed, completed_before_kill, empty_after, complete_after, full_s);
  EXPECT_GE(killed, kRuns / 2);
  EXPECT_GE(empty_after, 3);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ogns::server
