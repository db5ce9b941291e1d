// `ogns simulate` as the demo and a mission designer run it: the four files
// of a simulated day, read by our own ingest (`ogns ingest`, every file
// accepted), by RTKLIB's rnx2rtkp (a solution at every epoch), and the same
// seed giving the same bytes; operator errors that say how to fix them.
// The accuracy self-check (SPS, RDEKF, OGNS on a simulated day) is in
// cmd_simulate_selfcheck_test.cpp.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "storage/database.h"
#include "storage/satellite_store.h"
#include "tests/support/test_data.h"

namespace {

namespace fs = std::filesystem;

struct CmdRun {
  int status = -1;
  std::string out;
};

CmdRun run(const std::string& cmd) {
  CmdRun r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string ogns() {
  const char* bin_dir = std::getenv("OGNS_BINARY_DIR");
  return std::string(bin_dir ? bin_dir : "build") + "/server/ogns";
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

class CmdSimulateIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(ogns())) GTEST_SKIP() << "ogns binary absent: " << ogns();
    dir_ = fs::temp_directory_path() /
           ("ogns_cmd_simulate_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  CmdRun simulate(const std::string& sub, const std::string& args) {
    return run(ogns() + " simulate -q --out " + (dir_ / sub).string() + " " + args);
  }
  fs::path dir_;
};

TEST_F(CmdSimulateIntegration, WritesFourFilesAndScenario) {
  const CmdRun r = run(ogns() + " simulate --json --hours 2 --out " + (dir_ / "a").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  for (const char* f : {"truth.sp3", "gps.rnx", "obs.rnx", "scenario.json"}) EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["satellite"]["orbit_source"], "sun-synchronous");
  EXPECT_NEAR(j["satellite"]["design"]["inclination_deg"].get<double>(), 97.40, 0.01);
  EXPECT_EQ(j["gps"]["satellites"], 24);
  EXPECT_EQ(j["statistics"]["epochs"], 2 * 360 + 1);
  EXPECT_EQ(j["statistics"]["epochs_written"], 2 * 360 + 1);
  EXPECT_GE(j["statistics"]["satellites_min"].get<int>(), 4);
  // scenario.json on disk is what --json printed (minus out_dir).
  nlohmann::json disk = nlohmann::json::parse(slurp(dir_ / "a" / "scenario.json"));
  nlohmann::json printed = j;
  printed.erase("out_dir");
  EXPECT_EQ(disk, printed);
}

// Same seed => byte-identical files (the creation dates are the scenario
// start, every random process is seeded); another seed changes the
// observations but not the truth orbit (no randomness in the dynamics).
TEST_F(CmdSimulateIntegration, SameSeedSameBytes) {
  ASSERT_EQ(simulate("a", "--hours 1 --seed 7 --dual-frequency").status, 0);
  ASSERT_EQ(simulate("b", "--hours 1 --seed 7 --dual-frequency").status, 0);
  ASSERT_EQ(simulate("c", "--hours 1 --seed 8 --dual-frequency").status, 0);
  for (const char* f : {"truth.sp3", "gps.rnx", "obs.rnx", "scenario.json"}) {
    const std::string a = slurp(dir_ / "a" / f);
    EXPECT_GT(a.size(), 1000u) << f;
    EXPECT_TRUE(a == slurp(dir_ / "b" / f)) << f << " differs between two runs with the same seed";
  }
  EXPECT_NE(slurp(dir_ / "a" / "obs.rnx"), slurp(dir_ / "c" / "obs.rnx"));
}

// Our ingest accepts every file: `ogns ingest --db X.db --satellite NAME
// DIR/*` (observation and truth files belong to a registered satellite: the
// simulated one is registered under its MARKER NAME first).
TEST_F(CmdSimulateIntegration, OgnsIngestAcceptsEveryFile) {
  ASSERT_EQ(simulate("a", "--hours 1").status, 0);
  const fs::path d = dir_ / "a";
  const std::string db = (dir_ / "x.db").string();
  {
    ogns::storage::Database database = ogns::storage::Database::open(db);
    ogns::storage::SatelliteRecord s;
    s.name = "OGNS-SIM 2U";
    ogns::storage::SatelliteStore(database).create(s);
  }
  const CmdRun r = run(ogns() + " ingest --json --quiet --db " + db + " --satellite 'OGNS-SIM 2U' " +
                       (d / "truth.sp3").string() + " " + (d / "gps.rnx").string() + " " + (d / "obs.rnx").string() +
                       " " + (d / "scenario.json").string());
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  ASSERT_TRUE(j.is_array()) << r.out;
  ASSERT_EQ(j.size(), 4u) << r.out;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j[k]["outcome"], "ingested") << j[k].dump(2);
}

// RTKLIB reads the simulated files: rnx2rtkp (settings of
// ../shared/tools/rtklib-spp.sh: single point, broadcast, L1 C/A, no
// ionosphere or troposphere model, mask 0) gives a solution at every epoch.
TEST_F(CmdSimulateIntegration, RtklibSolvesEveryEpoch) {
  OGNS_REQUIRE_FILE("/usr/bin/rnx2rtkp", "rtklib");
  ASSERT_EQ(simulate("a", "--hours 1").status, 0);
  const fs::path d = dir_ / "a";
  std::ofstream(dir_ / "spp.conf") << "pos1-posmode=single\npos1-frequency=l1\npos1-soltype=forward\npos1-elmask=0\n"
                                      "pos1-ionoopt=off\npos1-tropopt=off\npos1-sateph=brdc\npos1-navsys=1\n"
                                      "out-solformat=xyz\nout-timesys=gpst\nout-timeform=tow\nout-timendec=6\n";
  const fs::path pos = dir_ / "rtk.pos";
  const CmdRun r = run("/usr/bin/rnx2rtkp -k " + (dir_ / "spp.conf").string() + " -o " + pos.string() + " " +
                       (d / "obs.rnx").string() + " " + (d / "gps.rnx").string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(pos);
  std::string line;
  int sols = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '%') ++sols;
  EXPECT_EQ(sols, 361);
  const CmdRun e = run(ogns() + " eval --json --truth " + (d / "truth.sp3").string() + " --solution " + pos.string());
  ASSERT_EQ(e.status, 0) << e.out;
  const nlohmann::json j = nlohmann::json::parse(e.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << e.out;
  std::printf("RTKLIB L1 on the simulated hour: pos RMSE %.2f m over %d epochs\n", j["pos_rmse_m"].get<double>(),
              j["epochs"].get<int>());
  EXPECT_EQ(j["epochs"], 361);
  EXPECT_LT(j["pos_rmse_m"].get<double>(), 30.0);  // L1 without ionosphere model: metres, not kilometres
}

TEST_F(CmdSimulateIntegration, ErrorsSayHowToFixThem) {
  CmdRun r = simulate("a", "--elements 6878,0.001,97");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("7 comma-separated values"), std::string::npos) << r.out;
  std::ofstream(dir_ / "w.csv") << "on,off\n2025-03-20T10:00:00Z,2025-03-20T09:00:00Z\n";
  r = simulate("a", "--schedule " + (dir_ / "w.csv").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("w.csv:2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("off must be after on"), std::string::npos) << r.out;
  r = run(ogns() + " simulate --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("ogns simulate --out demo/"), std::string::npos) << r.out;
}

}  // namespace
