#include "server/auth_failure_limiter.h"

namespace ogns::server {

void AuthFailureLimiter::prune(Client& c, Clock::time_point now) const {
  while (!c.failures.empty() && now - c.failures.front() >= limits_.window) c.failures.pop_front();
}

std::optional<long> AuthFailureLimiter::retryAfter(const std::string& client, Clock::time_point now) {
  if (limits_.max_failures <= 0) return std::nullopt;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = clients_.find(client);
  if (it == clients_.end()) return std::nullopt;
  prune(it->second, now);
  if (it->second.failures.size() < static_cast<std::size_t>(limits_.max_failures)) return std::nullopt;
  // Blocked until the oldest counted failure leaves the window.
  const auto wait = it->second.failures.front() + limits_.window - now;
  const long s = static_cast<long>(std::chrono::ceil<std::chrono::seconds>(wait).count());
  return s < 1 ? 1 : s;
}

void AuthFailureLimiter::recordFailure(const std::string& client, Clock::time_point now) {
  if (limits_.max_failures <= 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = clients_.find(client);
  if (it == clients_.end()) {
    while (!order_.empty() && clients_.size() >= limits_.max_clients) {
      clients_.erase(order_.back());
      order_.pop_back();
    }
    order_.push_front(client);
    it = clients_.emplace(client, Client{{}, order_.begin()}).first;
  } else {
    order_.splice(order_.begin(), order_, it->second.lru);
  }
  Client& c = it->second;
  prune(c, now);
  c.failures.push_back(now);
  while (c.failures.size() > static_cast<std::size_t>(limits_.max_failures)) c.failures.pop_front();
}

}  // namespace ogns::server
