// Issue 16 through the service handlers: ground stations (CRUD, contacts),
// POST /v1/schedules with an `imaging` block (plan, contacts, upload
// deadline, attitude commands, AEM), approval refused when no contact can
// upload the schedule in time, and bad imaging requests as 4xx JSON errors
// naming the field. Orbit: SGP4 from the GRACE-FO TLE of 2020-12-01 (an
// element set uploaded through POST /v1/files); targets: cities23.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "tests/support/test_database.h"
#include "api/service.h"
#include "core/flyby/target_list.h"
#include "core/time/instant.h"
#include "storage/ground_station_store.h"
#include "storage/satellite_store.h"
#include "storage/target_store.h"
#include "storage/token_store.h"
#include "tests/support/test_data.h"

namespace ogns::api {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct World {
  fs::path dir;
  std::unique_ptr<Service> svc;
  std::string viewer, ops;
};

class ImagingSchedule : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    w = new World;
    w->dir = fs::temp_directory_path() / ("ogns_imaging_" + std::to_string(getpid()));
    fs::remove_all(w->dir);
    fs::create_directories(w->dir);
    const std::string db = ogns::test::testOnPostgres() ? ogns::test::freshTestDatabaseUrl() : (w->dir / "ogns.db").string();
    w->svc = std::make_unique<Service>(ServiceConfig{db}, storage::Database::open(db), std::chrono::system_clock::now());
    w->svc->context().db->with([&](storage::Database& d) {
      storage::TokenStore t(d);
      w->viewer = t.create("viewer", storage::Role::kViewer).secret;
      w->ops = t.create("ops", storage::Role::kOperator).secret;
      storage::SatelliteRecord s;
      s.name = "GRACE-FO-1";
      s.norad_id = 43476;
      storage::SatelliteStore(d).create(s);
      const std::string path = ogns::test::testData("targets/cities23.csv");
      std::ifstream in(path);
      std::stringstream ss;
      ss << in.rdbuf();
      // Uplink stations of the schedule tests (each test runs in its own process).
      storage::GroundStationStore gs(d);
      storage::GroundStationRecord sv;
      sv.name = "Svalbard";
      sv.lat_deg = 78.23;
      sv.lon_deg = 15.39;
      sv.height_m = 500;
      sv.min_elevation_deg = 5;
      gs.create(sv);
      sv.name = "Pole";  // mask 90 deg: never a contact
      sv.lat_deg = -89;
      sv.min_elevation_deg = 90;
      gs.create(sv);
      storage::TargetStore ts(d);
      for (const Target& tg : parseTargetList(ss.str(), path, 0.0)) {
        storage::TargetRecord r;
        r.name = tg.name;
        r.lat_deg = tg.site.latDeg();
        r.lon_deg = tg.site.lonDeg();
        r.height_m = tg.site.height_m;
        r.min_elevation_deg = 30.0;
        ts.create(r);
      }
    });
    const std::string tle = (w->dir / "gracefo.tle").string();
    std::ofstream(tle) << "GRACE-FO 1\n1 43476U 18047A   20335.81807184  .00000770  00000-0  30295-4 0  9991\n"
                          "2 43476  88.9826 115.2737 0017012 357.1452   2.9695 15.24120600140558\n";
    Request r;
    r.method = "POST";
    r.path = "/v1/files";
    r.query = {{"name", "gracefo.tle"}};
    r.body_file = tle;
    r.headers["authorization"] = "Bearer " + w->ops;
    const Response resp = w->svc->handle(r);
    ASSERT_EQ(resp.status, 201) << resp.body;
  }
  static void TearDownTestSuite() {
    fs::remove_all(w->dir);
    delete w;
  }
  static World* w;

  static Response call(const std::string& method, const std::string& path, const Json& body = nullptr,
                       std::map<std::string, std::string> query = {}, bool viewer = false) {
    Request r;
    r.method = method;
    r.path = path;
    r.query = std::move(query);
    if (!body.is_null()) r.body = body.dump();
    r.headers["content-type"] = "application/json";
    r.headers["authorization"] = "Bearer " + (viewer ? w->viewer : w->ops);
    return w->svc->handle(r);
  }
  static Json js(const Response& r) { return Json::parse(r.body); }
  static std::string field(const Response& r) {
    const Json j = js(r);
    return j["error"]["details"].value("field", std::string());
  }

  static Json imaging() {
    return Json{{"stations", Json::array({"Svalbard"})},
                {"inertia_kgm2", Json::array({0.08, 0.10, 0.05})},
                {"wheel_momentum_nms", 0.019},
                {"wheel_torque_nm", 1.157e-3},
                {"max_off_nadir_deg", 45},
                {"image_duration_s", 60},
                {"uplink_margin_s", 600}};
  }
  static Json scheduleBody(const Json& im) {
    Json targets = Json::array();
    for (const char* t : {"Halifax", "Rio de Janeiro", "Mumbai", "London", "Tokyo", "Moscow", "Cairo", "Nairobi"}) targets.push_back(t);
    return Json{{"satellite", "GRACE-FO-1"},
                {"targets", targets},
                {"horizon", {{"start", "2020-12-02T00:00:00Z"}, {"end", "2020-12-03T00:00:00Z"}}},
                {"source", "sgp4"},
                {"imaging", im}};
  }
};
World* ImagingSchedule::w = nullptr;

TEST_F(ImagingSchedule, GroundStationCrudAndContacts) {
  const Response c = call("POST", "/v1/ground-stations", {{"name", "Kiruna"}, {"lat_deg", 67.86}, {"lon_deg", 20.96},
                                                          {"height_m", 400}, {"min_elevation_deg", 5}});
  ASSERT_EQ(c.status, 201) << c.body;
  const std::string id = std::to_string(js(c)["id"].get<std::int64_t>());
  EXPECT_EQ(call("POST", "/v1/ground-stations", {{"name", "Svalbard"}, {"lat_deg", 1}, {"lon_deg", 2}}).status, 409);
  const Response bad = call("POST", "/v1/ground-stations", {{"name", "X"}, {"lat_deg", 91}, {"lon_deg", 2}});
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(field(bad), "lat_deg");
  EXPECT_EQ(call("POST", "/v1/ground-stations", {{"name", "Y"}, {"lat_deg", 1}, {"lon_deg", 2}}, {}, true).status, 403);
  const Json list = js(call("GET", "/v1/ground-stations", nullptr, {}, true));
  EXPECT_EQ(list["items"].size(), 3u);  // Svalbard, Pole, Kiruna
  const Response p = call("PATCH", "/v1/ground-stations/" + id, {{"min_elevation_deg", 10}});
  ASSERT_EQ(p.status, 200) << p.body;
  EXPECT_EQ(js(p)["min_elevation_deg"], 10.0);
  ASSERT_EQ(call("PATCH", "/v1/ground-stations/" + id, {{"min_elevation_deg", 5}}).status, 200);

  const Response ct = call("GET", "/v1/ground-stations/" + id + "/contacts", nullptr,
                           {{"satellite", "GRACE-FO-1"}, {"start", "2020-12-02T00:00:00Z"}, {"end", "2020-12-03T00:00:00Z"}}, true);
  ASSERT_EQ(ct.status, 200) << ct.body;
  const Json cj = js(ct);
  EXPECT_GT(cj["count"].get<int>(), 5);
  for (const Json& x : cj["items"]) EXPECT_GT(x["max_elevation_deg"].get<double>(), 5.0);
  EXPECT_EQ(call("GET", "/v1/ground-stations/" + id + "/contacts", nullptr, {{"satellite", "GRACE-FO-1"}}, true).status, 400);
  EXPECT_EQ(call("GET", "/v1/ground-stations/999", nullptr, {}, true).status, 404);
  // A temporary one to delete
  const Response t = call("POST", "/v1/ground-stations", {{"name", "Temp"}, {"lat_deg", 0}, {"lon_deg", 0}});
  const std::string tid = std::to_string(js(t)["id"].get<std::int64_t>());
  EXPECT_EQ(call("DELETE", "/v1/ground-stations/" + tid).status, 204);
  EXPECT_EQ(call("DELETE", "/v1/ground-stations/" + tid).status, 404);
}

TEST_F(ImagingSchedule, PlanContactsDeadlineCommandsAndAem) {
  const Response c = call("POST", "/v1/schedules", scheduleBody(imaging()));
  ASSERT_EQ(c.status, 201) << c.body;
  const Json s = js(c);
  const std::string id = std::to_string(s["id"].get<std::int64_t>());
  const Json& im = s["imaging"];
  ASSERT_TRUE(im.is_object()) << s.dump();
  const Json& flybys = im["plan"]["flybys"];
  ASSERT_GT(flybys.size(), 3u);
  std::size_t imageable = 0;
  for (const Json& f : flybys) {
    EXPECT_TRUE(f.contains("status"));
    if (f["imageable"].get<bool>()) {
      ++imageable;
      EXPECT_LE(f["slew"]["peak_rate_deg_s"].get<double>(), f["slew"]["max_rate_deg_s"].get<double>() * (1 + 1e-12));
      EXPECT_LE(f["slew"]["peak_accel_deg_s2"].get<double>(), f["slew"]["max_accel_deg_s2"].get<double>() * (1 + 1e-12));
      EXPECT_GE(f["image_s"].get<double>(), 10.0);
    } else {
      EXPECT_TRUE(f["reason"].is_string());
    }
  }
  EXPECT_GT(imageable, 0u);
  EXPECT_GT(im["contacts"].size(), 0u);
  EXPECT_TRUE(im["uplink"]["ok"].get<bool>()) << im["uplink"].dump();
  const Instant deadline = Instant::parseIso8601(im["uplink"]["deadline"].get<std::string>());
  const Instant first = Instant::parseIso8601(im["uplink"]["first_command"].get<std::string>());
  EXPECT_LE((deadline - first).toSeconds(), -600.0 + 1e-3);

  // Commands: receiver + attitude, time-ordered, both formats
  const Json cmds = js(call("GET", "/v1/schedules/" + id + "/commands", nullptr, {}, true));
  ASSERT_TRUE(cmds.contains("attitude"));
  std::size_t slews = 0;
  for (const Json& a : cmds["attitude"]["items"]) slews += a["command"] == "SLEW";
  EXPECT_GE(slews, imageable);
  const Response csv = call("GET", "/v1/schedules/" + id + "/commands", nullptr, {{"format", "csv"}}, true);
  ASSERT_EQ(csv.status, 200);
  EXPECT_NE(csv.body.find("time_utc,t_gps_s,command,window,target_id,duration_s,q_w,q_x,q_y,q_z\n"), std::string::npos);
  EXPECT_NE(csv.body.find(",SLEW,,"), std::string::npos);
  EXPECT_NE(csv.body.find(",GPS_ON,"), std::string::npos);
  double prev = -1e300;
  std::istringstream lines(csv.body);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("time_utc", 0) == 0) continue;
    const double t = std::stod(line.substr(line.find(',') + 1));
    EXPECT_GE(t, prev) << line;
    prev = t;
  }
  const Response aem = call("GET", "/v1/schedules/" + id + "/attitude", nullptr, {}, true);
  ASSERT_EQ(aem.status, 200) << aem.body;
  EXPECT_EQ(aem.body.rfind("CCSDS_AEM_VERS = 1.0", 0), 0u) << aem.body.substr(0, 200);
  EXPECT_NE(aem.body.find("QUATERNION_TYPE = FIRST"), std::string::npos);

  // Diff against nothing approved yet, then approve (uplink in time) and diff a second plan against it
  const Json d0 = js(call("GET", "/v1/schedules/" + id + "/diff", nullptr, {}, true));
  EXPECT_EQ(d0["imaging"]["images"]["added"].size(), imageable);
  const Response ap = call("POST", "/v1/schedules/" + id + "/approve");
  ASSERT_EQ(ap.status, 200) << ap.body;
  Json im2 = imaging();
  im2["max_off_nadir_deg"] = 30;
  const Response c2 = call("POST", "/v1/schedules", scheduleBody(im2));
  ASSERT_EQ(c2.status, 201) << c2.body;
  const Json d1 = js(call("GET", "/v1/schedules/" + std::to_string(js(c2)["id"].get<int>()) + "/diff", nullptr, {}, true));
  EXPECT_EQ(d1["against"], s["id"]);
  const Json& imd = d1["imaging"]["images"];
  EXPECT_EQ(imd["added"].size() + imd["moved"].size() + imd["unchanged"].get<std::size_t>(),
            js(c2)["imaging"]["plan"]["imageable"].get<std::size_t>());
  EXPECT_TRUE(d1["imaging"]["uplink"]["against"]["ok"].get<bool>());
  // A schedule without imaging has none
  Json plain = scheduleBody(imaging());
  plain.erase("imaging");
  const Response c3 = call("POST", "/v1/schedules", plain);
  ASSERT_EQ(c3.status, 201);
  EXPECT_TRUE(js(c3)["imaging"].is_null());
  EXPECT_EQ(call("GET", "/v1/schedules/" + std::to_string(js(c3)["id"].get<int>()) + "/attitude", nullptr, {}, true).status, 404);
}

TEST_F(ImagingSchedule, ApprovalRefusedWhenNoContactUploadsInTime) {
  Json im = imaging();
  im["uplink_lookback_h"] = 0;      // contacts only from the horizon start on
  im["uplink_margin_s"] = 86400;    // ... and ending a day before the first command: none can
  const Response c = call("POST", "/v1/schedules", scheduleBody(im));
  ASSERT_EQ(c.status, 201) << c.body;
  const Json s = js(c);
  EXPECT_FALSE(s["imaging"]["uplink"]["ok"].get<bool>());
  const Response ap = call("POST", "/v1/schedules/" + std::to_string(s["id"].get<int>()) + "/approve");
  EXPECT_EQ(ap.status, 422) << ap.body;
  EXPECT_EQ(field(ap), "imaging.stations");
  const std::string msg = js(ap)["error"]["message"].get<std::string>();
  EXPECT_NE(msg.find("is needed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Svalbard"), std::string::npos) << msg;
}

// "flythrough": true: the plan flown through the reaction-wheel dynamics
// (core/imaging/plan_flythrough.h, wheels sized to the request's L_RW and
// torque): a summary on every imageable flyby and on the plan, each window
// >= 95 % within 0.5 deg; a non-boolean is a 400 naming the field.
TEST_F(ImagingSchedule, FlythroughSummaryPerFlyby) {
  Json im = imaging();
  im["flythrough"] = true;
  const Response c = call("POST", "/v1/schedules", scheduleBody(im));
  ASSERT_EQ(c.status, 201) << c.body;
  const Json plan = js(c)["imaging"]["plan"];
  std::size_t flights = 0;
  for (const Json& f : plan["flybys"]) {
    if (!f["imageable"].get<bool>()) {
      EXPECT_FALSE(f.contains("flythrough"));
      continue;
    }
    ++flights;
    ASSERT_TRUE(f.contains("flythrough")) << f.dump();
    EXPECT_GE(f["flythrough"]["within_tolerance_pct"].get<double>(), 95.0) << f.dump();
    EXPECT_LT(f["flythrough"]["max_wheel_speed_rpm"].get<double>(), 1800.0 + 1e-6);
  }
  EXPECT_GT(flights, 0u);
  EXPECT_EQ(plan["flythrough"]["flights"].get<std::size_t>(), flights);
  EXPECT_EQ(plan["flythrough"]["meeting_95pct"].get<std::size_t>(), flights);
  im["flythrough"] = "yes";
  const Response bad = call("POST", "/v1/schedules", scheduleBody(im));
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(field(bad), "imaging.flythrough");
}

TEST_F(ImagingSchedule, BadImagingRequestsNameTheField) {
  auto post = [&](const Json& im) { return call("POST", "/v1/schedules", scheduleBody(im)); };
  Json im = imaging();
  im["stations"] = Json::array({"Atlantis"});
  Response r = post(im);
  EXPECT_EQ(r.status, 404) << r.body;
  EXPECT_EQ(field(r), "imaging.stations");
  im = imaging();
  im["wheel_momentum_nms"] = -0.01;
  r = post(im);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(field(r), "imaging.wheel_momentum_nms");
  im = imaging();
  im["max_rate_deg_s"] = -1;
  r = post(im);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(field(r), "imaging.max_rate_deg_s");
  im = imaging();
  im["inertia_kgm2"] = Json::array({Json::array({0.1, 0.2, 0}), Json::array({0.2, 0.1, 0}), Json::array({0, 0, 0.1})});
  r = post(im);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(field(r), "imaging.inertia_kgm2");
  im = imaging();
  im["inertia_kgm2"] = Json::array({0.1, -0.1, 0.1});
  r = post(im);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(field(r), "imaging.inertia_kgm2");
  im = imaging();
  im["stations"] = Json::array({"Pole"});  // mask 90 deg: never a contact
  r = post(im);
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(field(r), "imaging.stations");
  im = imaging();
  im["secondary"] = "moon";
  r = post(im);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(field(r), "imaging.secondary");
  im = imaging();
  im.erase("stations");
  r = post(im);
  EXPECT_EQ(r.status / 100, 4) << r.body;
  EXPECT_NE(field(r).find("stations"), std::string::npos) << r.body;
}

}  // namespace
}  // namespace ogns::api
