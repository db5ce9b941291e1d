#pragma once
// The SQLite connection of ogns: RAII handle, prepared statements only (no SQL
// assembled from input text), transactions that roll back on exceptions, and
// the connection settings that make the database a safe system of record.
//
// Settings (applied on every open, see Database::open):
//   journal_mode=WAL   readers never block the writer and a crash mid-write
//                      leaves the last committed state intact;
//   synchronous=FULL   every commit is fsync'ed to the WAL: an acknowledged
//                      ingest survives power loss (NORMAL would only survive
//                      an application crash); the cost is one fsync per
//                      transaction and we commit once per file;
//   foreign_keys=ON    rows never point at deleted parents;
//   busy_timeout=5000  a second writer waits up to 5 s before SQLITE_BUSY,
//                      which then becomes a "database busy" error saying who
//                      to look for (throwSqlite);
//   journal_size_limit=64 MiB
//                      a large ingest grows the WAL to the size of its one
//                      transaction (~2x the data written); after the next
//                      checkpoint the file is truncated back to 64 MiB instead
//                      of keeping its high-water mark on disk forever.
// Left at SQLite's defaults, measured (bench/RESULTS.md, storage section):
//   cache_size (2 MB) and temp_store (file): a GRACE-A day ingest is one
//   sequential append per table whose pages are written once, and every read
//   query is an index range scan in index order (no temp sort), so a larger
//   cache or in-memory temp store changed nothing measurable while costing
//   memory per connection; synchronous=FULL costs one fsync per committed
//   file, a few ms of a 0.1-1 s ingest.
// Errors: every SQLite failure becomes Error(kDatabase) whose message says
// what happened in operator terms and what to do (disk full: free space and
// retry; I/O error: check the disk; busy: another writer; corrupt: restore a
// backup), with the SQLite code in the context (field "sqlite").

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace ogns::storage {

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(std::exchange(o.stmt_, nullptr)) {}
  Statement& operator=(Statement&& o) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int idx, std::int64_t v);
  Statement& bind(int idx, int v) { return bind(idx, static_cast<std::int64_t>(v)); }
  Statement& bind(int idx, double v);
  Statement& bind(int idx, std::string_view v);
  Statement& bind(int idx, const char* v) { return bind(idx, std::string_view(v)); }
  Statement& bind(int idx, const std::string& v) { return bind(idx, std::string_view(v)); }
  Statement& bindBlob(int idx, const void* data, std::size_t size);
  Statement& bindNull(int idx);
  template <class T>
  Statement& bind(int idx, const std::optional<T>& v) {
    return v ? bind(idx, *v) : bindNull(idx);
  }

  // Steps once: true when a row is available, false when done.
  bool step();
  // Steps to completion, for statements without result rows.
  void run();
  void reset();

  bool isNull(int col) const;
  std::int64_t int64(int col) const;
  double real(int col) const;
  std::string text(int col) const;
  std::vector<unsigned char> blob(int col) const;
  std::optional<std::int64_t> optInt64(int col) const;
  std::optional<double> optReal(int col) const;
  std::optional<std::string> optText(int col) const;

  sqlite3_stmt* handle() const { return stmt_; }

 private:
  void check(int rc, const char* what) const;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

struct OpenOptions {
  bool create = true;         // create the file when missing
  bool read_only = false;
  int busy_timeout_ms = 5000;
  bool migrate = true;        // apply pending migrations on open
  std::string vfs;            // SQLite VFS name; empty = the default (tests inject faults through their own)
};

// What changed in the database since an earlier reading: PRAGMA
// data_version (moves when another connection commits) and this
// connection's total changes (moves when it writes). Equal tokens mean the
// same content as seen by this connection (api/response_cache.h).
struct ChangeToken {
  std::int64_t data_version = -1;
  std::int64_t own_changes = -1;
  bool operator==(const ChangeToken&) const = default;
};

class Database {
 public:
  // Opens (and by default creates and migrates) the database at `path`.
  // ":memory:" gives a private in-memory database for tests.
  static Database open(const std::string& path, const OpenOptions& options = {});

  Database(Database&& o) noexcept : db_(std::exchange(o.db_, nullptr)), path_(std::move(o.path_)) {}
  Database& operator=(Database&& o) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

  Statement prepare(std::string_view sql) const { return Statement(db_, sql); }
  // For constant SQL text only (DDL, PRAGMA); never for input-derived text.
  void execConstant(const char* sql) const;

  ChangeToken changeToken() const;

  // Highest applied migration number (0 for an empty database).
  int schemaVersion() const;
  // The schema version this build knows.
  static int latestSchemaVersion();
  // Applies pending migrations, each in its own transaction. Returns how many ran.
  int migrate();

  // Runs f() inside BEGIN IMMEDIATE ... COMMIT; rolls back and rethrows on any
  // exception, so a failed operation leaves the database as it was. Nested
  // calls (already inside a transaction) use a SAVEPOINT, so a failing inner
  // step undoes only itself and the outer transaction decides.
  template <class F>
  auto transaction(F&& f) {
    const bool nested = sqlite3_get_autocommit(db_) == 0;
    execConstant(nested ? "SAVEPOINT ogns_nested" : "BEGIN IMMEDIATE");
    try {
      if constexpr (std::is_void_v<decltype(f())>) {
        f();
        execConstant(nested ? "RELEASE ogns_nested" : "COMMIT");
      } else {
        auto result = f();
        execConstant(nested ? "RELEASE ogns_nested" : "COMMIT");
        return result;
      }
    } catch (...) {
      if (nested) {
        sqlite3_exec(db_, "ROLLBACK TO ogns_nested; RELEASE ogns_nested", nullptr, nullptr, nullptr);
      } else {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      }
      throw;
    }
  }

  std::int64_t lastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }
  int changes() const { return sqlite3_changes(db_); }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::string path_;
};

// Throws ogns::Error(kDatabase) carrying SQLite's message and extended code,
// with an operator-level explanation for disk full, I/O errors, busy,
// read-only and corrupt databases.
[[noreturn]] void throwSqlite(sqlite3* db, int rc, const std::string& what);
// "SQLITE_FULL", "SQLITE_IOERR_FSYNC", ... for an (extended) result code.
std::string sqliteCodeName(int extended_rc);

}  // namespace ogns::storage
