#pragma once
// Opening the database a CLI command or the daemon names with --db: the
// parent directory is created first (a fresh machine has no var/), so
// `ogns ingest --db var/ogns.db ...` works as the first command of the tour.

#include <filesystem>
#include <string>

#include "storage/database.h"

namespace ogns::server {

// `path` is a SQLite file, ":memory:" or a PostgreSQL URL (postgresql://...,
// issue 18: several daemons and workers share one database).
//
// Creates the parent directory of `path` (not for ":memory:" or a URL); throws
// Error(kIo) naming the directory when it cannot.
void ensureDatabaseDir(const std::string& path);

// Where files that live "beside the database" go (the demo scenario, the
// spool): the file's directory; the temporary directory for ":memory:";
// var/ for a PostgreSQL URL.
std::filesystem::path databaseSideDir(const std::string& path);

// ensureDatabaseDir, then storage::Database::open (which migrates).
storage::Database openDatabase(const std::string& path);

}  // namespace ogns::server
