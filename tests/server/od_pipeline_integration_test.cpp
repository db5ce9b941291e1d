// The OD pipeline over real HTTP on a loopback server with its job workers:
// upload the GRACE-A observations and broadcast navigation, start an SPS run
// over 01:00-02:00 (POST /v1/od-runs -> 202, the worker runs it), read its
// provenance and states, plan a schedule on its orbit for a target under
// the ground track, approve it (viewer 403, operator 200, twice 409), and
// fetch the commands as CSV.

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "core/frames/geodetic.h"
#include "server/http_server.h"
#include "server/job_workers.h"
#include "storage/satellite_store.h"
#include "storage/token_store.h"
#include "tests/support/test_data.h"

namespace ogns::server {

void registerBuiltinJobs(api::JobRegistry& registry);  // server/builtin_jobs.cpp

namespace {

namespace fs = std::filesystem;
namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using Json = nlohmann::json;

class OdPipelineIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ogns_od_http_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string db = (dir_ / "ogns.db").string();
    service_ = std::make_unique<api::Service>(api::ServiceConfig{db}, storage::Database::open(db),
                                              std::chrono::system_clock::now());
    service_->context().db->with([&](storage::Database& d) {
      storage::TokenStore t(d);
      ops_ = t.create("ops", storage::Role::kOperator).secret;
      viewer_ = t.create("viewer", storage::Role::kViewer).secret;
      storage::SatelliteRecord s;
      s.name = "GRACE-A";
      storage::SatelliteStore(d).create(s);
    });
    registerBuiltinJobs(registry_);
    workers_ = std::make_unique<JobWorkers>(service_->context(), registry_, 1, std::chrono::milliseconds(50));
    workers_->start();
    HttpServerConfig cfg;
    cfg.port = 0;
    cfg.threads = 2;
    cfg.upload_dir = (dir_ / "uploads").string();
    cfg.drain_timeout = std::chrono::milliseconds(2000);
    server_ = std::make_unique<HttpServer>(cfg, *service_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(false); });
  }
  void TearDown() override {
    workers_->stop();
    server_->stop();
    thread_.join();
    server_.reset();
    workers_.reset();
    service_.reset();
    fs::remove_all(dir_);
  }

  template <class Body>
  http::response<http::string_body> send(http::request<Body>& req, const std::string& token) {
    net::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::authorization, "Bearer " + token);
    req.prepare_payload();
    http::write(stream, req);
    beast::flat_buffer buf;
    http::response<http::string_body> res;
    http::read(stream, buf, res);
    return res;
  }
  http::response<http::string_body> upload(const std::string& path, const std::string& name) {
    http::request<http::file_body> req{http::verb::post, "/v1/files?name=" + name, 11};
    req.set(http::field::content_type, "application/octet-stream");
    beast::error_code ec;
    req.body().open(path.c_str(), beast::file_mode::scan, ec);
    EXPECT_FALSE(ec) << ec.message();
    return send(req, ops_);
  }
  http::response<http::string_body> request(http::verb verb, const std::string& target, const Json& body = nullptr,
                                            const std::string* token = nullptr) {
    http::request<http::string_body> req{verb, target, 11};
    if (!body.is_null()) {
      req.set(http::field::content_type, "application/json");
      req.body() = body.dump();
    }
    return send(req, token ? *token : ops_);
  }
  Json get(const std::string& target) { return Json::parse(request(http::verb::get, target).body()); }

  fs::path dir_;
  std::unique_ptr<api::Service> service_;
  api::JobRegistry registry_;
  std::unique_ptr<JobWorkers> workers_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  unsigned short port_ = 0;
  std::string ops_, viewer_;
};

TEST_F(OdPipelineIntegration, UploadRunPlanApproveCommands) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz");
  const auto obs = upload(ogns::test::sharedData("grace-a-2007-080/graa0800.07o.gz"), "graa0800.07o.gz");
  ASSERT_EQ(obs.result_int(), 201) << obs.body();
  const auto nav = upload(ogns::test::sharedData("grace-a-2007-080/brdc0800.07n.gz"), "brdc0800.07n.gz");
  ASSERT_EQ(nav.result_int(), 201) << nav.body();
  const std::int64_t obs_id = Json::parse(obs.body())["file"]["id"], nav_id = Json::parse(nav.body())["file"]["id"];

  const Json window = {{"start", "2007-03-21T00:59:46Z"}, {"end", "2007-03-21T01:59:46Z"}};  // 01:00-02:00 GPST
  const auto started = request(http::verb::post, "/v1/od-runs", {{"satellite", "GRACE-A"}, {"method", "sps"}, {"window", window}});
  ASSERT_EQ(started.result_int(), 202) << started.body();
  const std::string job = "/v1/jobs/" + std::to_string(Json::parse(started.body())["job"]["id"].get<int>());
  EXPECT_EQ(started[http::field::location], job);
  Json j;
  for (int i = 0; i < 600; ++i) {  // <= 60 s
    j = get(job);
    if (j["status"] != "queued" && j["status"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(j["status"], "succeeded") << j.dump();
  const std::int64_t run = j["result"]["run_id"];

  const Json r = get("/v1/od-runs/" + std::to_string(run));
  EXPECT_EQ(r["status"], "succeeded");
  ASSERT_EQ(r["inputs"].size(), 2u) << r.dump();
  EXPECT_EQ(r["inputs"][0]["file_id"], obs_id);
  EXPECT_EQ(r["inputs"][0]["role"], "observations");
  EXPECT_EQ(r["inputs"][1]["file_id"], nav_id);
  EXPECT_EQ(r["inputs"][1]["role"], "broadcast");
  EXPECT_GT(r["state_count"].get<int>(), 300);

  // A target under the ground track at 01:30 GPST, from the run's own states.
  const Json st = get("/v1/od-runs/" + std::to_string(run) + "/states?start=2007-03-21T01:29:30Z&end=2007-03-21T01:30:30Z");
  ASSERT_GT(st["count"].get<int>(), 0);
  const Json& p = st["items"][0]["r_itrf_m"];
  const Geodetic geo = itrfToGeodetic(Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
  const auto target = request(http::verb::post, "/v1/targets",
                              {{"name", "Under"}, {"lat_deg", geo.lat_rad * 180 / M_PI}, {"lon_deg", geo.lon_rad * 180 / M_PI}});
  ASSERT_EQ(target.result_int(), 201) << target.body();

  const auto plan = request(http::verb::post, "/v1/schedules",
                            {{"satellite", "GRACE-A"},
                             {"targets", {"Under"}},
                             {"horizon", {{"start", "2007-03-21T01:10:00Z"}, {"end", "2007-03-21T01:50:00Z"}}},
                             {"source", "od"}});
  ASSERT_EQ(plan.result_int(), 201) << plan.body();
  const Json s = Json::parse(plan.body());
  ASSERT_EQ(s["windows"].size(), 1u);
  EXPECT_EQ(s["provenance"]["runs"][1]["run_id"], run);
  const std::string id = std::to_string(s["id"].get<int>());
  EXPECT_EQ(request(http::verb::post, "/v1/schedules/" + id + "/approve", nullptr, &viewer_).result_int(), 403);
  EXPECT_EQ(request(http::verb::post, "/v1/schedules/" + id + "/approve").result_int(), 200);
  EXPECT_EQ(request(http::verb::post, "/v1/schedules/" + id + "/approve").result_int(), 409);
  const auto csv = request(http::verb::get, "/v1/schedules/" + id + "/commands?format=csv");
  ASSERT_EQ(csv.result_int(), 200);
  EXPECT_EQ(csv[http::field::content_type], "text/csv");
  EXPECT_NE(csv.body().find(",GPS_ON,0\n"), std::string::npos) << csv.body();
  EXPECT_NE(csv.body().find(",ODS_FINE,0\n"), std::string::npos);
  EXPECT_NE(csv.body().find(",GPS_OFF,0\n"), std::string::npos);
}

}  // namespace
}  // namespace ogns::server
