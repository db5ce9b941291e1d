#pragma once
// The database connection of ogns (SQLite by default, PostgreSQL for
// scale-out, issue 18; see "Backends" below): RAII handle, prepared statements only (no SQL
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

// Backends (issue 18): Database and Statement are thin handles on a backend
// interface (ConnectionBackend / StatementBackend below) with two
// implementations: SQLite (storage/sqlite_backend.cpp, the default, every
// setting above) and PostgreSQL over libpq (storage/postgres_backend.cpp,
// selected by a postgresql:// or postgres:// URL). The stores keep one SQL
// text: the PostgreSQL backend translates SQLite-style '?' / '?N'
// placeholders to '$N' at prepare, the migrations' SQLite DDL to PostgreSQL
// DDL when applying them (INTEGER -> BIGINT, INTEGER PRIMARY KEY -> identity,
// REAL -> DOUBLE PRECISION, BLOB -> BYTEA, triggers -> PL/pgSQL functions),
// provides strftime('%Y-%m-%dT%H:%M:%fZ','now') as a SQL function, words
// constraint errors as SQLite does ("UNIQUE constraint failed: t.c"), and
// serialises write transactions with a transaction-level advisory lock (the
// semantics of SQLite's BEGIN IMMEDIATE, so the stores' read-then-write
// steps stay correct with several processes).

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace ogns::storage {

enum class Backend { kSqlite, kPostgres };

// What changed in the database since an earlier reading. SQLite: PRAGMA
// data_version (moves when another connection commits) and this
// connection's total changes (moves when it writes). PostgreSQL: the
// ogns_change_counter row, bumped by every committed write of an ogns
// process (any replica), and this connection's own writes. Equal tokens mean
// the same content as seen by this connection (api/response_cache.h).
struct ChangeToken {
  std::int64_t data_version = -1;
  std::int64_t own_changes = -1;
  bool operator==(const ChangeToken&) const = default;
};

// One prepared statement of a backend. Parameters and columns as in Statement.
class StatementBackend {
 public:
  virtual ~StatementBackend() = default;
  virtual void bindInt64(int idx, std::int64_t v) = 0;
  virtual void bindDouble(int idx, double v) = 0;
  virtual void bindText(int idx, std::string_view v) = 0;
  virtual void bindBlob(int idx, const void* data, std::size_t size) = 0;
  virtual void bindNull(int idx) = 0;
  virtual bool step() = 0;
  virtual void reset() = 0;
  virtual bool isNull(int col) const = 0;
  virtual std::int64_t int64(int col) const = 0;
  virtual double real(int col) const = 0;
  virtual std::string text(int col) const = 0;
  // Valid until the next step() or reset().
  virtual std::span<const unsigned char> blobView(int col) const = 0;
};

// One connection of a backend.
class ConnectionBackend {
 public:
  virtual ~ConnectionBackend() = default;
  virtual Backend kind() const = 0;
  virtual std::unique_ptr<StatementBackend> prepare(std::string_view sql) = 0;
  // Constant SQL text (may hold several statements).
  virtual void exec(const char* sql) = 0;
  virtual bool inTransaction() const = 0;
  // Outermost write transaction: SQLite BEGIN IMMEDIATE; PostgreSQL BEGIN +
  // the writers' advisory lock.
  virtual void begin() = 0;
  virtual void commit() = 0;
  virtual void rollback() noexcept = 0;
  virtual ChangeToken changeToken() = 0;
  virtual std::int64_t lastInsertRowId() = 0;
  virtual int changes() const = 0;
  virtual bool tableExists(const char* name) = 0;
  // The migrations' SQLite DDL in this backend's dialect.
  virtual std::string translateDdl(const std::string& sqlite_ddl) const = 0;
  // Idempotent set-up run before the migrations (PostgreSQL: the SQLite
  // compatibility functions), and a lock held while migrating (several
  // replicas starting at once).
  virtual void beforeMigrate() {}
  virtual void lockMigrations() {}
  virtual void unlockMigrations() noexcept {}
  virtual sqlite3* sqliteHandle() const { return nullptr; }
  // A consistent copy of the whole database into a new file (PostgreSQL:
  // pg_dump; the SQLite backup is storage/maintenance.cpp's).
  virtual void backupTo(const std::string& path);
  // Wake-ups between processes (PostgreSQL LISTEN/NOTIFY; SQLite has none:
  // listen and notify do nothing and waitForNotification sleeps the
  // timeout). waitForNotification returns true when a notification on a
  // listened channel arrived within timeout_ms.
  virtual void listen(const char* channel) { (void)channel; }
  virtual void notify(const char* channel) { (void)channel; }
  virtual bool waitForNotification(int timeout_ms);
};

class Statement {
 public:
  Statement() = default;
  explicit Statement(std::unique_ptr<StatementBackend> impl) : impl_(std::move(impl)) {}
  Statement(Statement&&) noexcept = default;
  Statement& operator=(Statement&&) noexcept = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int idx, std::int64_t v) { impl_->bindInt64(idx, v); return *this; }
  Statement& bind(int idx, int v) { return bind(idx, static_cast<std::int64_t>(v)); }
  Statement& bind(int idx, double v) { impl_->bindDouble(idx, v); return *this; }
  Statement& bind(int idx, std::string_view v) { impl_->bindText(idx, v); return *this; }
  Statement& bind(int idx, const char* v) { return bind(idx, std::string_view(v)); }
  Statement& bind(int idx, const std::string& v) { return bind(idx, std::string_view(v)); }
  Statement& bindBlob(int idx, const void* data, std::size_t size) { impl_->bindBlob(idx, data, size); return *this; }
  Statement& bindNull(int idx) { impl_->bindNull(idx); return *this; }
  template <class T>
  Statement& bind(int idx, const std::optional<T>& v) {
    return v ? bind(idx, *v) : bindNull(idx);
  }

  // Steps once: true when a row is available, false when done.
  bool step() { return impl_->step(); }
  // Steps to completion, for statements without result rows.
  void run() {
    while (step()) {
    }
  }
  void reset() { impl_->reset(); }

  bool isNull(int col) const { return impl_->isNull(col); }
  std::int64_t int64(int col) const { return impl_->int64(col); }
  double real(int col) const { return impl_->real(col); }
  std::string text(int col) const { return impl_->text(col); }
  std::vector<unsigned char> blob(int col) const {
    const auto v = impl_->blobView(col);
    return std::vector<unsigned char>(v.begin(), v.end());
  }
  // The column's bytes without a copy; valid until the next step() or reset().
  std::span<const unsigned char> blobView(int col) const { return impl_->blobView(col); }
  std::optional<std::int64_t> optInt64(int col) const {
    if (isNull(col)) return std::nullopt;
    return int64(col);
  }
  std::optional<double> optReal(int col) const {
    if (isNull(col)) return std::nullopt;
    return real(col);
  }
  std::optional<std::string> optText(int col) const {
    if (isNull(col)) return std::nullopt;
    return text(col);
  }

  // False for a default-constructed statement (the stores prepare lazily).
  bool prepared() const { return impl_ != nullptr; }

 private:
  std::unique_ptr<StatementBackend> impl_;
};

struct OpenOptions {
  bool create = true;         // create the file when missing (SQLite)
  bool read_only = false;
  int busy_timeout_ms = 5000;  // SQLite busy timeout; PostgreSQL lock_timeout
  bool migrate = true;        // apply pending migrations on open
  std::string vfs;            // SQLite VFS name; empty = the default (tests inject faults through their own)
};

class Database {
 public:
  // Opens (and by default creates and migrates) the database at `path`:
  // a SQLite file, ":memory:" (a private in-memory database for tests), or
  // a PostgreSQL connection URL (postgresql://user@host/db, libpq syntax;
  // isPostgresUrl).
  static Database open(const std::string& path, const OpenOptions& options = {});
  static bool isPostgresUrl(std::string_view path);

  Database(Database&&) noexcept = default;
  Database& operator=(Database&&) noexcept = default;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // The file name, or the PostgreSQL URL without its password.
  const std::string& path() const { return path_; }
  Backend backend() const { return impl_->kind(); }
  // The SQLite connection (nullptr on PostgreSQL).
  sqlite3* handle() const { return impl_->sqliteHandle(); }

  Statement prepare(std::string_view sql) const { return Statement(impl_->prepare(sql)); }
  // For constant SQL text only (DDL, PRAGMA); never for input-derived text.
  void execConstant(const char* sql) const { impl_->exec(sql); }

  ChangeToken changeToken() const;

  // Highest applied migration number (0 for an empty database).
  int schemaVersion() const;
  // The schema version this build knows.
  static int latestSchemaVersion();
  // Applies pending migrations, each in its own transaction. Returns how many ran.
  int migrate();

  // Runs f() inside a write transaction (SQLite BEGIN IMMEDIATE ... COMMIT;
  // PostgreSQL BEGIN + writers' lock ... COMMIT); rolls back and rethrows on
  // any exception, so a failed operation leaves the database as it was.
  // Nested calls (already inside a transaction) use a SAVEPOINT, so a
  // failing inner step undoes only itself and the outer transaction decides.
  template <class F>
  auto transaction(F&& f) {
    const bool nested = impl_->inTransaction();
    if (nested) execConstant("SAVEPOINT ogns_nested");
    else impl_->begin();
    try {
      if constexpr (std::is_void_v<decltype(f())>) {
        f();
        finishTransaction(nested);
      } else {
        auto result = f();
        finishTransaction(nested);
        return result;
      }
    } catch (...) {
      abortTransaction(nested);
      throw;
    }
  }

  std::int64_t lastInsertRowId() const { return impl_->lastInsertRowId(); }
  int changes() const { return impl_->changes(); }

  ConnectionBackend& backendConnection() const { return *impl_; }

 private:
  Database(std::unique_ptr<ConnectionBackend> impl, std::string path) : impl_(std::move(impl)), path_(std::move(path)) {}
  void finishTransaction(bool nested) const;
  void abortTransaction(bool nested) const noexcept;
  std::unique_ptr<ConnectionBackend> impl_;
  std::string path_;
};

// Throws ogns::Error(kDatabase) carrying SQLite's message and extended code,
// with an operator-level explanation for disk full, I/O errors, busy,
// read-only and corrupt databases.
[[noreturn]] void throwSqlite(sqlite3* db, int rc, const std::string& what);
// "SQLITE_FULL", "SQLITE_IOERR_FSYNC", ... for an (extended) result code.
std::string sqliteCodeName(int extended_rc);

// The backends (storage/sqlite_backend.cpp, storage/postgres_backend.cpp).
std::unique_ptr<ConnectionBackend> openSqliteBackend(const std::string& path, const OpenOptions& options);
std::unique_ptr<ConnectionBackend> openPostgresBackend(const std::string& url, const OpenOptions& options);
// The URL without its password (for messages and Database::path()).
std::string redactPostgresUrl(const std::string& url);

}  // namespace ogns::storage
