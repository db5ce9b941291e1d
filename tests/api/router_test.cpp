// Router and error mapping: 404/405 with the JSON error body, path params,
// and the health handler as a pure function.

#include "tests/support/test_database.h"
#include "api/router.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/error_mapping.h"
#include "api/health.h"
#include "api/service.h"

namespace ogns::api {
namespace {

Request get(const std::string& path) {
  Request r;
  r.method = "GET";
  r.path = path;
  return r;
}

TEST(Router, MatchesPatternsAndReportsErrorsAsJson) {
  Router router;
  router.add({"GET", "/v1/files/{id}", "show"}, [](const Request&, const PathParams& p) {
    Response r;
    r.body = nlohmann::json{{"id", p.at("id")}}.dump();
    return r;
  });
  Response ok = router.dispatch(get("/v1/files/17"));
  EXPECT_EQ(ok.status, 200);
  EXPECT_EQ(nlohmann::json::parse(ok.body)["id"], "17");

  Response missing = router.dispatch(get("/v1/nothing"));
  EXPECT_EQ(missing.status, 404);
  auto j = nlohmann::json::parse(missing.body);
  EXPECT_EQ(j["error"]["code"], "not_found");
  EXPECT_TRUE(j["error"].contains("message"));
  EXPECT_TRUE(j["error"].contains("details"));

  Request post = get("/v1/files/17");
  post.method = "POST";
  Response wrong = router.dispatch(post);
  EXPECT_EQ(wrong.status, 405);
  EXPECT_EQ(nlohmann::json::parse(wrong.body)["error"]["code"], "method_not_allowed");
}

TEST(Router, HandlerErrorsBecomeMappedStatuses) {
  Router router;
  router.add({"GET", "/x", ""}, [](const Request&, const PathParams&) -> Response {
    throw Error(ErrorCode::kParse, "bad line", {.file = "a.rnx", .line = 12, .field = "PRN"});
  });
  Response r = router.dispatch(get("/x"));
  EXPECT_EQ(r.status, 422);
  auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["error"]["code"], "parse_error");
  EXPECT_EQ(j["error"]["details"]["file"], "a.rnx");
  EXPECT_EQ(j["error"]["details"]["line"], 12);
}

TEST(Health, ReportsVersionDatabaseSchemaAndUptime) {
  storage::Database db = ogns::test::openTestDatabase();  // before the start time: opening PostgreSQL takes a while
  Service svc({":memory:"}, std::move(db), std::chrono::system_clock::now());
  Request req = get("/v1/health");
  req.received_at = std::chrono::system_clock::now() + std::chrono::seconds(5);
  Response r = svc.handle(req);
  ASSERT_EQ(r.status, 200);
  auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["database"]["schema_version"], storage::Database::latestSchemaVersion());
  EXPECT_NEAR(j["uptime_s"].get<double>(), 5.0, 0.5);
  EXPECT_TRUE(j.contains("version"));
}

TEST(Http, QueryStringDecoding) {
  std::map<std::string, std::string> q;
  ASSERT_TRUE(parseQueryString("a=1&b=x%20y&c=p+q&d", q));
  EXPECT_EQ(q["a"], "1");
  EXPECT_EQ(q["b"], "x y");
  EXPECT_EQ(q["c"], "p q");
  EXPECT_EQ(q["d"], "");
  std::map<std::string, std::string> bad;
  EXPECT_FALSE(parseQueryString("a=%zz", bad));
  EXPECT_FALSE(parseQueryString("a=%2", bad));
}

}  // namespace
}  // namespace ogns::api
