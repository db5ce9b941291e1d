// `ogns inspect --json` on the shared observation files: the counts it
// prints match independent counts taken with grep/awk on the files (the
// commands are in the comments), the format comes from the content, and
// navigation, SP3 and clock files are counted the same way.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/support/test_data.h"

namespace {

struct CmdRun {
  int status = -1;
  std::string out;
};

CmdRun runOgns(const std::string& args) {
  const char* bin_dir = std::getenv("OGNS_BINARY_DIR");
  const std::string bin = std::string(bin_dir ? bin_dir : "build") + "/server/ogns";
  CmdRun r;
  if (!std::filesystem::exists(bin)) return r;
  const std::string cmd = bin + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  r.status = pclose(p);
  return r;
}

nlohmann::json inspectJson(const std::string& path) {
  const CmdRun r = runOgns("inspect --json --no-progress '" + path + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  return nlohmann::json::parse(r.out, nullptr, false);
}

TEST(CmdInspectIntegration, GraceAObservationDay) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  const auto j = inspectJson(ogns::test::sharedData("grace-a-2007-080/graa0800.07o.gz"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["format"], "rinex_obs");
  EXPECT_EQ(j["gzip"], true);
  // zcat graa0800.07o.gz | grep -c '^ 07  3 21' -> 8640
  EXPECT_EQ(j["records"]["epochs"], 8640);
  // zcat graa0800.07o.gz | awk 'NR>23 && !/^ 07  3 21/' | wc -l -> 71922
  EXPECT_EQ(j["records"]["satellite_epochs"], 71922);
  EXPECT_EQ(j["records"]["time"]["gaps"], 0);
  EXPECT_EQ(j["records"]["time"]["first"], "2007-03-21T00:00:00.000");
  EXPECT_EQ(j["records"]["time"]["last"], "2007-03-21T23:59:50.000");
}

TEST(CmdInspectIntegration, GraceBHatanakaDay) {
  OGNS_REQUIRE_SHARED("grace-b-2010-208/GRCB2080.10D");
  const auto j = inspectJson(ogns::test::sharedData("grace-b-2010-208/GRCB2080.10D"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["format"], "crinex");
  // awk 'NR>22 && /^$/' GRCB2080.10D | wc -l -> 8640 (one empty clock line per epoch)
  EXPECT_EQ(j["records"]["epochs"], 8640);
  // awk 'END{print NR - 22 - 2*8640}' GRCB2080.10D -> 65715 satellite lines
  EXPECT_EQ(j["records"]["satellite_epochs"], 65715);
  EXPECT_EQ(j["records"]["observations"], 65715 * 9);
}

TEST(CmdInspectIntegration, GroundFileWithEventsAndTruthCsv) {
  OGNS_REQUIRE_SHARED("ground/07590920.05o");
  auto j = inspectJson(ogns::test::sharedData("ground/07590920.05o"));
  // grep -c '^ 05  4  2 ' -> 120; grep -c '^                            4  1' -> 3
  EXPECT_EQ(j["records"]["epochs_by_flag"]["0"], 120);
  EXPECT_EQ(j["records"]["epochs_by_flag"]["4"], 3);
  j = inspectJson(ogns::test::sharedData("grace-b-2010-208/grcb_truth.csv"));
  // wc -l grcb_truth.csv -> 8641
  EXPECT_EQ(j["records"]["states"], 8641);
  EXPECT_EQ(j["format"], "truth_csv");
}

TEST(CmdInspectIntegration, NavigationSp3AndClockFilesCountedIndependently) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz");
  // zcat brdc0800.07n.gz | awk 'f && /^[ 0-9][0-9] [0-9][0-9] [ 0-9][0-9] [ 0-9][0-9]/ {n++}
  //   /END OF HEADER/{f=1} END{print n}' -> 392
  auto j = inspectJson(ogns::test::sharedData("grace-a-2007-080/brdc0800.07n.gz"));
  EXPECT_EQ(j["format"], "rinex_nav");
  EXPECT_EQ(j["records"]["gps_lnav"], 392);
  // the same awk on ground/brdc1820.10n -> 421
  j = inspectJson(ogns::test::sharedData("ground/brdc1820.10n"));
  EXPECT_EQ(j["records"]["gps_lnav"], 421);
  // zcat cod14193.sp3.gz | grep -c '^\*' -> 96; grep -c '^P' -> 4128
  j = inspectJson(ogns::test::sharedData("grace-a-2007-080/cod14193.sp3.gz"));
  EXPECT_EQ(j["format"], "sp3");
  EXPECT_EQ(j["records"]["epochs"], 96);
  EXPECT_EQ(j["records"]["position_records"], 4128);
  // zcat cod14193.clk.gz | grep -c '^AS ' -> 86400; grep -c '^AR ' -> 33507
  j = inspectJson(ogns::test::sharedData("grace-a-2007-080/cod14193.clk.gz"));
  EXPECT_EQ(j["format"], "rinex_clock");
  EXPECT_EQ(j["records"]["AS"], 86400);
  EXPECT_EQ(j["records"]["AR"], 33507);
}

TEST(CmdInspectIntegration, TleCatalogAndOmm) {
  const std::string catalog = "/usr/share/rtklib/TLE_20201201txt.txt";
  OGNS_REQUIRE_FILE(catalog, "rtklib");
  // grep -c '^1 ' TLE_20201201txt.txt -> 20348
  auto j = inspectJson(catalog);
  EXPECT_EQ(j["format"], "tle");
  EXPECT_EQ(j["records"]["element_sets"], 20348);
  const std::string omm = "/usr/lib/python3/dist-packages/sgp4/sample_omm.xml";
  OGNS_REQUIRE_FILE(omm, "python3-sgp4");
  j = inspectJson(omm);
  EXPECT_EQ(j["records"]["element_sets"], 1);  // grep -c '<omm ' sample_omm.xml -> 1
}

TEST(CmdInspectIntegration, HelpTeachesAndBadFilesSayWhere) {
  CmdRun r = runOgns("inspect --help");
  ASSERT_NE(r.status, -1) << "ogns binary not found";
  EXPECT_NE(r.out.find("Example: ogns inspect"), std::string::npos) << r.out;
  r = runOgns("inspect '" + ogns::test::testData("malformed/obs/bad_lli.07o") + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("bad_lli.07o:25:15: LLI"), std::string::npos) << r.out;
}

}  // namespace
