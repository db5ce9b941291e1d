// Issue 16: `ogns plan` with imaging options makes the same imaging plan as
// POST /v1/schedules with the equivalent imaging block. GRACE-FO 1 (the
// 2020-12-01 element set, uploaded through /v1/files for the API and given
// as a TLE file to the CLI), 8 cities at a 30 deg mask, one day, uplink via
// Svalbard (5 deg mask), the API test's platform (tests/api/imaging_schedule_test.cpp).
// Compared per flyby: target, status, reason, image window and slew
// (start, end, angle) to 2 ms (both print milliseconds; the exact pass
// search converges to 1 ms from slightly different brackets), the number of
// contacts and the uplink decision.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/service.h"
#include "core/flyby/target_list.h"
#include "core/time/instant.h"
#include "storage/ground_station_store.h"
#include "storage/satellite_store.h"
#include "storage/target_store.h"
#include "storage/token_store.h"
#include "tests/support/cli_run.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

Instant iso(const Json& v) { return Instant::parseIso8601(v.get<std::string>()); }

TEST(ImagingCliApiIntegration, PlanCommandMatchesTheScheduleApi) {
  const fs::path dir = fs::temp_directory_path() / ("ogns_img_cli_api_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "ogns.db").string();
  api::Service svc(api::ServiceConfig{db}, storage::Database::open(db), std::chrono::system_clock::now());
  const std::vector<std::string> names = {"Halifax", "Rio de Janeiro", "Mumbai", "London", "Tokyo", "Moscow", "Cairo", "Nairobi"};
  const std::string cities = ogns::test::testData("targets/cities23.csv");
  std::string ops;
  std::ofstream subset(dir / "targets.csv");
  svc.context().db->with([&](storage::Database& d) {
    ops = storage::TokenStore(d).create("ops", storage::Role::kOperator).secret;
    storage::SatelliteRecord s;
    s.name = "GRACE-FO-1";
    s.norad_id = 43476;
    storage::SatelliteStore(d).create(s);
    storage::GroundStationRecord sv;
    sv.name = "Svalbard";
    sv.lat_deg = 78.23;
    sv.lon_deg = 15.39;
    sv.height_m = 500;
    sv.min_elevation_deg = 5;
    storage::GroundStationStore(d).create(sv);
    std::ifstream in(cities);
    std::stringstream ss;
    ss << in.rdbuf();
    storage::TargetStore ts(d);
    for (const Target& tg : parseTargetList(ss.str(), cities, 0.0)) {
      if (std::find(names.begin(), names.end(), tg.name) == names.end()) continue;
      storage::TargetRecord r;
      r.name = tg.name;
      r.lat_deg = tg.site.latDeg();
      r.lon_deg = tg.site.lonDeg();
      r.height_m = tg.site.height_m;
      r.min_elevation_deg = 30.0;
      ts.create(r);
      char row[200];
      std::snprintf(row, sizeof row, "%s,%.10f,%.10f,%.3f\n", tg.name.c_str(), tg.site.latDeg(), tg.site.lonDeg(), tg.site.height_m);
      subset << row;
    }
  });
  subset.close();
  const std::string tle = (dir / "gracefo.tle").string();
  std::ofstream(tle) << "GRACE-FO 1\n1 43476U 18047A   20335.81807184  .00000770  00000-0  30295-4 0  9991\n"
                        "2 43476  88.9826 115.2737 0017012 357.1452   2.9695 15.24120600140558\n";
  api::Request up;
  up.method = "POST";
  up.path = "/v1/files";
  up.query = {{"name", "gracefo.tle"}};
  up.body_file = tle;
  up.headers["authorization"] = "Bearer " + ops;
  ASSERT_EQ(svc.handle(up).status, 201);

  Json targets = Json::array();
  for (const auto& n : names) targets.push_back(n);
  const Json body{{"satellite", "GRACE-FO-1"},
                  {"targets", targets},
                  {"horizon", {{"start", "2020-12-02T00:00:00Z"}, {"end", "2020-12-03T00:00:00Z"}}},
                  {"source", "sgp4"},
                  {"imaging",
                   {{"stations", Json::array({"Svalbard"})},
                    {"inertia_kgm2", Json::array({0.08, 0.10, 0.05})},
                    {"wheel_momentum_nms", 0.019},
                    {"wheel_torque_nm", 1.157e-3},
                    {"max_off_nadir_deg", 45},
                    {"image_duration_s", 60},
                    {"uplink_margin_s", 600}}}};
  api::Request r;
  r.method = "POST";
  r.path = "/v1/schedules";
  r.body = body.dump();
  r.headers["content-type"] = "application/json";
  r.headers["authorization"] = "Bearer " + ops;
  const api::Response resp = svc.handle(r);
  ASSERT_EQ(resp.status, 201) << resp.body;
  const Json api_im = Json::parse(resp.body)["imaging"];

  const std::string out = (dir / "plan.json").string();
  test::runOgns({"plan", "--tle", tle, "--targets", (dir / "targets.csv").string(), "--mask", "30", "--start",
                 "2020-12-02T00:00:00Z", "--days", "1", "--inertia", "0.08,0.10,0.05", "--wheel-momentum", "0.019",
                 "--wheel-torque", "1.157e-3", "--max-off-nadir", "45", "--image-duration", "60", "--uplink-margin", "600",
                 "--station", "Svalbard:78.23,15.39,500,5", "--json", "-o", out});
  const Json cli_im = Json::parse(test::slurp(out))["imaging"];

  const Json& a = api_im["plan"]["flybys"];
  const Json& c = cli_im["plan"]["flybys"];
  ASSERT_EQ(a.size(), c.size());
  ASSERT_GT(a.size(), 3u);
  EXPECT_EQ(api_im["plan"]["imageable"], cli_im["plan"]["imageable"]);
  EXPECT_GT(cli_im["plan"]["imageable"].get<int>(), 0);
  auto near = [](const Json& x, const Json& y) {
    if (x.is_null() || y.is_null()) return x.is_null() && y.is_null();
    return std::abs((iso(x) - iso(y)).toSeconds()) <= 2e-3;
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["target"], c[i]["target"]) << i;
    EXPECT_EQ(a[i]["status"], c[i]["status"]) << i;
    EXPECT_EQ(a[i]["reason"].is_null(), c[i]["reason"].is_null()) << i;
    EXPECT_TRUE(near(a[i]["image_start"], c[i]["image_start"])) << i << " " << a[i]["image_start"] << " " << c[i]["image_start"];
    EXPECT_TRUE(near(a[i]["image_end"], c[i]["image_end"])) << i;
    EXPECT_NEAR(a[i]["image_s"].get<double>(), c[i]["image_s"].get<double>(), 2e-3) << i;
    ASSERT_EQ(a[i]["slew"].is_null(), c[i]["slew"].is_null()) << i;
    if (!a[i]["slew"].is_null()) {
      EXPECT_TRUE(near(a[i]["slew"]["start"], c[i]["slew"]["start"])) << i;
      EXPECT_TRUE(near(a[i]["slew"]["end"], c[i]["slew"]["end"])) << i;
      EXPECT_NEAR(a[i]["slew"]["angle_deg"].get<double>(), c[i]["slew"]["angle_deg"].get<double>(), 1e-3) << i;
    }
  }
  EXPECT_EQ(api_im["contacts"].size(), cli_im["contacts"].size());
  EXPECT_EQ(api_im["uplink"]["ok"], cli_im["uplink"]["ok"]);
  EXPECT_TRUE(near(api_im["uplink"]["deadline"], cli_im["uplink"]["deadline"]));
  EXPECT_TRUE(near(api_im["uplink"]["first_command"], cli_im["uplink"]["first_command"]));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ogns::server
