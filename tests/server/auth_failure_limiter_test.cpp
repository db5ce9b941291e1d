// Rate limit of refused tokens per client address (server/auth_failure_limiter.h)
// and the loopback test that decides whether a plain-HTTP token is refused
// (server/http_server.h). The end-to-end checks with curl and openssl are in
// tests/security/https_checks.sh.

#include "server/auth_failure_limiter.h"

#include <gtest/gtest.h>

#include "server/http_server.h"

namespace ogns::server {
namespace {

using namespace std::chrono_literals;
using Clock = AuthFailureLimiter::Clock;

TEST(AuthFailureLimiter, BlocksAfterTheLimitUntilTheOldestFailureLeavesTheWindow) {
  AuthFailureLimiter lim({.max_failures = 3, .window = 60s});
  const Clock::time_point t0{};
  EXPECT_FALSE(lim.retryAfter("10.0.0.1", t0));
  lim.recordFailure("10.0.0.1", t0);
  lim.recordFailure("10.0.0.1", t0 + 10s);
  EXPECT_FALSE(lim.retryAfter("10.0.0.1", t0 + 11s));  // 2 of 3
  lim.recordFailure("10.0.0.1", t0 + 20s);
  ASSERT_TRUE(lim.retryAfter("10.0.0.1", t0 + 21s));
  EXPECT_EQ(*lim.retryAfter("10.0.0.1", t0 + 21s), 39);  // t0 + 60 s - (t0 + 21 s)
  EXPECT_FALSE(lim.retryAfter("10.0.0.2", t0 + 21s));   // per address
  EXPECT_FALSE(lim.retryAfter("10.0.0.1", t0 + 60s));   // the first failure left the window
  lim.recordFailure("10.0.0.1", t0 + 61s);               // and one more failure blocks again
  ASSERT_TRUE(lim.retryAfter("10.0.0.1", t0 + 61s));
  EXPECT_EQ(*lim.retryAfter("10.0.0.1", t0 + 61s), 9);   // until t0 + 10 s + 60 s
  EXPECT_GE(*lim.retryAfter("10.0.0.1", t0 + 69s + 900ms), 1);  // never "retry after 0"
}

TEST(AuthFailureLimiter, ZeroMeansNoLimitAndMemoryIsBounded) {
  AuthFailureLimiter off({.max_failures = 0});
  for (int i = 0; i < 100; ++i) off.recordFailure("a", Clock::time_point{});
  EXPECT_FALSE(off.retryAfter("a", Clock::time_point{}));
  AuthFailureLimiter lim({.max_failures = 1, .window = 60s, .max_clients = 2});
  const Clock::time_point t{};
  lim.recordFailure("a", t);
  lim.recordFailure("b", t);
  lim.recordFailure("c", t);  // forgets the least recently failing: a
  EXPECT_FALSE(lim.retryAfter("a", t));
  EXPECT_TRUE(lim.retryAfter("b", t));
  EXPECT_TRUE(lim.retryAfter("c", t));
}

TEST(LoopbackAddress, OnlyLoopbackCounts) {
  for (const char* a : {"127.0.0.1", "127.0.0.2", "127.255.0.9", "::1", "::ffff:127.0.0.1"}) EXPECT_TRUE(isLoopbackAddress(a)) << a;
  for (const char* a : {"0.0.0.0", "::", "192.0.2.2", "10.0.0.1", "fd00::2", "::ffff:10.0.0.1", "localhost", ""}) {
    EXPECT_FALSE(isLoopbackAddress(a)) << a;
  }
}

}  // namespace
}  // namespace ogns::server
