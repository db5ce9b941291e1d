#pragma once
// Database maintenance: online backup, integrity checks, migration status.

#include <string>
#include <vector>

#include "storage/database.h"

namespace ogns::storage {

// Copies the live database to `path` with SQLite's online backup API
// (consistent snapshot while the daemon keeps running); on PostgreSQL runs
// pg_dump --format=custom (a consistent snapshot too; restore with
// pg_restore). Refuses to overwrite an existing file. Throws
// Error(kIo/kDatabase).
void backupDatabase(Database& db, const std::string& path);

struct CheckReport {
  std::vector<std::string> problems;  // empty = healthy
  int schema_version = 0;
  int latest_schema_version = 0;
  bool ok() const { return problems.empty(); }
};

// PRAGMA integrity_check, PRAGMA foreign_key_check, and ogns invariants:
// jobs (no finished job without finished_at, no running job without
// started_at), files (no ingested file without its completed archive, the
// archive's chunks complete and hashing to the recorded SHA-256, no data
// row without an ingested file, no failed attempt with anything but its
// error, record counts equal to the stored rows), provenance (run inputs
// are ingested files, schedules have their run), and a schema version this
// build knows.
CheckReport checkDatabase(Database& db);

}  // namespace ogns::storage
