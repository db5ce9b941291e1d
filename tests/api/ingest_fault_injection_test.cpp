// Failure injection: disk full, I/O errors and a held write lock during an
// ingest, through a fault-injecting SQLite VFS (tests/storage/fault_vfs.h).
// Each must give a typed Error(kDatabase) whose message says what happened
// and what to do, and leave a database that opens, passes the integrity
// check and our invariants, holds the file either completely or not at all,
// and ingests it once the fault is gone.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "tests/support/test_database.h"
#include "api/ingest_pipeline.h"
#include "core/error.h"
#include "storage/maintenance.h"
#include "storage/satellite_store.h"
#include "tests/storage/fault_vfs.h"
#include "tests/support/test_data.h"

namespace ogns::api {
namespace {

namespace fs = std::filesystem;
using storage::Database;
using test::FaultVfs;

class IngestFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    OGNS_SKIP_ON_POSTGRES("faults are injected through a SQLite VFS");
    FaultVfs::install();
    FaultVfs::state().clear();
    dir_ = fs::temp_directory_path() /
           ("ogns_faults_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "ogns.db").string();
    Database db = Database::open(path_);
    storage::SatelliteRecord s;
    s.name = "GRACE-A";
    storage::SatelliteStore(db).create(s);
  }
  void TearDown() override {
    FaultVfs::state().clear();
    fs::remove_all(dir_);
  }
  Database openFaulty(int busy_ms = 5000) {
    storage::OpenOptions o;
    o.vfs = FaultVfs::kName;
    o.busy_timeout_ms = busy_ms;
    return Database::open(path_, o);
  }
  // After the fault: a fresh connection on the real VFS sees a sound database.
  void expectSoundAndAllOrNothing(std::int64_t expected_epochs) {
    Database db = Database::open(path_);
    const storage::CheckReport r = storage::checkDatabase(db);
    EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems[0]);
    storage::Statement q = db.prepare(
        "SELECT (SELECT count(*) FROM input_files WHERE status = 'ingested'), (SELECT count(*) FROM obs_epochs)");
    q.step();
    const std::int64_t files = q.int64(0), epochs = q.int64(1);
    EXPECT_TRUE((files == 0 && epochs == 0) || (files == 1 && epochs == expected_epochs))
        << files << " files, " << epochs << " epochs";
    // With the fault gone the file goes in (or is already in).
    const IngestResult again = ingestFile(db, file_);
    EXPECT_NE(again.outcome, IngestOutcome::kFailed);
    storage::Statement n = db.prepare("SELECT count(*) FROM obs_epochs");
    n.step();
    EXPECT_EQ(n.int64(0), expected_epochs);
    EXPECT_TRUE(storage::checkDatabase(db).ok());
  }

  fs::path dir_;
  std::string path_;
  std::string file_ = ogns::test::testData("obs/graa_head.07o");
};

TEST_F(IngestFaults, DiskFullMidIngestIsAClearErrorAndLeavesNothing) {
  // The GRACE-A day writes ~10 MB of pages; run out after 1 MB, mid-file.
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  file_ = ogns::test::sharedData("grace-a-2007-080/graa0800.07o.gz");
  {
    Database db = openFaulty();
    FaultVfs::state().write_budget = 1 << 20;
    try {
      ingestFile(db, file_);
      FAIL() << "the ingest should have hit the full disk";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kDatabase);
      const std::string m = e.what();
      EXPECT_NE(m.find("disk full"), std::string::npos) << m;
      EXPECT_NE(m.find("free space"), std::string::npos) << m;
      EXPECT_NE(m.find("nothing of this operation was committed"), std::string::npos) << m;
      EXPECT_NE(m.find("SQLITE_FULL"), std::string::npos) << m;
    }
    EXPECT_GT(FaultVfs::state().injected.load(), 0);
    FaultVfs::state().clear();
  }
  expectSoundAndAllOrNothing(8640);
}

TEST_F(IngestFaults, FsyncFailureAtCommitIsAnIoErrorAndTheFileIsAllOrNothing) {
  {
    Database db = openFaulty();
    FaultVfs::state().fail_sync = true;
    try {
      ingestFile(db, file_);
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kDatabase);
      const std::string m = e.what();
      EXPECT_NE(m.find("I/O error (SQLITE_IOERR_FSYNC)"), std::string::npos) << m;
      EXPECT_NE(m.find("check the disk"), std::string::npos) << m;
    }
    FaultVfs::state().clear();
  }
  expectSoundAndAllOrNothing(20);
}

TEST_F(IngestFaults, ReadErrorIsAnIoError) {
  Database db = openFaulty();
  db.execConstant("PRAGMA cache_size = 0");  // make reads reach the file
  FaultVfs::state().fail_read = true;
  try {
    ingestFile(db, file_);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDatabase);
    EXPECT_NE(std::string(e.what()).find("I/O error"), std::string::npos) << e.what();
  }
  FaultVfs::state().clear();
  expectSoundAndAllOrNothing(20);
}

TEST_F(IngestFaults, AHeldWriteLockIsDatabaseBusyAfterTheTimeout) {
  Database holder = Database::open(path_);
  holder.execConstant("BEGIN IMMEDIATE");
  Database db = openFaulty(300);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    ingestFile(db, file_);
    FAIL();
  } catch (const Error& e) {
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(e.code(), ErrorCode::kDatabase);
    const std::string m = e.what();
    EXPECT_NE(m.find("database busy"), std::string::npos) << m;
    EXPECT_NE(m.find("another connection"), std::string::npos) << m;
    EXPECT_GE(waited, 0.25);  // it waited for the busy timeout before giving up
  }
  holder.execConstant("ROLLBACK");
  EXPECT_EQ(ingestFile(db, file_).outcome, IngestOutcome::kIngested);
  EXPECT_TRUE(storage::checkDatabase(db).ok());
}

TEST_F(IngestFaults, AReadOnlyDatabaseSaysSo) {
  storage::OpenOptions o;
  o.read_only = true;
  Database db = Database::open(path_, o);
  try {
    ingestFile(db, file_);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDatabase);
    EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ogns::api
