// The service's connections (api/database_handle.h): read() runs on pooled
// read-only WAL connections, in parallel with each other and with the
// writer, each call on one snapshot; changeToken() moves on every commit of
// any connection; a database without a file keeps its single connection.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <thread>

#include "api/database_handle.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/satellite_store.h"
#include "storage/token_store.h"

namespace ogns::api {
namespace {

using namespace std::chrono_literals;

class DatabaseHandlePool : public ::testing::Test {
 protected:
  DatabaseHandlePool()
      : path_((std::filesystem::temp_directory_path() / ("ogns_pool_" + std::to_string(getpid()) + ".db")).string()) {
    removeFiles();
    handle_ = std::make_unique<DatabaseHandle>(storage::Database::open(path_));
    handle_->openReadPool(2);
  }
  ~DatabaseHandlePool() override {
    handle_.reset();
    removeFiles();
  }
  void removeFiles() {
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + ext);
  }
  static std::int64_t countSatellites(storage::Database& db) {
    storage::Statement q = db.prepare("SELECT count(*) FROM satellites");
    q.step();
    return q.int64(0);
  }
  void addSatellite(const std::string& name) {
    handle_->with([&](storage::Database& db) {
      storage::SatelliteRecord s;
      s.name = name;
      storage::SatelliteStore(db).create(s);
    });
  }
  std::string path_;
  std::unique_ptr<DatabaseHandle> handle_;
};

TEST_F(DatabaseHandlePool, ReadsSeeWhatTheWriterCommitted) {
  EXPECT_EQ(handle_->readConnections(), 2u);
  EXPECT_EQ(handle_->read(countSatellites), 0);
  addSatellite("A");
  EXPECT_EQ(handle_->read(countSatellites), 1);
}

TEST_F(DatabaseHandlePool, ReadConnectionsRefuseWrites) {
  try {
    handle_->read([](storage::Database& db) { db.execConstant("DELETE FROM satellites"); });
    FAIL() << "a write on a read connection must fail";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDatabase);
    EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
  }
  // The connection went back to the pool in a usable state.
  for (int i = 0; i < 4; ++i) EXPECT_EQ(handle_->read(countSatellites), 0);
}

TEST_F(DatabaseHandlePool, TwoReadsRunAtOnce) {
  // Each read waits until the other has started: with one shared connection
  // (the old mutex) the second could never start and the wait times out.
  std::atomic<int> inside{0};
  auto reader = [&] {
    return handle_->read([&](storage::Database& db) {
      ++inside;
      const auto deadline = std::chrono::steady_clock::now() + 5s;
      while (inside.load() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
      return inside.load() >= 2 && countSatellites(db) == 0;
    });
  };
  auto a = std::async(std::launch::async, reader);
  auto b = std::async(std::launch::async, reader);
  EXPECT_TRUE(a.get());
  EXPECT_TRUE(b.get());
}

TEST_F(DatabaseHandlePool, ReadsAreNotQueuedBehindTheWriter) {
  std::promise<void> release;
  std::promise<void> holding;
  auto writer = std::async(std::launch::async, [&] {
    handle_->with([&](storage::Database& db) {
      db.transaction([&] {
        storage::SatelliteRecord s;
        s.name = "IN-FLIGHT";
        storage::SatelliteStore(db).create(s);
        holding.set_value();
        release.get_future().wait();
      });
    });
  });
  holding.get_future().wait();
  // The writer holds its mutex inside an open write transaction: a read
  // still answers, and sees the last committed state (no IN-FLIGHT row).
  auto r = std::async(std::launch::async, [&] { return handle_->read(countSatellites); });
  const bool answered = r.wait_for(5s) == std::future_status::ready;
  release.set_value();
  writer.get();
  ASSERT_TRUE(answered) << "a read waited for the writer";
  EXPECT_EQ(r.get(), 0);
  EXPECT_EQ(handle_->read(countSatellites), 1);
}

TEST_F(DatabaseHandlePool, OneReadSeesOneSnapshot) {
  const auto counts = handle_->read([&](storage::Database& db) {
    const std::int64_t before = countSatellites(db);
    addSatellite("DURING");  // committed by the writer between the two queries
    return std::make_pair(before, countSatellites(db));
  });
  EXPECT_EQ(counts.first, 0);
  EXPECT_EQ(counts.second, 0);
  EXPECT_EQ(handle_->read(countSatellites), 1);
}

TEST_F(DatabaseHandlePool, ChangeTokenMovesOnEveryCommitOfAnyConnection) {
  const storage::ChangeToken t0 = handle_->changeToken();
  EXPECT_EQ(handle_->changeToken(), t0);  // nothing written
  handle_->read(countSatellites);
  EXPECT_EQ(handle_->changeToken(), t0);  // reads change nothing
  addSatellite("A");                      // the writer
  const storage::ChangeToken t1 = handle_->changeToken();
  EXPECT_FALSE(t1 == t0);
  {
    storage::Database other = storage::Database::open(path_);  // another connection (ogns ingest, an upload)
    storage::SatelliteRecord s;
    s.name = "B";
    storage::SatelliteStore(other).create(s);
  }
  const storage::ChangeToken t2 = handle_->changeToken();
  EXPECT_FALSE(t2 == t1);
  EXPECT_EQ(handle_->changeToken(), t2);
}

TEST(DatabaseHandleMemory, NoFileMeansOneConnection) {
  DatabaseHandle h(storage::Database::open(":memory:"));
  h.openReadPool(4);
  EXPECT_EQ(h.readConnections(), 0u);
  h.with([](storage::Database& db) { db.execConstant("CREATE TABLE t (x INTEGER)"); });
  // read() is the writer: it sees the in-memory table, and the token still moves on its writes.
  const storage::ChangeToken t0 = h.changeToken();
  h.read([](storage::Database& db) { db.execConstant("INSERT INTO t VALUES (1)"); });
  EXPECT_FALSE(h.changeToken() == t0);
}

// Through the service: the cache answers from any connection's content.
TEST(ServiceReadPool, CachedAnswersFollowWritesOfOtherConnections) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("ogns_pool_svc_" + std::to_string(getpid()) + ".db")).string();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
  {
    Service svc(ServiceConfig{path, 3}, storage::Database::open(path), std::chrono::system_clock::now());
    EXPECT_EQ(svc.context().db->readConnections(), 3u);
    const std::string token = svc.context().db->with(
        [](storage::Database& db) { return storage::TokenStore(db).create("v", storage::Role::kViewer).secret; });
    Request r;
    r.method = "GET";
    r.path = "/v1/schedules";
    r.headers["authorization"] = "Bearer " + token;
    r.query["satellite"] = "LATE";
    // No satellite LATE yet: 404, not cached (only 200s are).
    EXPECT_EQ(svc.handle(r).status, 404);
    {
      storage::Database other = storage::Database::open(path);
      storage::SatelliteRecord s;
      s.name = "LATE";
      storage::SatelliteStore(other).create(s);
    }
    const Response a = svc.handle(r);
    EXPECT_EQ(a.status, 200) << a.body;
    EXPECT_EQ(svc.handle(r).body, a.body);
    EXPECT_EQ(svc.context().cache.stats().hits, 1u);
  }
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}

}  // namespace
}  // namespace ogns::api
