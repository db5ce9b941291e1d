#pragma once
// Rate limit of failed authentications per client address (issue 18): a
// client whose bearer tokens were refused `max_failures` times within
// `window` gets 429 Too Many Requests (with Retry-After) for every request
// that carries a token, until the oldest of those failures leaves the
// window. This bounds online guessing of tokens (256 random bits each,
// storage/token_store.h, so guessing is hopeless anyway) and keeps a
// misconfigured client with a revoked token from filling the logs and the
// CPU with SHA-256s. Requests without a token (health, the dashboard's files)
// are never limited.
//
// The address is the TCP peer: behind a reverse proxy every client shares the
// proxy's address (X-Forwarded-For is not trusted: any client can send it),
// so the proxy should do its own limiting. Memory is bounded: at most
// `max_clients` addresses are tracked; beyond that the least recently failing
// ones are forgotten.

#include <chrono>
#include <cstddef>
#include <deque>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

namespace ogns::server {

struct AuthFailureLimits {
  int max_failures = 10;                    // refused tokens per address within the window; 0 = no limit
  std::chrono::seconds window{60};          // s
  std::size_t max_clients = 10'000;         // addresses tracked at once
};

class AuthFailureLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit AuthFailureLimiter(AuthFailureLimits limits = {}) : limits_(limits) {}

  // Seconds (>= 1) the client must wait before its next authenticated
  // request, or nullopt when it may send one now.
  std::optional<long> retryAfter(const std::string& client, Clock::time_point now);
  // A token of this client was refused (401).
  void recordFailure(const std::string& client, Clock::time_point now);

  const AuthFailureLimits& limits() const { return limits_; }

 private:
  struct Client {
    std::deque<Clock::time_point> failures;  // the latest max_failures, oldest first
    std::list<std::string>::iterator lru;
  };
  void prune(Client& c, Clock::time_point now) const;

  const AuthFailureLimits limits_;
  std::mutex mutex_;
  std::unordered_map<std::string, Client> clients_;
  std::list<std::string> order_;  // front = most recent failure
};

}  // namespace ogns::server
