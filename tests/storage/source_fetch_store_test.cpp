// storage/source_fetch_store (migration 11): the validators of a URL come
// from its newest good fetch whose file is still held, the summary counts
// failures since the last success, retention keeps the newest fetch of each
// URL, and the table's CHECKs refuse a failure without its error.

#include "tests/support/test_database.h"
#include "storage/source_fetch_store.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "storage/database.h"
#include "storage/file_store.h"

namespace ogns::storage {
namespace {

SourceFetchRecord fetch(const std::string& url, FetchOutcome o, const std::string& at) {
  SourceFetchRecord r;
  r.source = "s";
  r.url = url;
  r.started_at = r.finished_at = at;
  r.outcome = o;
  if (o == FetchOutcome::kFailed) r.error = "HTTP 500 (after 3 attempts)";
  if (o != FetchOutcome::kFailed) r.sha256 = sha256Of(url);
  return r;
}

TEST(SourceFetchStore, ValidatorsSummaryAndRetention) {
  Database db = ogns::test::openTestDatabase();
  SourceFetchStore st(db);
  // A failure must carry its error (CHECK).
  SourceFetchRecord bad = fetch("u1", FetchOutcome::kFailed, "2026-12-01T00:00:00.000Z");
  bad.error.reset();
  EXPECT_THROW(st.add(bad), Error);
  // A good fetch without a held file gives no validators.
  SourceFetchRecord ok = fetch("u1", FetchOutcome::kIngested, "2026-12-01T00:00:00.000Z");
  ok.etag = "\"e1\"";
  st.add(ok);
  EXPECT_FALSE(st.lastGood("u1"));
  st.add(fetch("u1", FetchOutcome::kFailed, "2026-12-02T00:00:00.000Z"));
  st.add(fetch("u1", FetchOutcome::kFailed, "2026-12-03T00:00:00.000Z"));
  st.add(fetch("u2", FetchOutcome::kFailed, "2026-12-03T00:00:00.000Z"));
  const SourceFetchSummary s = st.summary("s");
  EXPECT_EQ(s.total, 4);
  EXPECT_EQ(s.failed, 3);
  EXPECT_EQ(s.consecutive_failures, 3);
  ASSERT_TRUE(s.last_success);
  EXPECT_EQ(s.last_success->etag, "\"e1\"");
  EXPECT_EQ(s.last_failure->started_at, "2026-12-03T00:00:00.000Z");
  // Retention: before 12-03, but the newest of each URL stays.
  EXPECT_EQ(st.prune("s", "2026-12-03T00:00:00.000Z"), 2);
  EXPECT_EQ(st.recent("s", 10).size(), 2u);
  EXPECT_EQ(st.prune("s", "2027-01-01T00:00:00.000Z"), 0);
}

}  // namespace
}  // namespace ogns::storage
