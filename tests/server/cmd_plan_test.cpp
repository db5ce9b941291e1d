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

// `ogns plan` with imaging options (issue 16): the imaging block of the
// JSON (the API's plan JSON, api/imaging_json.h) for GRACE-FO 1 over the
// cities at 30 deg for one day, uplink through Svalbard: every flyby has a
// status, every imageable one a slew within its limits and an image window
// inside its pass; --flythrough adds the per-flyby wheel-dynamics summary,
// each window >= 95 % within 0.5 deg; bad imaging options name the field.
TEST(CmdPlanIntegration, ImagingPlanWithContactsAndFlythrough) {
  const char* catalog = "/usr/share/rtklib/TLE_20201201txt.txt";
  OGNS_REQUIRE_FILE(catalog, "rtklib");
  const std::string dir = ::testing::TempDir();
  const std::string targets = test::testData("targets/cities23.csv");
  std::vector<std::string> args = {"plan", "--tle", catalog, "--norad", "43476", "--targets", targets, "--start",
                                   "2020-12-01T00:00:00Z", "--days", "1", "--mask", "30", "--inertia", "0.02605,0.02605,0.02605",
                                   "--wheel-momentum", "1.906e-3", "--wheel-torque", "1.157e-3", "--max-off-nadir", "45",
                                   "--image-duration", "60", "--station", "Svalbard:78.23,15.39,500,5", "--flythrough",
                                   "--json", "-o", dir + "img.json"};
  runOgns(args);
  const auto j = nlohmann::json::parse(slurp(dir + "img.json"));
  ASSERT_TRUE(j.contains("imaging"));
  const auto& plan = j["imaging"]["plan"];
  ASSERT_GT(plan["flyby_count"].get<int>(), 10);
  ASSERT_GT(plan["imageable"].get<int>(), 3);
  std::size_t imageable = 0;
  for (const auto& f : plan["flybys"]) {
    EXPECT_FALSE(f["status"].get<std::string>().empty());
    if (!f["imageable"].get<bool>()) {
      EXPECT_FALSE(f["reason"].is_null());
      continue;
    }
    ++imageable;
    const auto& sl = f["slew"];
    EXPECT_LE(sl["peak_rate_deg_s"].get<double>(), sl["max_rate_deg_s"].get<double>() * (1 + 1e-12));
    EXPECT_LE(sl["peak_accel_deg_s2"].get<double>(), sl["max_accel_deg_s2"].get<double>() * (1 + 1e-12));
    EXPECT_NEAR(sl["max_rate_deg_s"].get<double>(), 4.192, 1e-3);  // seed 000 Eq. 5.17
    // the settle margin (5 s) between the slew end and the image start
    EXPECT_GE((iso(f["image_start"]) - iso(sl["end"])).toSeconds(), 5.0 - 1e-3);
    ASSERT_TRUE(f.contains("flythrough")) << f["target"];
    EXPECT_GE(f["flythrough"]["within_tolerance_pct"].get<double>(), 95.0) << f["target"];
  }
  EXPECT_EQ(imageable, plan["imageable"].get<std::size_t>());
  EXPECT_EQ(plan["flythrough"]["flights"].get<std::size_t>(), imageable);
  EXPECT_GT(j["imaging"]["contacts"].size(), 3u);  // Svalbard sees a polar orbit every few revolutions
  EXPECT_TRUE(j["imaging"]["uplink"].contains("ok"));
  // The table face prints the same counts.
  args.erase(args.end() - 3);  // --json
  runOgns(args);
  const std::string table = slurp(dir + "img.json");
  EXPECT_NE(table.find("imaging: " + std::to_string(plan["flyby_count"].get<int>()) + " flybys, " +
                       std::to_string(imageable) + " imageable"),
            std::string::npos);
  EXPECT_NE(table.find("fly-through (wheel dynamics)"), std::string::npos);
  // Bad imaging options name the field.
  auto field = [&](std::vector<std::string> a) {
    try {
      runOgns(a);
    } catch (const Error& e) {
      return e.context().field;
    }
    return std::string("no error");
  };
  const std::vector<std::string> base = {"plan", "--tle", catalog, "--norad", "43476", "--targets", targets, "--start",
                                         "2020-12-01T00:00:00Z", "--days", "1", "--mask", "30"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  EXPECT_EQ(field(with({"--inertia", "0.02,0.02,-0.01", "--wheel-momentum", "1e-3", "--wheel-torque", "1e-3", "--station",
                        "S:0,0"})),
            "inertia_kgm2");
  EXPECT_EQ(field(with({"--inertia", "0.02,0.02,0.02", "--wheel-momentum", "1e-3", "--wheel-torque", "1e-3"})), "stations");
  EXPECT_EQ(field(with({"--inertia", "0.02,0.02,0.02", "--wheel-momentum", "1e-3", "--wheel-torque", "1e-3", "--station",
                        "S:0,0", "--max-rate", "-1"})),
            "max_rate_deg_s");
  EXPECT_EQ(field(with({"--inertia", "0.02,0.02,0.02", "--wheel-torque", "1e-3", "--station", "S:0,0"})),
            "wheel_momentum_nms");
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
