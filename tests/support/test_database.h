#pragma once
// The database a storage or API test runs on: SQLite ":memory:" by default,
// or, when OGNS_TEST_DB holds a PostgreSQL URL (the CTest variant 'pg.*',
// tests/CMakeLists.txt, on the throwaway cluster of pg_test_cluster.sh), a
// fresh schema of that database per call (CREATE SCHEMA, then a connection
// whose search_path is that schema), so every test starts from an empty,
// migrated database as with ":memory:". The cluster is removed at the end of
// the run, schemas with it.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "storage/database.h"

namespace ogns::test {

// The PostgreSQL URL of the run, or "" for SQLite.
inline std::string testPostgresUrl() {
  const char* v = std::getenv("OGNS_TEST_DB");
  return v && storage::Database::isPostgresUrl(v) ? std::string(v) : std::string();
}

inline bool testOnPostgres() { return !testPostgresUrl().empty(); }

// A URL (or ":memory:") naming a fresh, empty database for this test.
inline std::string freshTestDatabaseUrl() {
  const std::string url = testPostgresUrl();
  if (url.empty()) return ":memory:";
  static std::atomic<int> counter{0};
  const std::string schema = "t" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  {
    storage::OpenOptions o;
    o.migrate = false;
    storage::Database admin = storage::Database::open(url, o);
    const std::string ddl = "CREATE SCHEMA " + schema;
    admin.execConstant(ddl.c_str());
  }
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "options=-csearch_path%3D" + schema;
}

// Opens (and migrates) a fresh test database on the run's backend.
inline storage::Database openTestDatabase(const storage::OpenOptions& options = {}) {
  return storage::Database::open(freshTestDatabaseUrl(), options);
}

}  // namespace ogns::test

// For tests of SQLite itself (files, VFS, EXPLAIN QUERY PLAN, PRAGMAs).
#define OGNS_SKIP_ON_POSTGRES(why)                                                          \
  do {                                                                                      \
    if (::ogns::test::testOnPostgres()) GTEST_SKIP() << "SQLite-specific test: " << (why); \
  } while (0)
