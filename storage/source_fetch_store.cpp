#include "storage/source_fetch_store.h"

#include "core/error.h"

namespace ogns::storage {

namespace {

SourceFetchRecord readRow(Statement& q) {
  SourceFetchRecord r;
  r.id = q.int64(0);
  r.source = q.text(1);
  r.url = q.text(2);
  r.started_at = q.text(3);
  r.finished_at = q.text(4);
  r.attempts = static_cast<int>(q.int64(5));
  if (auto s = q.optInt64(6)) r.http_status = static_cast<int>(*s);
  r.bytes = static_cast<std::uint64_t>(q.int64(7));
  if (!q.isNull(8)) {
    const auto b = q.blob(8);
    if (b.size() == 32) {
      Sha256Digest d{};
      std::copy(b.begin(), b.end(), d.begin());
      r.sha256 = d;
    }
  }
  const auto o = parseFetchOutcome(q.text(9));
  if (!o) throw Error(ErrorCode::kDatabase, "source_fetches: unknown outcome '" + q.text(9) + "'");
  r.outcome = *o;
  r.error = q.optText(10);
  r.etag = q.optText(11);
  r.last_modified = q.optText(12);
  r.file_id = q.optInt64(13);
  return r;
}

}  // namespace

const char* fetchOutcomeName(FetchOutcome o) {
  switch (o) {
    case FetchOutcome::kIngested: return "ingested";
    case FetchOutcome::kAlreadyIngested: return "already_ingested";
    case FetchOutcome::kNotModified: return "not_modified";
    case FetchOutcome::kFailed: return "failed";
  }
  return "failed";
}

std::optional<FetchOutcome> parseFetchOutcome(const std::string& s) {
  if (s == "ingested") return FetchOutcome::kIngested;
  if (s == "already_ingested") return FetchOutcome::kAlreadyIngested;
  if (s == "not_modified") return FetchOutcome::kNotModified;
  if (s == "failed") return FetchOutcome::kFailed;
  return std::nullopt;
}

std::int64_t SourceFetchStore::add(const SourceFetchRecord& r) {
  Statement q = db_.prepare(
      "INSERT INTO source_fetches(source, url, started_at, finished_at, attempts, http_status, bytes, sha256, outcome, "
      "error, etag, last_modified, file_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
  q.bind(1, r.source).bind(2, r.url).bind(3, r.started_at).bind(4, r.finished_at).bind(5, r.attempts);
  if (r.http_status) q.bind(6, *r.http_status);
  else q.bindNull(6);
  q.bind(7, static_cast<std::int64_t>(r.bytes));
  if (r.sha256) q.bindBlob(8, r.sha256->data(), r.sha256->size());
  else q.bindNull(8);
  q.bind(9, fetchOutcomeName(r.outcome)).bind(10, r.error).bind(11, r.etag).bind(12, r.last_modified).bind(13, r.file_id);
  q.step();
  return q.int64(0);
}

std::optional<SourceFetchRecord> SourceFetchStore::lastGood(const std::string& url) const {
  // The newest fetch with a validator whose file is still ingested: a 304
  // carries the validators of the body it confirmed (copied by the runner).
  Statement q = db_.prepare(
      "SELECT f.id, f.source, f.url, f.started_at, f.finished_at, f.attempts, f.http_status, f.bytes, f.sha256, "
      "f.outcome, f.error, f.etag, f.last_modified, f.file_id FROM source_fetches f "
      "JOIN input_files i ON i.id = f.file_id AND i.status = 'ingested' "
      "WHERE f.url = ? AND f.outcome <> 'failed' ORDER BY f.id DESC LIMIT 1");
  q.bind(1, url);
  if (!q.step()) return std::nullopt;
  return readRow(q);
}

SourceFetchSummary SourceFetchStore::summary(const std::string& source) const {
  SourceFetchSummary s;
  {
    Statement q = db_.prepare(
        "SELECT id, source, url, started_at, finished_at, attempts, http_status, bytes, sha256, outcome, error, etag, "
        "last_modified, file_id FROM source_fetches WHERE source = ? ORDER BY id DESC LIMIT 1");
    q.bind(1, source);
    if (q.step()) s.last = readRow(q);
  }
  {
    Statement q = db_.prepare(
        "SELECT id, source, url, started_at, finished_at, attempts, http_status, bytes, sha256, outcome, error, etag, "
        "last_modified, file_id FROM source_fetches WHERE source = ? AND outcome <> 'failed' ORDER BY id DESC LIMIT 1");
    q.bind(1, source);
    if (q.step()) s.last_success = readRow(q);
  }
  {
    Statement q = db_.prepare(
        "SELECT id, source, url, started_at, finished_at, attempts, http_status, bytes, sha256, outcome, error, etag, "
        "last_modified, file_id FROM source_fetches WHERE source = ? AND outcome = 'failed' ORDER BY id DESC LIMIT 1");
    q.bind(1, source);
    if (q.step()) s.last_failure = readRow(q);
  }
  {
    Statement q = db_.prepare(
        "SELECT count(*), coalesce(sum(CASE WHEN outcome = 'failed' THEN 1 ELSE 0 END), 0), "
        "(SELECT count(*) FROM source_fetches g WHERE g.source = ?1 AND g.outcome = 'failed' AND g.id > "
        " coalesce((SELECT max(id) FROM source_fetches h WHERE h.source = ?1 AND h.outcome <> 'failed'), 0)) "
        "FROM source_fetches WHERE source = ?1");
    q.bind(1, source);
    q.step();
    s.total = q.int64(0);
    s.failed = q.int64(1);
    s.consecutive_failures = static_cast<int>(q.int64(2));
  }
  return s;
}

std::vector<SourceFetchRecord> SourceFetchStore::recent(const std::string& source, int limit) const {
  Statement q = db_.prepare(
      "SELECT id, source, url, started_at, finished_at, attempts, http_status, bytes, sha256, outcome, error, etag, "
      "last_modified, file_id FROM source_fetches WHERE source = ? ORDER BY id DESC LIMIT ?");
  q.bind(1, source).bind(2, limit);
  std::vector<SourceFetchRecord> out;
  while (q.step()) out.push_back(readRow(q));
  return out;
}

int SourceFetchStore::prune(const std::string& source, const std::string& before_iso) {
  Statement q = db_.prepare(
      "DELETE FROM source_fetches WHERE source = ?1 AND started_at < ?2 AND id NOT IN "
      "(SELECT max(id) FROM source_fetches WHERE source = ?1 GROUP BY url)");
  q.bind(1, source).bind(2, before_iso);
  q.run();
  return db_.changes();
}

}  // namespace ogns::storage
