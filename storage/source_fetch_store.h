#pragma once
// The record of every fetch by a scheduled source (migration 11,
// source_fetches): what was asked (source, URL), what came back (HTTP status,
// bytes, SHA-256, validators) and what became of it (outcome, error, the
// ingested file). Written by server/source_runner.h, read by GET /v1/sources,
// `ogns sources list` and the per-source metrics.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.h"
#include "storage/sha256.h"

namespace ogns::storage {

enum class FetchOutcome { kIngested, kAlreadyIngested, kNotModified, kFailed };
const char* fetchOutcomeName(FetchOutcome o);  // "ingested", "already_ingested", "not_modified", "failed"
std::optional<FetchOutcome> parseFetchOutcome(const std::string& s);
inline bool fetchSucceeded(FetchOutcome o) { return o != FetchOutcome::kFailed; }

struct SourceFetchRecord {
  std::int64_t id = 0;
  std::string source;
  std::string url;
  std::string started_at, finished_at;  // ISO 8601 UTC
  int attempts = 1;                     // HTTP requests made, retries included
  std::optional<int> http_status;       // of the last attempt; none: no response
  std::uint64_t bytes = 0;              // body bytes received [B]
  std::optional<Sha256Digest> sha256;   // of the body
  FetchOutcome outcome = FetchOutcome::kFailed;
  std::optional<std::string> error;
  std::optional<std::string> etag, last_modified;
  std::optional<std::int64_t> file_id;
};

// Per source: the newest fetch, the newest success, the newest failure and
// how many fetches failed in a row since the last success.
struct SourceFetchSummary {
  std::optional<SourceFetchRecord> last, last_success, last_failure;
  int consecutive_failures = 0;
  std::int64_t total = 0, failed = 0;
};

class SourceFetchStore {
 public:
  explicit SourceFetchStore(Database& db) : db_(db) {}
  // Inserts the record (id ignored) and returns its id.
  std::int64_t add(const SourceFetchRecord& r);
  // The validators for a conditional GET of `url`: the newest successful
  // fetch of it that brought a body (ingested / already_ingested) whose file
  // is still held, or a 304 after such a fetch.
  std::optional<SourceFetchRecord> lastGood(const std::string& url) const;
  SourceFetchSummary summary(const std::string& source) const;
  // The newest `limit` fetches of a source, newest first.
  std::vector<SourceFetchRecord> recent(const std::string& source, int limit) const;
  // Retention: deletes a source's fetches started before `before_iso`, but
  // always keeps the newest fetch of each URL (its validators). Returns rows deleted.
  int prune(const std::string& source, const std::string& before_iso);

 private:
  Database& db_;
};

}  // namespace ogns::storage
