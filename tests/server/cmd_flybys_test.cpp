// `ogns flybys` end to end in-process, and against a peer.
//
// Reference (CmdFlybysSkyfieldRef): Skyfield 1.45's EarthSatellite.find_events
// (Debian python3-skyfield, run offline with its built-in timescale, through
// bench/flyby_skyfield_peer.py) on the first 30 near-Earth satellites of
// Debian rtklib's TLE_20201201txt.txt over Halifax for one day at 0 deg. Both
// must find the same passes (count per satellite, passes cut by the day
// boundary aside), and rise and set within 1 s of Skyfield's geometry: each
// Skyfield event re-found by bisection on Skyfield's own altitude
// (--refine, 0.5 ms). find_events' reported times themselves are compared
// too and the differences printed, not asserted: it stops refining early at
// times (a set reported 5 s after its own altitude crossed zero, -0.14 deg at
// the reported time), so its raw times are not a 1 s reference.
// ogns uses Skyfield's UT1-UTC for the comparison (--dut1).

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/time/instant.h"
#include "server/command_registry.h"
#include "tests/support/cli_run.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

const char* kCatalog = "/usr/share/rtklib/TLE_20201201txt.txt";

using test::runOgns;
using test::slurp;

std::string shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

struct SimplePass {
  double rise = 0, set = 0;  // [s since the start]
  bool cut = false;
  double rise_raw = 0, set_raw = 0;  // Skyfield: find_events' own times
};

TEST(CmdFlybysSkyfieldRef, SamePassesAsSkyfieldFindEvents) {
  OGNS_REQUIRE_FILE(kCatalog, "rtklib");
  OGNS_REQUIRE_FILE("/usr/lib/python3/dist-packages/skyfield/sgp4lib.py", "python3-skyfield");
  const std::string dir = ::testing::TempDir();
  const std::string events = dir + "sky_events.csv";
  const std::string script = std::string(OGNS_SOURCE_DIR) + "/bench/flyby_skyfield_peer.py";
  const std::string summary = shell("/usr/bin/python3 " + script + " " + kCatalog +
                                    " --sats 30 --lat 44.6488 --lon -63.5752 --start 2020-12-01T00:00:00 --days 1"
                                    " --refine --events " +
                                    events);
  const auto j = nlohmann::json::parse(summary);
  const double dut1 = j["dut1_s"].get<double>();
  std::vector<std::string> args = {
      "flybys", "--tle", kCatalog, "--target", "Halifax:44.6488,-63.5752", "--start", "2020-12-01T00:00:00Z", "--days",
      "1",      "--csv", "-q",     "--dut1",   std::to_string(dut1),       "-o",      dir + "ogns_passes.csv"};
  std::map<long long, std::vector<SimplePass>> sky, mine;
  for (const auto& n : j["satellites"]) {
    args.push_back("--norad");
    args.push_back(std::to_string(n.get<long long>()));
    sky[n.get<long long>()];
    mine[n.get<long long>()];
  }
  runOgns(args);

  // Skyfield events -> passes (a set without a rise / a rise without a set is cut by the day).
  {
    std::istringstream in(slurp(events));
    std::string line;
    std::getline(in, line);  // header
    std::map<long long, std::pair<double, double>> open_rise;
    while (std::getline(in, line)) {
      const auto f = split(line);
      const long long n = std::stoll(f[0]);
      const int ev = std::stoi(f[1]);
      const double raw = std::stod(f[2]);
      const double t = f.size() > 3 && !f[3].empty() ? std::stod(f[3]) : std::nan("");
      if (ev == 0) open_rise[n] = {t, raw};
      if (ev == 2) {
        const auto it = open_rise.find(n);
        if (it != open_rise.end()) {
          sky[n].push_back({it->second.first, t, false, it->second.second, raw});
          open_rise.erase(it);
        } else {
          sky[n].push_back({0.0, t, true, 0.0, raw});
        }
      }
    }
    for (const auto& [n, t] : open_rise) sky[n].push_back({t.first, 86400.0, true, t.second, 86400.0});
  }
  // ogns CSV: target,satellite,rise_utc,set_utc,rise_gps_s,culmination_gps_s,set_gps_s,...,flags
  {
    const double t0 = Instant::fromUtc(2020, 12, 1).gpsSeconds();
    std::istringstream in(slurp(dir + "ogns_passes.csv"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line.rfind("target,", 0) == 0) continue;
      const auto f = split(line);
      const long long n = std::stoll(f[1]);
      mine[n].push_back({std::stod(f[4]) - t0, std::stod(f[6]) - t0, f.size() > 9 && !f[9].empty()});
    }
  }
  std::size_t compared = 0, raw_beyond_1s = 0;
  double worst = 0.0, worst_raw = 0.0;
  for (auto& [n, sp] : sky) {
    std::erase_if(sp, [](const SimplePass& p) { return p.cut; });
    auto& mp = mine[n];
    std::erase_if(mp, [](const SimplePass& p) { return p.cut; });
    ASSERT_EQ(mp.size(), sp.size()) << "satellite " << n;
    for (std::size_t i = 0; i < sp.size(); ++i) {
      EXPECT_NEAR(mp[i].rise, sp[i].rise, 1.0) << "satellite " << n << " pass " << i;
      EXPECT_NEAR(mp[i].set, sp[i].set, 1.0) << "satellite " << n << " pass " << i;
      worst = std::max({worst, std::abs(mp[i].rise - sp[i].rise), std::abs(mp[i].set - sp[i].set)});
      const double raw = std::max(std::abs(mp[i].rise - sp[i].rise_raw), std::abs(mp[i].set - sp[i].set_raw));
      worst_raw = std::max(worst_raw, raw);
      raw_beyond_1s += raw > 1.0;
      ++compared;
    }
  }
  std::printf(
      "[ skyfield ] %zu satellites, %zu passes, same counts; worst rise/set difference %.4f s to Skyfield's geometry "
      "(refined), %.2f s to find_events' own times (%zu passes beyond 1 s); UT1-UTC %.4f s\n",
      sky.size(), compared, worst, worst_raw, raw_beyond_1s, dut1);
  EXPECT_GT(compared, 30u);
}

TEST(CmdFlybysIntegration, CsvJsonAndOperatorErrors) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/GRAA_07_080.sp3.gz");
  const std::string dir = ::testing::TempDir();
  const std::string orbit = test::sharedData("grace-a-2007-080/GRAA_07_080.sp3.gz");
  const std::string targets = test::testData("targets/cities23.csv");
  runOgns({"flybys", "--orbit", orbit, "--targets", targets, "--start", "2007-03-21T00:00:00 GPST", "--days", "1", "--mask",
       "30", "--json", "-o", dir + "p.json"});
  const auto j = nlohmann::json::parse(slurp(dir + "p.json"));
  ASSERT_EQ(j["satellites"].size(), 1u);
  EXPECT_EQ(j["satellites"][0]["passes"].size(), 31u);  // tests/core/flyby/truth_passes_test.cpp
  // The thesis predictor on the same orbit: fewer passes (start-up), never more than the exact ones.
  runOgns({"flybys", "--orbit", orbit, "--targets", targets, "--start", "2007-03-21T00:00:00 GPST", "--days", "1", "--mask",
       "30", "--predictor", "thesis-spherical", "--json", "-o", dir + "t.json"});
  const auto t = nlohmann::json::parse(slurp(dir + "t.json"));
  EXPECT_LE(t["satellites"][0]["passes"].size(), 31u);
  EXPECT_GT(t["satellites"][0]["passes"].size(), 20u);
  // Errors an operator can act on.
  EXPECT_THROW(runOgns({"flybys", "--targets", targets, "--start", "2007-03-21T00:00:00Z", "--days", "1"}), Error);
  EXPECT_THROW(runOgns({"flybys", "--orbit", orbit, "--start", "2007-03-21T00:00:00Z", "--days", "1"}), Error);
  EXPECT_THROW(runOgns({"flybys", "--orbit", orbit, "--targets", targets, "--start", "yesterday", "--days", "1"}), Error);
  EXPECT_THROW(runOgns({"flybys", "--orbit", orbit, "--targets", targets, "--start", "2007-03-21T00:00:00Z"}), Error);
  try {
    runOgns({"flybys", "--orbit", orbit, "--target", "Halifax", "--start", "2007-03-21T00:00:00Z", "--days", "1"});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Name:lat,lon"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ogns::server
