#include "storage/database.h"

#include <chrono>
#include <string>
#include <thread>

#include "core/error.h"
#include "storage/migrations.h"

namespace ogns::storage {

bool Database::isPostgresUrl(std::string_view path) {
  return path.starts_with("postgresql://") || path.starts_with("postgres://");
}

Database Database::open(const std::string& path, const OpenOptions& options) {
  const bool pg = isPostgresUrl(path);
  Database out(pg ? openPostgresBackend(path, options) : openSqliteBackend(path, options),
               pg ? redactPostgresUrl(path) : path);
  if (options.migrate && !options.read_only) out.migrate();
  return out;
}

Database::~Database() = default;

bool ConnectionBackend::waitForNotification(int timeout_ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
  return false;
}

void ConnectionBackend::backupTo(const std::string& path) {
  throw Error(ErrorCode::kDatabase, "backup into " + path + ": not implemented for this backend");
}

void Database::finishTransaction(bool nested) const {
  if (nested) execConstant("RELEASE ogns_nested");
  else impl_->commit();
}

void Database::abortTransaction(bool nested) const noexcept {
  if (nested) {
    try {
      execConstant("ROLLBACK TO ogns_nested");
      execConstant("RELEASE ogns_nested");
    } catch (...) {
      // The outer transaction's own rollback undoes everything anyway.
    }
  } else {
    impl_->rollback();
  }
}

ChangeToken Database::changeToken() const { return impl_->changeToken(); }

int Database::schemaVersion() const {
  if (!impl_->tableExists("schema_migrations")) return 0;
  Statement q = prepare("SELECT coalesce(max(version), 0) FROM schema_migrations");
  q.step();
  return static_cast<int>(q.int64(0));
}

int Database::latestSchemaVersion() {
  const auto& m = migrations();
  return m.empty() ? 0 : m.back().version;
}

int Database::migrate() {
  impl_->lockMigrations();
  struct Unlock {
    ConnectionBackend& c;
    ~Unlock() { c.unlockMigrations(); }
  } unlock{*impl_};
  impl_->beforeMigrate();
  const std::string ledger = impl_->translateDdl(
      "CREATE TABLE IF NOT EXISTS schema_migrations ("
      " version INTEGER PRIMARY KEY, name TEXT NOT NULL, applied_at TEXT NOT NULL) STRICT;");
  execConstant(ledger.c_str());  // sql-constant: constant DDL in the backend's dialect
  const int current = schemaVersion();
  if (current > latestSchemaVersion()) {
    throw Error(ErrorCode::kDatabase,
                "database schema version " + std::to_string(current) + " is newer than this ogns build knows (" +
                    std::to_string(latestSchemaVersion()) + "); upgrade ogns or use a backup");
  }
  int applied = 0;
  for (const Migration& m : migrations()) {
    if (m.version <= current) continue;
    transaction([&] {
      const std::string ddl = impl_->translateDdl(m.sql);
      execConstant(ddl.c_str());  // sql-constant: the constant migrations in the backend's dialect
      prepare("INSERT INTO schema_migrations(version, name, applied_at) VALUES (?, ?, strftime('%Y-%m-%dT%H:%M:%fZ','now'))")
          .bind(1, m.version)
          .bind(2, m.name)
          .run();
    });
    ++applied;
  }
  return applied;
}

}  // namespace ogns::storage
