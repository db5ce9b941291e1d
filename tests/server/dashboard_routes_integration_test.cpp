// The routes the dashboard added (api/routes_dashboard.cpp), on the demo
// scenario (server/demo_scenario.h: a simulated 500 km Sun-synchronous
// CubeSat day with its truth SP3, a smoothed RDEKF run, a fitted TLE, a
// draft schedule over eight cities):
//   GET /v1/whoami                 the caller's role, for each role;
//   GET /v1/satellites/{id}/track  sub-satellite points: the count the step
//                                  gives, heights of a 500 km orbit, latitudes
//                                  up to 180 - 97.4 deg (the inclination), and
//                                  at every flyby's culmination time the point
//                                  lies within the ground range a 20 deg mask
//                                  allows from 500 km (~1200 km; 1500 km bound);
//   GET /v1/od-runs/{id}/errors    the error series against the truth: its RMSE
//                                  is the run's stored truth_pos_rmse_m (same
//                                  evaluation, 1e-9 relative), decimation bounds
//                                  the count.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "api/service.h"
#include "core/time/instant.h"
#include "server/demo_scenario.h"
#include "storage/token_store.h"

namespace ogns::server {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

class DashboardRoutesIntegration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("ogns_dash_routes_" + std::to_string(::getpid())));
    svc_ = new api::Service({":memory:"}, storage::Database::open(":memory:"), std::chrono::system_clock::now());
    demo_ = new DemoSummary(loadDemoScenario(svc_->context(), *dir_));
    svc_->context().db->with([&](storage::Database& db) {
      storage::TokenStore t(db);
      viewer_ = new std::string(t.create("v", storage::Role::kViewer).secret);
      admin_ = new std::string(t.create("a", storage::Role::kAdmin).secret);
    });
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete svc_;
    delete demo_;
    delete dir_;
    delete viewer_;
    delete admin_;
  }
  static api::Response call(const std::string& path, const std::string& token,
                            std::map<std::string, std::string> q = {}) {
    api::Request r;
    r.method = "GET";
    r.path = path;
    r.query = std::move(q);
    r.headers["authorization"] = "Bearer " + token;
    return svc_->handle(r);
  }
  static Json js(const api::Response& r) { return Json::parse(r.body); }

  static inline api::Service* svc_ = nullptr;
  static inline DemoSummary* demo_ = nullptr;
  static inline fs::path* dir_ = nullptr;
  static inline std::string* viewer_ = nullptr;
  static inline std::string* admin_ = nullptr;
};

TEST_F(DashboardRoutesIntegration, WhoAmITellsEachRole) {
  ASSERT_TRUE(demo_->loaded);
  EXPECT_EQ(js(call("/v1/whoami", *viewer_)).at("role"), "viewer");
  EXPECT_EQ(js(call("/v1/whoami", demo_->token)).at("role"), "operator");
  const Json a = js(call("/v1/whoami", *admin_));
  EXPECT_EQ(a.at("role"), "admin");
  EXPECT_EQ(a.at("name"), "a");
  EXPECT_EQ(call("/v1/whoami", "ogns_no-such-token").status, 401);
}

TEST_F(DashboardRoutesIntegration, TrackPassesOverTheFlybysTargets) {
  const std::string sat = "/v1/satellites/" + std::to_string(demo_->satellite_id) + "/track";
  const api::Response r =
      call(sat, *viewer_, {{"start", demo_->plan_start}, {"end", demo_->plan_stop}, {"step_s", "10"}});
  ASSERT_EQ(r.status, 200) << r.body;
  const Json tr = js(r);
  EXPECT_EQ(tr.at("source"), "sgp4");
  ASSERT_EQ(tr.at("count"), 86400 / 10 + 1);
  double max_lat = 0.0;
  for (const Json& p : tr.at("items")) {
    max_lat = std::max(max_lat, std::abs(p.at("lat_deg").get<double>()));
    EXPECT_GT(p.at("height_m").get<double>(), 450e3);
    EXPECT_LT(p.at("height_m").get<double>(), 560e3);
  }
  EXPECT_GT(max_lat, 80.0);
  EXPECT_LT(max_lat, 83.5);
  const Json sched = js(call("/v1/schedules/" + std::to_string(demo_->schedule_id), *viewer_));
  const Json targets = js(call("/v1/targets", *viewer_)).at("items");
  const Instant t0 = Instant::parseIso8601(demo_->plan_start);
  int checked = 0;
  for (const Json& w : sched.at("windows")) {
    for (const Json& f : w.at("reasons")) {
      const double mid = 0.5 * ((Instant::parseIso8601(f.at("rise").get<std::string>()) - t0).toSeconds() +
                                (Instant::parseIso8601(f.at("set").get<std::string>()) - t0).toSeconds());
      // A flyby in progress at the horizon's end (the last window) culminates after it.
      const auto k = static_cast<std::size_t>(std::lround(mid / 10.0));
      if (mid < 0.0 || k >= tr.at("items").size()) continue;
      const Json& p = tr.at("items").at(k);
      const Json* tgt = nullptr;
      for (const Json& t : targets)
        if (t.at("id") == f.at("target_id")) tgt = &t;
      ASSERT_NE(tgt, nullptr);
      // Great-circle distance on a 6371 km sphere (enough for a 1500 km bound).
      const double d2r = std::numbers::pi / 180.0;
      const double la1 = p.at("lat_deg").get<double>() * d2r, la2 = (*tgt).at("lat_deg").get<double>() * d2r;
      const double dlo = (p.at("lon_deg").get<double>() - (*tgt).at("lon_deg").get<double>()) * d2r;
      const double c = std::sin(la1) * std::sin(la2) + std::cos(la1) * std::cos(la2) * std::cos(dlo);
      const double km = 6371.0 * std::acos(std::clamp(c, -1.0, 1.0));
      EXPECT_LT(km, 1500.0) << f.dump();
      ++checked;
    }
  }
  EXPECT_GE(checked, demo_->flybys - 2);
  EXPECT_EQ(call(sat, *viewer_, {{"start", demo_->plan_start}}).status, 400);
  EXPECT_EQ(call(sat, *viewer_, {{"start", demo_->plan_stop}, {"end", demo_->plan_start}}).status, 400);
  EXPECT_EQ(call(sat, *viewer_, {{"start", demo_->plan_start}, {"end", demo_->plan_stop}, {"step_s", "0"}}).status,
            400);
  EXPECT_EQ(
      call("/v1/satellites/999/track", *viewer_, {{"start", demo_->plan_start}, {"end", demo_->plan_stop}}).status,
      404);
  // Before the only element set's epoch: nothing to propagate from.
  EXPECT_EQ(call(sat, *viewer_, {{"start", demo_->start}, {"end", demo_->od_start}}).status, 422);
}

TEST_F(DashboardRoutesIntegration, ErrorsAgainstTheTruthMatchTheRunsMetric) {
  const std::string run = "/v1/od-runs/" + std::to_string(demo_->od_run_id);
  const Json meta = js(call(run, *viewer_));
  const Json e = js(call(run + "/errors", *viewer_));
  ASSERT_TRUE(e.at("truth").get<bool>()) << e.dump();
  EXPECT_NEAR(e.at("position_rmse_m").get<double>(), meta.at("metrics").at("truth_pos_rmse_m").get<double>(),
              1e-9 * meta.at("metrics").at("truth_pos_rmse_m").get<double>());
  EXPECT_LE(e.at("count").get<int>(), 2000);
  EXPECT_GT(e.at("count").get<int>(), 1000);
  double max_e = 0.0;
  for (const Json& x : e.at("items")) max_e = std::max(max_e, x.at("position_error_m").get<double>());
  EXPECT_LE(max_e, e.at("position_max_m").get<double>());
  EXPECT_LE(js(call(run + "/errors", *viewer_, {{"max_points", "10"}})).at("count").get<int>(), 10);
  EXPECT_EQ(call("/v1/od-runs/999/errors", *viewer_).status, 404);
  EXPECT_EQ(call(run + "/errors", *viewer_, {{"max_points", "0"}}).status, 400);
}

}  // namespace
}  // namespace ogns::server
