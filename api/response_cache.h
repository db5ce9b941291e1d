#pragma once
// A cache of GET responses that depend only on the database's content
// (flyby predictions, schedules and their commands): operators' consoles poll
// the same queries, and a flyby prediction costs SGP4 and a root search
// while its answer only changes when an element set, a target or a run does.
//
// Validity: every entry carries the database's change token
// (api::DatabaseHandle::changeToken: PRAGMA data_version of one observer
// connection that never writes, so it moves when any other connection — the
// service's writer, an upload's own connection, a job worker, `ogns ingest`
// — commits; without a read pool, the single connection's data_version plus
// its own total changes). Any write anywhere makes every entry stale; a stale
// entry is recomputed on its next request. The token is read before the
// handler starts its read transaction, so a write during the computation
// leaves the entry stale rather than wrong.
// Bounded: least recently used entries are dropped beyond `max_entries` or
// `max_bytes` of bodies; bodies above max_bytes / 8 are not kept.

#include <cstdint>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "api/http.h"
#include "storage/database.h"

namespace ogns::api {

class ResponseCache {
 public:
  ResponseCache() : ResponseCache(1024, 64u << 20) {}
  ResponseCache(std::size_t max_entries, std::size_t max_bytes) : max_entries_(max_entries), max_bytes_(max_bytes) {}

  std::optional<Response> find(const std::string& key, const storage::ChangeToken& token);
  void put(const std::string& key, const storage::ChangeToken& token, const Response& response);

  struct Stats {
    std::uint64_t hits = 0, misses = 0, stale = 0;
    std::size_t entries = 0, bytes = 0;
  };
  Stats stats() const;

 private:
  struct Entry {
    std::string key;
    storage::ChangeToken token;
    Response response;
  };
  void evict();

  const std::size_t max_entries_, max_bytes_;
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // front = most recent
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  std::size_t bytes_ = 0;
  Stats stats_;
};

}  // namespace ogns::api
