// POST /v1/adcs-sim-runs and POST /v1/rwa-fits through the service handlers:
// a short scenario run end to end as a job (result = the CLI's summary, read
// back through GET /v1/jobs/{id}), a bad scenario -> 400 naming the field, a
// viewer refused (403), and a wheel fit from inline step records whose result
// names each input's SHA-256 and recovers the simulated parameters.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/support/test_database.h"
#include "api/adcs_jobs.h"
#include "api/service.h"
#include "core/adcs/reaction_wheel.h"
#include "storage/job_store.h"
#include "storage/sha256.h"
#include "storage/token_store.h"
#include "tests/support/test_data.h"

namespace ogns::api {
namespace {

using Json = nlohmann::json;

class AdcsJobs : public ::testing::Test {
 protected:
  AdcsJobs() : svc_({":memory:"}, ogns::test::openTestDatabase(), std::chrono::system_clock::now()) {
    svc_.context().db->with([&](storage::Database& db) {
      storage::TokenStore t(db);
      viewer_ = t.create("viewer", storage::Role::kViewer).secret;
      operator_ = t.create("ops", storage::Role::kOperator).secret;
    });
    registry_.add("adcs_sim", &executeAdcsSimJob);
    registry_.add("rwa_fit", &executeRwaFitJob);
  }
  Response call(const std::string& method, const std::string& path, const std::string& body, const std::string& token) {
    Request r;
    r.method = method;
    r.path = path;
    r.body = body;
    if (method == "POST" && path == "/v1/files") {
      r.body_file = body;  // a path
      r.body.clear();
      r.headers["content-type"] = "application/octet-stream";
      r.query["name"] = "step.csv";
    } else if (!body.empty()) {
      r.headers["content-type"] = "application/json";
    }
    r.headers["authorization"] = "Bearer " + token;
    return svc_.handle(r);
  }
  // Runs every queued job like a server worker, then returns job `id` as GET /v1/jobs/{id} shows it.
  Json runAndGet(std::int64_t id) {
    for (;;) {
      auto job = svc_.context().db->with([](storage::Database& db) { return storage::JobStore(db).claimNext(); });
      if (!job) break;
      runClaimedJob(svc_.context(), registry_, *job);
    }
    const Response r = call("GET", "/v1/jobs/" + std::to_string(id), {}, viewer_);
    EXPECT_EQ(r.status, 200) << r.body;
    return Json::parse(r.body);
  }
  Service svc_;
  JobRegistry registry_;
  std::string viewer_, operator_;
};

// 0.1 orbit of B-dot detumbling at a 2 s period: ~0.1 s of CPU.
const char* kScenario = R"({
  "duration_orbits": 0.1, "control_period_s": 2,
  "spacecraft": {"inertia_kgm2": [1.62e-3, 1.76e-3, 1.84e-3]},
  "initial": {"rate_degps": [10, -10, 5]},
  "controller": {"mode": "detumble"}
})";

TEST_F(AdcsJobs, SimulationRunsAsAJobWithItsSummaryStored) {
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt");
  ::setenv("OGNS_IGRF_COEFFS", test::sharedData("igrf/igrf14coeffs.txt").c_str(), 1);
  const Response r = call("POST", "/v1/adcs-sim-runs", kScenario, operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  const std::int64_t id = Json::parse(r.body).at("job").at("id").get<std::int64_t>();
  const Json j = runAndGet(id);
  ASSERT_EQ(j.at("status"), "succeeded") << j.dump();
  const Json& s = j.at("result");
  EXPECT_EQ(j.at("kind"), "adcs_sim");
  EXPECT_NE(s.at("estimator").get<std::string>().find("truth"), std::string::npos) << s.dump();
  // One sample per 2 s control period over 0.1 orbit.
  EXPECT_NEAR(s.at("samples").get<double>(), 0.1 * s.at("orbit").at("orbital_period_s").get<double>() / 2.0, 3.0);
  EXPECT_GT(s.at("total_energy_J").get<double>(), 0.0);
  EXPECT_LT(s.at("final_rate_BO_degps").get<double>(), 16.0);  // |w| started at 15 deg/s (+ orbit rate)
  for (const char* k : {"mean_power_mW", "peak_power_mW", "detumble_time_s", "within_10deg_after_first_orbit"})
    EXPECT_TRUE(s.contains(k)) << k;
}

// The job stores its time series as a product file; GET
// /v1/adcs-sim-runs/{id}/timeseries serves it as CSV or JSON, every N-th row.
TEST_F(AdcsJobs, SimulationTimeSeriesIsStoredAndServedDecimated) {
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt");
  ::setenv("OGNS_IGRF_COEFFS", test::sharedData("igrf/igrf14coeffs.txt").c_str(), 1);
  const Response post = call("POST", "/v1/adcs-sim-runs", kScenario, operator_);
  ASSERT_EQ(post.status, 202) << post.body;
  const std::int64_t id = Json::parse(post.body).at("job").at("id").get<std::int64_t>();
  const std::string path = "/v1/adcs-sim-runs/" + std::to_string(id) + "/timeseries";
  // Not run yet: 409.
  EXPECT_EQ(call("GET", path, {}, viewer_).status, 409);
  const Json j = runAndGet(id);
  ASSERT_EQ(j.at("status"), "succeeded") << j.dump();
  const Json& ts = j.at("result").at("timeseries");
  const std::int64_t samples = j.at("result").at("samples").get<std::int64_t>();
  EXPECT_EQ(ts.at("rows").get<std::int64_t>(), samples);  // short run: every control period stored
  EXPECT_EQ(ts.at("format"), kAdcsSimSeriesFormat);
  // The file row: a product with its row count.
  const Response f = call("GET", "/v1/files/" + std::to_string(ts.at("file_id").get<std::int64_t>()), {}, viewer_);
  ASSERT_EQ(f.status, 200) << f.body;
  EXPECT_NE(f.body.find(kAdcsSimSeriesFormat), std::string::npos) << f.body;
  // CSV, full and every 10th row.
  auto get = [&](const std::string& query) {
    Request r;
    r.method = "GET";
    r.path = path;
    std::istringstream in(query);
    std::string kv;
    while (std::getline(in, kv, '&'))
      if (!kv.empty()) r.query[kv.substr(0, kv.find('='))] = kv.substr(kv.find('=') + 1);
    r.headers["authorization"] = "Bearer " + viewer_;
    return svc_.handle(r);
  };
  const Response full = get("");
  ASSERT_EQ(full.status, 200) << full.body;
  EXPECT_EQ(full.content_type, "text/csv");
  EXPECT_EQ(full.body.rfind("t_s,qw,qx,qy,qz", 0), 0u);
  EXPECT_EQ(std::count(full.body.begin(), full.body.end(), '\n'), samples + 1);
  const Response dec = get("every=10");
  ASSERT_EQ(dec.status, 200) << dec.body;
  EXPECT_EQ(std::count(dec.body.begin(), dec.body.end(), '\n'), (samples + 9) / 10 + 1);
  // JSON: columns + rows; row k is the sample at k * 10 control periods (2 s each).
  const Response js = get("every=10&format=json");
  ASSERT_EQ(js.status, 200) << js.body;
  const Json d = Json::parse(js.body);
  EXPECT_EQ(d.at("columns").at(0), "t_s");
  EXPECT_EQ(d.at("columns").size(), d.at("rows").at(0).size());
  EXPECT_EQ(d.at("count").get<std::int64_t>(), (samples + 9) / 10);
  EXPECT_DOUBLE_EQ(d.at("rows").at(3).at(0).get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(d.at("step_s").get<double>(), 20.0);
  // Errors: bad every / format 400; unknown job or another kind 404.
  EXPECT_EQ(get("every=0").status, 400);
  EXPECT_EQ(get("every=x").status, 400);
  EXPECT_EQ(get("format=xml").status, 400);
  EXPECT_EQ(call("GET", "/v1/adcs-sim-runs/999/timeseries", {}, viewer_).status, 404);
  // The route is in the OpenAPI document with its query parameters.
  const Json oa = Json::parse(call("GET", "/v1/openapi.json", {}, viewer_).body);
  ASSERT_TRUE(oa.at("paths").contains("/v1/adcs-sim-runs/{id}/timeseries"));
  EXPECT_NE(oa.at("paths").at("/v1/adcs-sim-runs/{id}/timeseries").dump().find("every"), std::string::npos);
}

TEST_F(AdcsJobs, BadScenarioIs400NamingTheFieldAndViewerIsRefused) {
  Json bad = Json::parse(kScenario);
  bad["control_period_s"] = 20;
  Response r = call("POST", "/v1/adcs-sim-runs", bad.dump(), operator_);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_NE(r.body.find("control_period_s"), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("(0, 10]"), std::string::npos) << r.body;
  bad = Json::parse(kScenario);
  bad["controller"]["gain"] = 1;
  r = call("POST", "/v1/adcs-sim-runs", bad.dump(), operator_);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_NE(r.body.find("controller.gain"), std::string::npos) << r.body;
  r = call("POST", "/v1/adcs-sim-runs", kScenario, viewer_);
  EXPECT_EQ(r.status, 403) << r.body;
  r = call("POST", "/v1/rwa-fits", Json{{"records", Json::array({{{"csv", "t,x\n"}}})}}.dump(), viewer_);
  EXPECT_EQ(r.status, 403) << r.body;
  // A bad record: 422 (parse_error, as for uploads) naming the record and the missing column.
  r = call("POST", "/v1/rwa-fits", Json{{"records", Json::array({{{"name", "w1"}, {"csv", "time_s,current_A\n0,1\n"}}})}}.dump(), operator_);
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_NE(r.body.find("\"file\":\"w1\""), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("speed_radps|speed_rpm"), std::string::npos) << r.body;
  // The OpenAPI document (generated from the routes) lists both, operator-only.
  const Json oa = Json::parse(call("GET", "/v1/openapi.json", {}, viewer_).body);
  EXPECT_TRUE(oa.at("paths").contains("/v1/adcs-sim-runs")) << oa.at("paths").dump().substr(0, 300);
  EXPECT_TRUE(oa.at("paths").at("/v1/rwa-fits").contains("post"));
  // No jobs were queued by refused requests.
  const auto n = svc_.context().db->with([](storage::Database& db) { return storage::JobStore(db).list({0, 100}).items.size(); });
  EXPECT_EQ(n, 0u);
}

std::string stepCsv(const adcs::WheelParameters& p, double step_mA, unsigned seed) {
  std::vector<double> u(801, step_mA * 1e-3);
  for (std::size_t k = 0; k < 50; ++k) u[k] = 0.0;
  const auto y = adcs::simulateWheelDiscrete(p, u, 0.01);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.1);
  std::ostringstream f;
  f << "time_s,current_A,speed_radps\n";
  for (std::size_t k = 0; k < u.size(); ++k) f << 0.01 * static_cast<double>(k) << "," << u[k] << "," << y[k] + n(rng) << "\n";
  return f.str();
}

// Tolerance: 2 % on K_tau, b (issue 15's rwa-fit criterion), J given.
TEST_F(AdcsJobs, WheelFitRunsAsAJobWithProvenanceAndTrend) {
  const adcs::WheelParameters p = adcs::lorisWheelTable7();
  const std::string a = stepCsv(p, 500, 1), b = stepCsv(p, -400, 2);
  const Json body{{"records", Json::array({{{"name", "week1.csv"}, {"csv", a}}, {{"name", "week2.csv"}, {"csv", b}}})},
                  {"inertia_kgm2", p.inertia_kgm2}};
  const Response r = call("POST", "/v1/rwa-fits", body.dump(), operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  const Json j = runAndGet(Json::parse(r.body).at("job").at("id").get<std::int64_t>());
  ASSERT_EQ(j.at("status"), "succeeded") << j.dump().substr(0, 2000);
  const Json& res = j.at("result");
  EXPECT_NEAR(res.at("joint_fit").at("torque_constant_NmpA").get<double>(), p.torque_constant_NmpA, 0.02 * p.torque_constant_NmpA);
  EXPECT_NEAR(res.at("joint_fit").at("viscous_Nms").get<double>(), p.viscous_Nms, 0.02 * p.viscous_Nms);
  EXPECT_GT(res.at("joint_fit").at("percent_fit").get<double>(), 90.0);
  ASSERT_EQ(res.at("records").size(), 2u);
  EXPECT_TRUE(res.at("records")[0].contains("fit")) << res.dump();  // each record fitted alone
  EXPECT_TRUE(res.contains("friction_trend")) << res.dump();
  ASSERT_EQ(res.at("inputs").size(), 2u);
  EXPECT_EQ(res.at("inputs")[0].at("name"), "week1.csv");
  EXPECT_EQ(res.at("inputs")[1].at("sha256"), storage::toHex(storage::sha256Of(b)));
}

// An uploaded step record (POST /v1/files detects rwa_step_csv) fitted by file
// id: the result names the file id and its SHA-256 as stored at upload.
TEST_F(AdcsJobs, WheelFitFromAnUploadedFileIsProvenanceLinked) {
  const adcs::WheelParameters p = adcs::lorisWheelTable7();
  const std::string csv = "# wheel 1 step test\n" + stepCsv(p, 300, 3);
  const std::string path = (std::filesystem::temp_directory_path() / "ogns_rwa_step_upload.csv").string();
  std::ofstream(path) << csv;
  Response r = call("POST", "/v1/files", path, operator_);
  ASSERT_EQ(r.status, 201) << r.body;
  const Json f = Json::parse(r.body).at("file");
  EXPECT_EQ(f.at("format"), "rwa_step_csv") << f.dump();
  const std::int64_t fid = f.at("id").get<std::int64_t>();
  r = call("POST", "/v1/rwa-fits", Json{{"files", {fid}}, {"inertia_kgm2", p.inertia_kgm2}}.dump(), operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  const Json j = runAndGet(Json::parse(r.body).at("job").at("id").get<std::int64_t>());
  ASSERT_EQ(j.at("status"), "succeeded") << j.dump().substr(0, 2000);
  const Json& in = j.at("result").at("inputs");
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(in[0].at("file_id"), fid);
  EXPECT_EQ(in[0].at("sha256"), storage::toHex(storage::sha256Of(csv)));
  EXPECT_NEAR(j.at("result").at("joint_fit").at("torque_constant_NmpA").get<double>(), p.torque_constant_NmpA, 0.02 * p.torque_constant_NmpA);
  // An unknown id: 404.
  EXPECT_EQ(call("POST", "/v1/rwa-fits", Json{{"files", {fid + 100}}}.dump(), operator_).status, 404);
}

}  // namespace
}  // namespace ogns::api
