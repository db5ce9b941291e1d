#pragma once
// Opening the database a CLI command or the daemon names with --db: the
// parent directory is created first (a fresh machine has no var/), so
// `ogns ingest --db var/ogns.db ...` works as the first command of the tour.

#include <string>

#include "storage/database.h"

namespace ogns::server {

// Creates the parent directory of `path` (not for ":memory:"); throws
// Error(kIo) naming the directory when it cannot.
void ensureDatabaseDir(const std::string& path);

// ensureDatabaseDir, then storage::Database::open (which migrates).
storage::Database openDatabase(const std::string& path);

}  // namespace ogns::server
