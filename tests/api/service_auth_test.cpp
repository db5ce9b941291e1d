// Service-level behaviour without sockets: authentication, roles, audit,
// validation errors, paging, OpenAPI completeness.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/test_database.h"
#include "api/service.h"
#include "storage/audit_log.h"
#include "storage/token_store.h"

namespace ogns::api {
namespace {

using Json = nlohmann::json;

class ServiceFixture : public ::testing::Test {
 protected:
  ServiceFixture() : svc_({":memory:"}, ogns::test::openTestDatabase(), std::chrono::system_clock::now()) {
    svc_.context().db->with([&](storage::Database& db) {
      storage::TokenStore t(db);
      viewer_ = t.create("viewer", storage::Role::kViewer).secret;
      operator_ = t.create("operator", storage::Role::kOperator).secret;
      admin_ = t.create("admin", storage::Role::kAdmin).secret;
    });
  }
  Response call(const std::string& method, const std::string& path, const std::string& token = "",
                const std::string& body = "", std::map<std::string, std::string> query = {}) {
    Request r;
    r.method = method;
    r.path = path;
    r.body = body;
    r.query = std::move(query);
    if (!token.empty()) r.headers["authorization"] = "Bearer " + token;
    return svc_.handle(r);
  }
  static Json body(const Response& r) { return Json::parse(r.body); }

  Service svc_;
  std::string viewer_, operator_, admin_;
};

TEST_F(ServiceFixture, HealthIsPublicEverythingElseNeedsAToken) {
  EXPECT_EQ(call("GET", "/v1/health").status, 200);
  const Response r = call("GET", "/v1/targets");
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(body(r)["error"]["code"], "unauthorized");
  EXPECT_EQ(call("GET", "/v1/targets", "ogns_not-a-real-token-at-all").status, 401);
  EXPECT_EQ(call("GET", "/v1/targets", viewer_).status, 200);
}

TEST_F(ServiceFixture, RolesAreEnforcedAndMutationsAudited) {
  const std::string target = R"({"name":"Halifax","lat_deg":44.6488,"lon_deg":-63.5752})";
  Response r = call("POST", "/v1/targets", viewer_, target);
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(body(r)["error"]["details"]["expected"], "operator");
  r = call("POST", "/v1/targets", operator_, target);
  ASSERT_EQ(r.status, 201) << r.body;
  EXPECT_EQ(body(r)["name"], "Halifax");
  EXPECT_EQ(call("POST", "/v1/targets", operator_, target).status, 409);  // duplicate name
  EXPECT_EQ(call("GET", "/v1/audit", operator_).status, 403);
  r = call("GET", "/v1/audit", admin_);
  ASSERT_EQ(r.status, 200);
  const Json items = body(r)["items"];
  ASSERT_GE(items.size(), 2u);  // 403 and 201 and 409 are all recorded for the operator's calls... and the viewer's 403
  bool saw_created = false;
  for (const auto& a : items) saw_created |= a["status"] == 201 && a["actor"] == "operator";
  EXPECT_TRUE(saw_created);
}

TEST_F(ServiceFixture, RevokedTokensStopWorking) {
  Response r = call("POST", "/v1/tokens", admin_, R"({"name":"temp","role":"viewer"})");
  ASSERT_EQ(r.status, 201);
  const std::string secret = body(r)["token"];
  const auto id = body(r)["id"].get<std::int64_t>();
  EXPECT_EQ(call("GET", "/v1/targets", secret).status, 200);
  EXPECT_EQ(call("DELETE", "/v1/tokens/" + std::to_string(id), admin_).status, 204);
  EXPECT_EQ(call("GET", "/v1/targets", secret).status, 401);
}

TEST_F(ServiceFixture, BadInputIsA4xxWithTheJsonBodyAndChangesNothing) {
  const std::vector<std::string> bad = {
      "",                                                          // empty
      "{",                                                         // malformed
      "[1,2]",                                                     // not an object
      R"({"name":"X","lat_deg":"north","lon_deg":0})",             // wrong type
      R"({"name":"X","lat_deg":95,"lon_deg":0})",                  // out of range
      R"({"name":"X","lat_deg":1e400,"lon_deg":0})",               // huge number
      R"({"name":"X","lat_deg":0,"lon_deg":0,"mask":10})",         // unknown field
      R"({"name":"","lat_deg":0,"lon_deg":0})",                    // empty name
      R"({"name":"X'; DROP TABLE targets; --","lat_deg":0,"lon_deg":0,"min_elevation_deg":-5})",  // SQL-looking + range
      R"({"name":"a\u0000b","lat_deg":0,"lon_deg":0})",            // control character
  };
  for (const std::string& b : bad) {
    const Response r = call("POST", "/v1/targets", operator_, b);
    EXPECT_GE(r.status, 400) << b;
    EXPECT_LT(r.status, 500) << b;
    const Json j = Json::parse(r.body, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.body;
    EXPECT_TRUE(j["error"].contains("code")) << b;
    EXPECT_TRUE(j["error"].contains("message")) << b;
  }
  EXPECT_EQ(body(call("GET", "/v1/targets", viewer_))["items"].size(), 0u);
  EXPECT_EQ(call("GET", "/v1/targets/abc", viewer_).status, 400);
  EXPECT_EQ(call("GET", "/v1/targets/999", viewer_).status, 404);
  EXPECT_EQ(call("GET", "/v1/targets", viewer_, "", {{"limit", "0"}}).status, 400);
  EXPECT_EQ(call("GET", "/v1/jobs", viewer_, "", {{"status", "exploded"}}).status, 400);
}

TEST_F(ServiceFixture, ListsArePaged) {
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(call("POST", "/v1/targets", operator_,
                   Json{{"name", "t" + std::to_string(i)}, {"lat_deg", i}, {"lon_deg", i}}.dump()).status, 201);
  }
  Json p1 = body(call("GET", "/v1/targets", viewer_, "", {{"limit", "3"}}));
  ASSERT_EQ(p1["items"].size(), 3u);
  ASSERT_TRUE(p1["next"].is_string());
  Json p2 = body(call("GET", "/v1/targets", viewer_, "", {{"limit", "3"}, {"after", p1["next"]}}));
  EXPECT_EQ(p2["items"].size(), 2u);
  EXPECT_TRUE(p2["next"].is_null());
}

TEST_F(ServiceFixture, OpenApiDocumentsEveryRoute) {
  const Response r = call("GET", "/v1/openapi.json", viewer_);
  ASSERT_EQ(r.status, 200);
  const Json doc = body(r);
  EXPECT_EQ(doc["openapi"], "3.0.3");
  for (const RouteInfo& route : svc_.router().routes()) {
    std::string m = route.method;
    for (char& c : m) c = static_cast<char>(std::tolower(c));
    EXPECT_TRUE(doc["paths"].contains(route.pattern)) << route.pattern;
    EXPECT_TRUE(doc["paths"][route.pattern].contains(m)) << route.method << " " << route.pattern;
  }
}

TEST_F(ServiceFixture, MetricsAreReported) {
  svc_.recordRequest("GET", "/v1/targets/7", 200, 0.0012);
  const Response r = call("GET", "/metrics", viewer_);
  ASSERT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("ogns_http_requests_total{method=\"GET\",route=\"/v1/targets/{id}\",status=\"200\"} 1"),
            std::string::npos)
      << r.body;
  EXPECT_NE(r.body.find("ogns_http_request_duration_seconds_bucket"), std::string::npos);
}

}  // namespace
}  // namespace ogns::api
