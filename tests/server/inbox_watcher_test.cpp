// server/inbox_watcher: a file is taken only when complete (slow writer,
// .part convention, moved in), many files dropped at once are each ingested
// exactly once, failures land in failed/ with their error beside them, a
// file whose ingest committed before a crash is moved to done/ once, and a
// bad inbox is refused naming its key.

#include "server/inbox_watcher.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "api/ingest_pipeline.h"
#include "core/error.h"
#include "nlohmann/json.hpp"
#include "storage/database.h"
#include "tests/server/inbox_omm_fixture.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct InboxFixture : ::testing::Test {
  fs::path dir;
  std::unique_ptr<api::DatabaseHandle> db;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("ogns_inbox_" + std::to_string(getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir / "in");
    db = std::make_unique<api::DatabaseHandle>(storage::Database::open((dir / "t.db").string()));
  }
  void TearDown() override {
    db.reset();
    fs::remove_all(dir);
  }
  std::int64_t count(const char* sql) {
    return db->with([&](storage::Database& d) {
      storage::Statement q = d.prepare(sql);
      q.step();
      return q.int64(0);
    });
  }
  void write(const fs::path& p, const std::string& text) {
    std::ofstream o(p, std::ios::binary);
    o << text;
  }
  std::vector<std::string> names(const fs::path& d) {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file()) n.push_back(e.path().filename().string());
    std::sort(n.begin(), n.end());
    return n;
  }
};

TEST_F(InboxFixture, SlowlyWrittenFileIsTakenOnlyWhenComplete) {
  api::InboxConfig cfg{.path = (dir / "in").string(), .satellite = std::nullopt, .stable_s = 0.4, .rescan_s = 1.0};
  InboxWatcher w(*db, {cfg});
  const std::string text = test::ommArray(100000001, 40);
  const fs::path p = dir / "in" / "gp.json";
  // Written in 8 pieces, 150 ms apart (1.05 s in all, > 2x the stable
  // period): each scan in between must leave it alone. Taken early it would
  // fail (truncated JSON) and land in failed/.
  const std::size_t piece = text.size() / 8 + 1;
  std::ofstream o(p, std::ios::binary);
  for (std::size_t off = 0; off < text.size(); off += piece) {
    o << text.substr(off, piece);
    o.flush();
    EXPECT_TRUE(w.scanOnce().empty()) << "taken at byte " << off;
    std::this_thread::sleep_for(150ms);
    EXPECT_TRUE(w.scanOnce().empty()) << "taken at byte " << off;
  }
  o.close();
  EXPECT_TRUE(w.scanOnce().empty());  // just finished: not stable yet
  std::this_thread::sleep_for(500ms);
  const auto taken = w.scanOnce();
  ASSERT_EQ(taken.size(), 1u);
  EXPECT_EQ(taken[0].outcome, "ingested") << taken[0].error;
  EXPECT_EQ(names(dir / "in" / "done"), std::vector<std::string>{"gp.json"});
  EXPECT_TRUE(names(dir / "in" / "failed").empty());
  EXPECT_EQ(count("SELECT count(*) FROM element_sets"), 40);
  EXPECT_EQ(count("SELECT count(*) FROM input_files WHERE received_by LIKE 'inbox:%' AND status = 'ingested'"), 1);
}

TEST_F(InboxFixture, PartFilesWaitAndAFileMovedInIsTakenAtOnce) {
  api::InboxConfig cfg{.path = (dir / "in").string(), .satellite = std::nullopt, .stable_s = 30.0, .rescan_s = 0.1};
  InboxWatcher w(*db, {cfg});
  w.start();
  write(dir / "in" / "a.json.part", test::ommArray(1000, 3));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(w.filesTaken(), 0u);
  // The writer's rename: inotify IN_MOVED_TO says the file is whole (the
  // 30 s stable period does not apply).
  fs::rename(dir / "in" / "a.json.part", dir / "in" / "a.json");
  for (int i = 0; i < 100 && w.filesTaken() == 0; ++i) std::this_thread::sleep_for(20ms);
  w.stop();
  EXPECT_EQ(w.filesTaken(), 1u);
  EXPECT_EQ(names(dir / "in" / "done"), std::vector<std::string>{"a.json"});
}

TEST_F(InboxFixture, HundredFilesDroppedAtOnceAreEachIngestedOnce) {
  api::InboxConfig cfg{.path = (dir / "in").string(), .satellite = std::nullopt, .stable_s = 0.2, .rescan_s = 0.5};
  InboxWatcher w(*db, {cfg});
  w.start();
  for (int i = 0; i < 100; ++i) {
    const fs::path tmp = dir / ("f" + std::to_string(i) + ".json");
    write(tmp, test::ommArray(200000 + i * 10, 5));
    fs::rename(tmp, dir / "in" / tmp.filename());  // same file system: one rename each
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (w.filesTaken() < 100 && std::chrono::steady_clock::now() - t0 < 30s) std::this_thread::sleep_for(20ms);
  std::this_thread::sleep_for(300ms);  // nothing more may come
  w.stop();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("100 files ingested through the inbox in %.2f s\n", s);
  EXPECT_EQ(w.filesTaken(), 100u);
  EXPECT_EQ(names(dir / "in" / "done").size(), 100u);
  EXPECT_TRUE(names(dir / "in" / "failed").empty());
  EXPECT_TRUE(names(dir / "in").empty());
  EXPECT_EQ(count("SELECT count(*) FROM input_files"), 100);  // no failed attempt, no second row
  EXPECT_EQ(count("SELECT count(*) FROM input_files WHERE status = 'ingested'"), 100);
  EXPECT_EQ(count("SELECT count(*) FROM element_sets"), 500);
}

TEST_F(InboxFixture, FailuresGoToFailedWithTheirErrorBeside) {
  api::InboxConfig cfg{.path = (dir / "in").string(), .satellite = std::nullopt, .stable_s = 0.0, .rescan_s = 1.0};
  InboxWatcher w(*db, {cfg});
  // Two element sets, the second with an inclination of 200 deg.
  std::string text = test::ommArray(5, 2);
  text.replace(text.rfind("\"INCLINATION\":97.5"), 18, "\"INCLINATION\":200.0");
  write(dir / "in" / "bad.json", text);
  const auto t = w.scanOnce();
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].outcome, "failed");
  EXPECT_EQ(names(dir / "in" / "failed"), (std::vector<std::string>{"bad.json", "bad.json.error.json"}));
  std::ifstream in(dir / "in" / "failed" / "bad.json.error.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["outcome"], "failed");
  const std::string where = j["error"]["where"];
  EXPECT_NE(where.find("bad.json"), std::string::npos) << where;
  EXPECT_NE(where.find("INCLINATION"), std::string::npos) << where;
  // The same name failing again does not overwrite the first.
  write(dir / "in" / "bad.json", "not a format\n");
  ASSERT_EQ(w.scanOnce().size(), 1u);
  EXPECT_TRUE(fs::exists(dir / "in" / "failed" / "bad.json.1"));
  EXPECT_TRUE(fs::exists(dir / "in" / "failed" / "bad.json.1.error.json"));
}

TEST_F(InboxFixture, AFileCommittedBeforeACrashIsMovedToDoneOnce) {
  // The crash window: the ingest committed, the rename did not happen.
  const fs::path p = dir / "in" / "x.json";
  write(p, test::ommArray(300000, 4));
  const auto first = db->with([&](storage::Database& d) { return api::ingestFile(d, p.string(), {}); });
  ASSERT_EQ(first.outcome, api::IngestOutcome::kIngested);
  api::InboxConfig cfg{.path = (dir / "in").string(), .satellite = std::nullopt, .stable_s = 0.0, .rescan_s = 1.0};
  InboxWatcher w(*db, {cfg});  // the restart
  const auto t = w.scanOnce();
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].outcome, "already_ingested");
  EXPECT_EQ(t[0].file_id, first.file.id);
  EXPECT_EQ(names(dir / "in" / "done"), std::vector<std::string>{"x.json"});
  EXPECT_TRUE(w.scanOnce().empty());
  EXPECT_EQ(count("SELECT count(*) FROM input_files"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM element_sets"), 4);
}

TEST_F(InboxFixture, ABadInboxIsRefusedNamingItsKey) {
  write(dir / "plain-file", "x");
  for (const fs::path& p : {dir / "missing", dir / "plain-file"}) {
    try {
      InboxWatcher w(*db, {api::InboxConfig{.path = (dir / "in").string()}, api::InboxConfig{.path = p.string()}});
      FAIL() << p;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_EQ(e.context().field, "inboxes[1].path");
    }
  }
  if (geteuid() != 0) {  // root reads everything
    fs::create_directories(dir / "locked");
    fs::permissions(dir / "locked", fs::perms::none);
    EXPECT_THROW(InboxWatcher(*db, {api::InboxConfig{.path = (dir / "locked").string()}}), Error);
    fs::permissions(dir / "locked", fs::perms::owner_all);
  }
}

}  // namespace
}  // namespace ogns::server
