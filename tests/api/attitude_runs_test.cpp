// /v1/attitude-runs through the service handlers: telemetry uploaded through
// POST /v1/files (detected, validated, its rejections counted), run requests
// validated (400 / 404 / 422 JSON errors), a run that cannot find an orbit
// fails without touching the database, stored runs listed with accuracy and
// their states as JSON, CSV and CCSDS AEM.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "tests/support/test_database.h"
#include "api/attitude_run_service.h"
#include "api/service.h"
#include "core/error.h"
#include "ingest/ccsds_aem.h"
#include "storage/attitude_run_store.h"
#include "storage/maintenance.h"
#include "storage/satellite_store.h"
#include "storage/token_store.h"

namespace ogns::api {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class AttitudeRuns : public ::testing::Test {
 protected:
  AttitudeRuns() : svc_({":memory:"}, ogns::test::openTestDatabase(), std::chrono::system_clock::now()) {
    svc_.context().db->with([&](storage::Database& db) {
      storage::TokenStore t(db);
      viewer_ = t.create("viewer", storage::Role::kViewer).secret;
      operator_ = t.create("ops", storage::Role::kOperator).secret;
      storage::SatelliteRecord s;
      s.name = "OGNS-SIM 2U";
      sat_ = storage::SatelliteStore(db).create(s).id;
    });
  }
  Response call(const std::string& method, const std::string& path, const std::string& body = {},
                std::map<std::string, std::string> query = {}, const std::string* token = nullptr) {
    Request r;
    r.method = method;
    r.path = path;
    r.query = std::move(query);
    r.body = body;
    if (method == "POST" && path == "/v1/files") {
      r.body_file = body;  // a path
      r.body.clear();
      r.headers["content-type"] = "application/octet-stream";
    } else if (!body.empty()) {
      r.headers["content-type"] = "application/json";
    }
    r.headers["authorization"] = "Bearer " + (token ? *token : operator_);
    return svc_.handle(r);
  }
  std::int64_t upload(const std::string& file) {
    const fs::path tmp = fs::temp_directory_path() / ("ogns_att_api_" + fs::path(file).filename().string());
    fs::copy_file(std::string(OGNS_TEST_DATA_DIR) + "/attitude/" + file, tmp, fs::copy_options::overwrite_existing);
    const Response r = call("POST", "/v1/files", tmp.string(), {{"name", file}});
    EXPECT_EQ(r.status, 201) << r.body;
    return Json::parse(r.body).at("file").at("id").get<std::int64_t>();
  }
  static Json js(const Response& r) { return Json::parse(r.body); }
  Service svc_;
  std::string viewer_, operator_;
  std::int64_t sat_ = 0;
};

TEST_F(AttitudeRuns, TelemetryIsIngestedWithItsRejectionsAndRunsAreValidated) {
  const std::int64_t tm = upload("telemetry_example.csv");
  const std::int64_t aem = upload("truth_example.aem");
  const Json f = js(call("GET", "/v1/files/" + std::to_string(tm)));
  EXPECT_EQ(f.at("format"), "attitude_telemetry_csv") << f.dump();
  EXPECT_EQ(f.dump().find("rejected_mag_not_finite") != std::string::npos, true) << f.dump();
  // Bad requests: 400 with the field, 404, 422.
  Response r = call("POST", "/v1/attitude-runs", Json{{"satellite", sat_}, {"telemetry_file", tm}, {"method", "kalman"}}.dump());
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_NE(r.body.find("mekf+smoother"), std::string::npos) << r.body;
  r = call("POST", "/v1/attitude-runs", Json{{"satellite", sat_}, {"telemetry_file", 999}}.dump());
  EXPECT_EQ(r.status, 404) << r.body;
  r = call("POST", "/v1/attitude-runs", Json{{"satellite", sat_}, {"telemetry_file", aem}}.dump());
  EXPECT_EQ(r.status, 422) << r.body;  // an AEM is not telemetry
  r = call("POST", "/v1/attitude-runs",
           Json{{"satellite", sat_}, {"window", {{"start", "2020-01-01T00:00:00Z"}, {"end", "2020-01-01T01:00:00Z"}}}}.dump());
  EXPECT_EQ(r.status, 422) << r.body;  // no telemetry in that window
  r = call("POST", "/v1/attitude-runs", Json{{"satellite", sat_}, {"telemetry_file", tm}}.dump(), {}, &viewer_);
  EXPECT_EQ(r.status, 403) << r.body;
  // A valid request is a job.
  r = call("POST", "/v1/attitude-runs",
           Json{{"satellite", sat_}, {"window", {{"start", "2025-03-20T11:59:00Z"}, {"end", "2025-03-20T12:01:00Z"}}},
                {"method", "mekf"}, {"smooth", true}, {"truth_file", aem}}.dump());
  EXPECT_EQ(r.status, 202) << r.body;
  EXPECT_EQ(js(r).at("job").at("kind"), "attitude_run") << r.body;
  // Running it here: no OD run and no TLE covers the window, so it fails
  // (422) and leaves no attitude run behind.
  svc_.context().db->with([&](storage::Database& db) {
    AttitudeRunRequest q = parseAttitudeRunRequest(db, Json{{"satellite", sat_}, {"telemetry_file", tm}}, "test");
    try {
      (void)runAttitudeRun(db, q, nullptr);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kUnprocessable) << e.what();
      EXPECT_NE(std::string(e.what()).find("no orbit"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(storage::AttitudeRunStore(db).list({0, 10}).items.empty());
    const auto report = storage::checkDatabase(db);
    EXPECT_TRUE(report.problems.empty()) << report.problems.front();
  });
}

TEST_F(AttitudeRuns, StoredRunsAreListedWithAccuracyAndServedAsJsonCsvAem) {
  const std::int64_t tm = upload("telemetry_example.csv");
  std::int64_t id = 0;
  svc_.context().db->with([&](storage::Database& db) {
    storage::NewAttitudeRun n;
    n.satellite_id = sat_;
    n.method = "quest";
    n.config_json = R"({"method":"quest"})";
    n.software_version = "test";
    n.orbit_source = "elements";
    n.window_start_gps = Instant::fromUtc(2025, 3, 20, 12).gpsSeconds();
    n.window_end_gps = n.window_start_gps + 2;
    n.samples = n.valid_samples = 3;
    n.rmse_deg = 2.0;
    n.max_error_deg = 3.0;
    n.compared_samples = 3;
    n.created_by = "test";
    n.inputs = {{tm, "telemetry"}};
    std::vector<attitude::AttitudeState> st(3);
    for (int i = 0; i < 3; ++i) st[static_cast<std::size_t>(i)].t = Instant::fromUtc(2025, 3, 20, 12, 0, i);
    id = storage::AttitudeRunStore(db).save(n, st, {1.0, 2.0, 3.0});
  });
  const Json list = js(call("GET", "/v1/attitude-runs", {}, {{"satellite", "OGNS-SIM 2U"}}, &viewer_));
  ASSERT_EQ(list.at("items").size(), 1u) << list.dump();
  EXPECT_DOUBLE_EQ(list.at("items")[0].at("accuracy").at("rmse_deg").get<double>(), 2.0);
  const Json one = js(call("GET", "/v1/attitude-runs/" + std::to_string(id), {}, {}, &viewer_));
  EXPECT_EQ(one.at("state_count"), 3);
  EXPECT_EQ(one.at("inputs")[0].at("role"), "telemetry");
  EXPECT_EQ(call("GET", "/v1/attitude-runs/77", {}, {}, &viewer_).status, 404);
  const std::string base = "/v1/attitude-runs/" + std::to_string(id) + "/states";
  const Json j = js(call("GET", base, {}, {}, &viewer_));
  EXPECT_EQ(j.at("count"), 3);
  EXPECT_DOUBLE_EQ(j.at("items")[2].at("error_deg").get<double>(), 3.0);
  const Response csv = call("GET", base, {}, {{"format", "csv"}}, &viewer_);
  EXPECT_EQ(csv.content_type, "text/csv");
  EXPECT_NE(csv.body.find(",error_deg\n"), std::string::npos) << csv.body;
  const Response aem = call("GET", base, {}, {{"format", "aem"}}, &viewer_);
  EXPECT_EQ(aem.status, 200) << aem.body;
  auto src = ingest::TextLineSource::fromMemory("api.aem", aem.body);
  EXPECT_EQ(ingest::readAem(*src).records().size(), 3u);
  const Response bad = call("GET", base, {}, {{"format", "xml"}}, &viewer_);
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("json | csv | aem"), std::string::npos) << bad.body;
  // The OpenAPI document lists the routes.
  const Response oa = call("GET", "/v1/openapi.json", {}, {}, &viewer_);
  EXPECT_NE(oa.body.find("/v1/attitude-runs/{id}/states"), std::string::npos);
}

}  // namespace
}  // namespace ogns::api
