// Online backup and integrity checks.

#include "tests/support/test_database.h"
#include "storage/maintenance.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "storage/target_store.h"

namespace ogns::storage {
namespace {

TEST(Maintenance, BackupIsAConsistentCopyAndCheckFindsViolations) {
  OGNS_SKIP_ON_POSTGRES("the SQLite online backup API into a file (PostgreSQLBackend.BackupIsAPgDumpAndCheckIsClean covers pg_dump)");
  const auto dir = std::filesystem::temp_directory_path() / "ogns_maint_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Database db = Database::open((dir / "live.db").string());
  TargetRecord t;
  t.name = "Halifax";
  t.lat_deg = 44.6;
  t.lon_deg = -63.6;
  TargetStore(db).create(t);
  EXPECT_TRUE(checkDatabase(db).ok());
  backupDatabase(db, (dir / "copy.db").string());
  EXPECT_THROW(backupDatabase(db, (dir / "copy.db").string()), Error);  // never overwrites
  Database copy = Database::open((dir / "copy.db").string());
  EXPECT_TRUE(TargetStore(copy).findByName("Halifax"));
  EXPECT_TRUE(checkDatabase(copy).ok());
  // Break an invariant behind the API's back.
  db.execConstant("INSERT INTO jobs(kind, status, params, created_by) VALUES ('x', 'succeeded', '{}', 't')");
  const auto r = checkDatabase(db);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.problems[0].find("finished_at"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ogns::storage
