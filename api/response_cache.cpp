#include "api/response_cache.h"

namespace ogns::api {

std::optional<Response> ResponseCache::find(const std::string& key, const storage::ChangeToken& token) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = index_.find(key);
  if (it == index_.end()) {
    ++stats_.misses;
    return std::nullopt;
  }
  if (!(it->second->token == token)) {
    ++stats_.stale;
    bytes_ -= it->second->response.body.size();
    lru_.erase(it->second);
    index_.erase(it);
    return std::nullopt;
  }
  lru_.splice(lru_.begin(), lru_, it->second);
  ++stats_.hits;
  return it->second->response;
}

void ResponseCache::put(const std::string& key, const storage::ChangeToken& token, const Response& response) {
  if (response.body.size() > max_bytes_ / 8) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = index_.find(key); it != index_.end()) {
    bytes_ -= it->second->response.body.size();
    lru_.erase(it->second);
    index_.erase(it);
  }
  lru_.push_front(Entry{key, token, response});
  index_[key] = lru_.begin();
  bytes_ += response.body.size();
  evict();
}

void ResponseCache::evict() {
  while (!lru_.empty() && (lru_.size() > max_entries_ || bytes_ > max_bytes_)) {
    bytes_ -= lru_.back().response.body.size();
    index_.erase(lru_.back().key);
    lru_.pop_back();
  }
}

ResponseCache::Stats ResponseCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stats s = stats_;
  s.entries = lru_.size();
  s.bytes = bytes_;
  return s;
}

}  // namespace ogns::api
