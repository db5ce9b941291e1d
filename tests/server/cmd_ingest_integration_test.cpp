// `ogns ingest` as an operator runs it: the text and --json output, the same
// file twice (prints the earlier id, exit 0), a malformed file (its error
// with file:line, exit 1, nothing stored), an observation file of an
// unregistered satellite (says how to tell it), and --help with an example.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "storage/database.h"
#include "storage/satellite_store.h"
#include "tests/support/test_data.h"

namespace {

namespace fs = std::filesystem;

struct CmdRun {
  int status = -1;
  std::string out;
};

CmdRun runOgns(const std::string& args) {
  const char* bin_dir = std::getenv("OGNS_BINARY_DIR");
  const std::string bin = std::string(bin_dir ? bin_dir : "build") + "/server/ogns";
  CmdRun r;
  if (!fs::exists(bin)) return r;
  FILE* p = popen((bin + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

class CmdIngestIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* bin_dir = std::getenv("OGNS_BINARY_DIR");
    if (!bin_dir || !fs::exists(std::string(bin_dir) + "/server/ogns")) GTEST_SKIP() << "ogns binary not found";
    dir_ = fs::temp_directory_path() /
           ("ogns_cmd_ingest_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "var" / "ogns.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  void registerGraceA() {
    ogns::storage::Database db = ogns::storage::Database::open(db_);
    ogns::storage::SatelliteRecord s;
    s.name = "GRACE-A";
    ogns::storage::SatelliteStore(db).create(s);
  }
  fs::path dir_;
  std::string db_;
};

TEST_F(CmdIngestIntegration, TextOutputSameFileTwiceAndJson) {
  fs::create_directories(fs::path(db_).parent_path());
  registerGraceA();
  const std::string obs = ogns::test::testData("obs/graa_head.07o");
  const CmdRun a = runOgns("ingest --db " + db_ + " " + obs);
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_NE(a.out.find("ingested as file 1: RINEX 2.10 observation, 20 records"), std::string::npos) << a.out;
  const CmdRun b = runOgns("ingest --db " + db_ + " " + obs);
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_NE(b.out.find("already ingested as file 1"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("nothing changed"), std::string::npos) << b.out;

  const CmdRun j = runOgns("ingest --json --db " + db_ + " " + obs + " " + ogns::test::testData("obs/graa_head.07d"));
  ASSERT_EQ(j.status, 0) << j.out;
  const nlohmann::json arr = nlohmann::json::parse(j.out);
  ASSERT_EQ(arr.size(), 2u);
  EXPECT_EQ(arr[0]["outcome"], "already_ingested");
  EXPECT_EQ(arr[0]["file"]["id"], 1);
  EXPECT_EQ(arr[1]["outcome"], "ingested");
  EXPECT_EQ(arr[1]["file"]["format"], "crinex");
  EXPECT_EQ(arr[1]["file"]["counts"]["epochs_duplicate"], 20);
  EXPECT_EQ(arr[1]["path"], ogns::test::testData("obs/graa_head.07d"));
}

TEST_F(CmdIngestIntegration, FailuresSayWhereAndHowAndExitOne) {
  const std::string bad = ogns::test::testData("malformed/nav/bad_number.10n");
  const CmdRun r = runOgns("ingest --db " + db_ + " " + bad);  // also creates var/ and the database
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("failed (recorded as file 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad + ":"), std::string::npos) << r.out;  // file:line:column: field: message
  EXPECT_NE(r.out.find("1 of 1 file(s) failed"), std::string::npos) << r.out;

  const CmdRun u = runOgns("ingest --db " + db_ + " " + ogns::test::testData("obs/graa_head.07o"));
  EXPECT_EQ(u.status, 1);
  EXPECT_NE(u.out.find("MARKER NAME is 'GRACE A'"), std::string::npos) << u.out;
  EXPECT_NE(u.out.find("--satellite"), std::string::npos) << u.out;
  const CmdRun m = runOgns("ingest --db " + db_ + " /nonexistent/file.07o");
  EXPECT_NE(m.status, 0);
  EXPECT_NE(m.out.find("nonexistent"), std::string::npos) << m.out;

  ogns::storage::Database db = ogns::storage::Database::open(db_);
  ogns::storage::Statement q = db.prepare("SELECT count(*) FROM input_files WHERE status = 'ingested'");
  q.step();
  EXPECT_EQ(q.int64(0), 0);
}

TEST_F(CmdIngestIntegration, HelpTeachesWithAnExample) {
  const CmdRun h = runOgns("ingest --help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("Example: ogns ingest"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("--satellite"), std::string::npos);
  EXPECT_NE(h.out.find("--json"), std::string::npos);
}

}  // namespace
