// `ogns plan` and `ogns tle-fit` end to end in-process.
//  - plan: a 7-day schedule of GRACE-FO 1 (Debian rtklib's catalog) over the
//    23 cities: the JSON must hold a consistent schedule (commands in order
//    inside each window, every predicted flyby inside its window with buffer
//    and margin, windows apart by at least the minimum off gap, duty cycle =
//    on time / horizon), and the CSV the same command list.
//  - tle-fit: from the GRACE-A truth orbit, TLE and OMM outputs that read
//    back to the same elements, the fit report, and operator errors.

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/time/instant.h"
#include "ingest/tle.h"
#include "server/command_registry.h"
#include "tests/support/cli_run.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

using test::runOgns;
using test::slurp;

Instant iso(const nlohmann::json& v) { return Instant::parseIso8601(v.get<std::string>()); }

TEST(CmdPlanIntegration, SevenDayScheduleIsConsistent) {
  const char* catalog = "/usr/share/rtklib/TLE_20201201txt.txt";
  OGNS_REQUIRE_FILE(catalog, "rtklib");
  const std::string dir = ::testing::TempDir();
  const std::string targets = test::testData("targets/cities23.csv");
  runOgns({"plan", "--tle", catalog, "--norad", "43476", "--targets", targets, "--start", "2020-12-01T00:00:00Z", "--days",
       "7", "--mask", "30", "--json", "-o", dir + "plan.json"});
  const auto j = nlohmann::json::parse(slurp(dir + "plan.json"));
  const double buffer = j["parameters"]["buffer_s"], ttff = j["parameters"]["ttff_s"];
  const double gap = j["parameters"]["min_off_gap_s"];
  const auto& ws = j["windows"];
  ASSERT_GT(ws.size(), 20u);
  double on = 0.0;
  Instant prev_off;
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const Instant on_t = iso(ws[i]["gps_on_utc"]), fine = iso(ws[i]["ods_fine_utc"]);
    const Instant coarse = iso(ws[i]["ods_coarse_utc"]), off = iso(ws[i]["gps_off_utc"]);
    EXPECT_TRUE(on_t < fine && fine < coarse && coarse <= off) << i;
    EXPECT_NEAR((fine - on_t).toSeconds(), ttff, 1e-3) << i;
    EXPECT_TRUE(i == 0 || (on_t - prev_off).toSeconds() >= gap - 1e-3) << i;
    prev_off = off;
    on += (off - on_t).toSeconds();
    for (const auto& r : ws[i]["reasons"]) {
      const double margin = r["margin_s"];
      EXPECT_GT(margin, 0.0);
      EXPECT_LE((fine - iso(r["rise_utc"])).toSeconds(), -(buffer + margin) + 1e-3) << i;
      EXPECT_GE((coarse - iso(r["set_utc"])).toSeconds(), buffer + margin - 1e-3) << i;
    }
  }
  // Times are printed to the millisecond: 1 ms per window.
  EXPECT_NEAR(j["summary"]["on_s"].get<double>(), on, 1e-3 * static_cast<double>(ws.size()));
  EXPECT_NEAR(j["summary"]["duty_cycle"].get<double>(), on / (7 * 86400.0),
              1e-3 * static_cast<double>(ws.size()) / (7 * 86400.0));
  EXPECT_EQ(j["commands"].size(), 4 * ws.size());
  EXPECT_NE(j["ephemeris_source"].get<std::string>().find("43476"), std::string::npos);
  // The command list as CSV.
  runOgns({"plan", "--tle", catalog, "--norad", "43476", "--targets", targets, "--start", "2020-12-01T00:00:00Z", "--days",
       "7", "--mask", "30", "--csv", "-o", dir + "plan.csv"});
  std::istringstream csv(slurp(dir + "plan.csv"));
  std::string line;
  std::size_t rows = 0;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#' && line.rfind("t_utc", 0) != 0) ++rows;
  EXPECT_EQ(rows, 4 * ws.size());
  // A file with many satellites needs --norad.
  EXPECT_THROW(runOgns({"plan", "--tle", catalog, "--targets", targets}), Error);
}

TEST(CmdTleFitIntegration, TleAndOmmFromTheTruthOrbit) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/GRAA_07_080.sp3.gz");
  const std::string dir = ::testing::TempDir();
  const std::string orbit = test::sharedData("grace-a-2007-080/GRAA_07_080.sp3.gz");
  runOgns({"tle-fit", "--orbit", orbit, "--from", "2007-03-21T00:00:00 GPST", "--to", "2007-03-21T03:00:00 GPST", "--norad",
       "27391", "--name", "GRACE-A", "--designator", "02012A", "-q", "-o", dir + "g.tle"});
  const auto recs = ingest::readTleFile(dir + "g.tle");
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].elements.catalog_number, 27391);
  EXPECT_EQ(recs[0].elements.object_name, "GRACE-A");
  EXPECT_NEAR(recs[0].elements.inclination_deg, 89.0, 0.1);
  EXPECT_EQ(recs[0].elements.bstar_per_earth_radius, 0.0);  // 3 h arc: B* not fitted (auto)
  // JSON report; Alpha-5 above 99999.
  runOgns({"tle-fit", "--orbit", orbit, "--from", "2007-03-21T00:00:00 GPST", "--to", "2007-03-21T03:00:00 GPST", "--norad",
       "270391", "--json", "-q", "-o", dir + "g2.tle"});
  // -o takes the element set; the report went to stdout. Read the TLE back.
  const auto recs2 = ingest::readTleFile(dir + "g2.tle");
  ASSERT_EQ(recs2.size(), 1u);
  EXPECT_EQ(recs2[0].elements.catalog_number, 270391);
  EXPECT_EQ(recs2[0].line1.substr(2, 5), "T0391");
  // OMM KVN output.
  runOgns({"tle-fit", "--orbit", orbit, "--norad", "27391", "--format", "omm-kvn", "-q", "-o", dir + "g.kvn"});
  const std::string kvn = slurp(dir + "g.kvn");
  EXPECT_NE(kvn.find("MEAN_ELEMENT_THEORY = SGP4"), std::string::npos);
  EXPECT_NE(kvn.find("NORAD_CAT_ID        = 27391"), std::string::npos);
  // Operator errors.
  EXPECT_THROW(runOgns({"tle-fit", "--norad", "1"}), Error);
  EXPECT_THROW(runOgns({"tle-fit", "--orbit", orbit, "--from", "2008-01-01T00:00:00Z"}), Error);
  EXPECT_THROW(runOgns({"tle-fit", "--orbit", orbit, "--bstar", "lots"}), Error);
  EXPECT_THROW(runOgns({"tle-fit", "--orbit", orbit, "--format", "xml"}), Error);
}

}  // namespace
}  // namespace ogns::server
