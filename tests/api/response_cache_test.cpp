// The GET response cache (api/response_cache.h): LRU bounds, and through the
// service: a repeated cacheable GET is served from the cache, and any write
// — by the service's own connection or by another connection (a job worker,
// `ogns ingest`) — makes the next request recompute.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "tests/support/test_database.h"
#include "api/response_cache.h"
#include "api/service.h"
#include "storage/satellite_store.h"
#include "storage/token_store.h"

namespace ogns::api {
namespace {

Response body(const std::string& b) {
  Response r;
  r.body = b;
  return r;
}

TEST(ResponseCache, HitsNeedTheSameTokenAndStaleEntriesAreDropped) {
  ResponseCache c;
  const storage::ChangeToken t1{1, 0}, t2{1, 1};
  EXPECT_FALSE(c.find("a", t1));
  c.put("a", t1, body("x"));
  ASSERT_TRUE(c.find("a", t1));
  EXPECT_EQ(c.find("a", t1)->body, "x");
  EXPECT_FALSE(c.find("a", t2));  // stale: dropped
  EXPECT_FALSE(c.find("a", t1));  // and gone
  const auto s = c.stats();
  EXPECT_EQ(s.hits, 2u);
  EXPECT_EQ(s.stale, 1u);
  EXPECT_EQ(s.misses, 2u);
  EXPECT_EQ(s.entries, 0u);
}

TEST(ResponseCache, LeastRecentlyUsedGoesFirstByCountAndBytes) {
  ResponseCache c(2, 800);
  const storage::ChangeToken t{1, 0};
  c.put("a", t, body("1"));
  c.put("b", t, body("2"));
  ASSERT_TRUE(c.find("a", t));  // a is now the most recent
  c.put("c", t, body("3"));     // evicts b
  EXPECT_TRUE(c.find("a", t));
  EXPECT_FALSE(c.find("b", t));
  EXPECT_TRUE(c.find("c", t));
  c.put("big", t, body(std::string(101, 'z')));  // above max_bytes / 8: not kept
  EXPECT_FALSE(c.find("big", t));
  ResponseCache d(10, 800);
  d.put("a", t, body(std::string(90, 'a')));
  d.put("b", t, body(std::string(90, 'b')));
  for (int i = 0; i < 8; ++i) d.put("k" + std::to_string(i), t, body(std::string(90, 'k')));
  EXPECT_LE(d.stats().bytes, 800u);
  EXPECT_FALSE(d.find("a", t));  // the oldest went to keep the bytes bound
}

class ServiceCache : public ::testing::Test {
 protected:
  ServiceCache()
      : path_(ogns::test::testOnPostgres()
                  ? ogns::test::freshTestDatabaseUrl()
                  : (std::filesystem::temp_directory_path() / ("ogns_cache_" + std::to_string(getpid()) + ".db")).string()) {
    if (!ogns::test::testOnPostgres()) std::filesystem::remove(path_);
    svc_ = std::make_unique<Service>(ServiceConfig{path_}, storage::Database::open(path_), std::chrono::system_clock::now());
    token_ = svc_->context().db->with(
        [](storage::Database& db) { return storage::TokenStore(db).create("ops", storage::Role::kOperator).secret; });
  }
  ~ServiceCache() override {
    svc_.reset();
    if (!ogns::test::testOnPostgres()) {
      for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + ext);
    }
  }
  Response call(const std::string& method, const std::string& path, const std::string& body = "",
                std::map<std::string, std::string> query = {}) {
    Request r;
    r.method = method;
    r.path = path;
    r.query = std::move(query);
    r.body = body;
    r.headers["authorization"] = "Bearer " + token_;
    r.headers["content-type"] = "application/json";
    return svc_->handle(r);
  }
  std::string path_, token_;
  std::unique_ptr<Service> svc_;
};

TEST_F(ServiceCache, RepeatedGetIsAHitAndAnyWriteMakesItStale) {
  ResponseCache& cache = svc_->context().cache;
  ASSERT_EQ(call("GET", "/v1/schedules").status, 200);
  ASSERT_EQ(call("GET", "/v1/schedules").status, 200);
  EXPECT_EQ(cache.stats().hits, 1u);
  // A write by another connection (as a job worker or `ogns ingest` makes).
  {
    storage::Database other = storage::Database::open(path_);
    storage::SatelliteRecord s;
    s.name = "OTHER";
    storage::SatelliteStore(other).create(s);
  }
  ASSERT_EQ(call("GET", "/v1/schedules").status, 200);
  EXPECT_EQ(cache.stats().stale, 1u);
  EXPECT_EQ(cache.stats().hits, 1u);
  // A write through the service itself.
  ASSERT_EQ(call("POST", "/v1/targets", R"({"name":"Halifax","lat_deg":44.6488,"lon_deg":-63.5752})").status, 201);
  ASSERT_EQ(call("GET", "/v1/schedules").status, 200);
  EXPECT_EQ(cache.stats().stale, 2u);
  ASSERT_EQ(call("GET", "/v1/schedules").status, 200);
  EXPECT_EQ(cache.stats().hits, 2u);
  // Different query, different entry; non-cacheable routes never enter.
  ASSERT_EQ(call("GET", "/v1/schedules", "", {{"satellite", "OTHER"}}).status, 200);
  ASSERT_EQ(call("GET", "/v1/targets").status, 200);
  ASSERT_EQ(call("GET", "/v1/targets").status, 200);
  EXPECT_EQ(cache.stats().hits, 2u);
  EXPECT_EQ(cache.stats().entries, 2u);
  // What /metrics shows of it.
  const Response m = call("GET", "/metrics");
  ASSERT_EQ(m.status, 200);
  EXPECT_NE(m.body.find("ogns_response_cache_requests_total{outcome=\"hit\"} 2\n"), std::string::npos) << m.body;
  EXPECT_NE(m.body.find("ogns_response_cache_entries 2\n"), std::string::npos) << m.body;
}

}  // namespace
}  // namespace ogns::api
