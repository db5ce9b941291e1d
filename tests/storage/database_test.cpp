// Storage foundation: open/create/migrate, transactions roll back on error.

#include "tests/support/test_database.h"
#include "storage/database.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace ogns::storage {
namespace {

TEST(Database, CreatesAndMigratesToTheLatestSchema) {
  Database db = ogns::test::openTestDatabase();
  EXPECT_EQ(db.schemaVersion(), Database::latestSchemaVersion());
  EXPECT_GE(Database::latestSchemaVersion(), 1);
  EXPECT_EQ(db.migrate(), 0);  // idempotent
}

TEST(Database, SettingsAreApplied) {
  OGNS_SKIP_ON_POSTGRES("the SQLite connection PRAGMAs");
  const auto path = std::filesystem::temp_directory_path() / "ogns_settings_test.db";
  std::filesystem::remove(path);
  {
    Database db = Database::open(path.string());
    Statement q = db.prepare("PRAGMA journal_mode");
    ASSERT_TRUE(q.step());
    EXPECT_EQ(q.text(0), "wal");
    Statement fk = db.prepare("PRAGMA foreign_keys");
    ASSERT_TRUE(fk.step());
    EXPECT_EQ(fk.int64(0), 1);
    Statement sync = db.prepare("PRAGMA synchronous");
    ASSERT_TRUE(sync.step());
    EXPECT_EQ(sync.int64(0), 2);  // FULL
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
}

TEST(Database, TransactionRollsBackOnException) {
  Database db = ogns::test::openTestDatabase();
  db.execConstant("CREATE TABLE t(x INTEGER)");
  EXPECT_THROW(db.transaction([&] {
    db.prepare("INSERT INTO t(x) VALUES (?)").bind(1, 42).run();
    throw Error(ErrorCode::kParse, "bad file");
  }),
               Error);
  Statement q = db.prepare("SELECT count(*) FROM t");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.int64(0), 0);
}

TEST(Database, OpenFailureSaysWhatToCheck) {
  OGNS_SKIP_ON_POSTGRES("a SQLite file in a missing directory");
  try {
    Database::open("/nonexistent-dir/ogns.db");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDatabase);
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos);
  }
}

}  // namespace
}  // namespace ogns::storage
