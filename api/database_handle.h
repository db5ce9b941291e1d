#pragma once
// The service's database connections: one writer and a pool of readers.
//
// SQLite in WAL mode lets any number of readers run while one writer
// commits; a reader sees the database as of the start of its read
// transaction (a snapshot), never a half-written state. So:
//   with(f)  runs f on the single writer connection, under a mutex: every
//            mutation, job bookkeeping and the audit log (SQLite has one
//            writer per database anyway).
//   read(f)  runs f on one of `n` read-only connections (OpenOptions
//            read_only, no migrations) inside one read transaction, so a
//            handler that runs several queries sees one snapshot. GET
//            handlers use it: cold GETs compute on every core, and they are
//            not queued behind a mutation holding the writer. Without a pool
//            (":memory:", or n = 0) read(f) is with(f).
//   changeToken()
//            the token of api/response_cache.h, comparable across every
//            connection: PRAGMA data_version of one observer connection that
//            never writes, so it moves on every commit of any other
//            connection (this writer, an upload's own connection, a job,
//            `ogns ingest` in another process). Without a pool it is the
//            writer's token (data_version + its own total changes), as before.
// A read waits for a free reader when all are busy (pool size = hardware
// threads by default, `read_connections` in server/server_config.h).

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "storage/database.h"

namespace ogns::api {

class DatabaseHandle {
 public:
  explicit DatabaseHandle(storage::Database db) : db_(std::move(db)) {}
  DatabaseHandle(const DatabaseHandle&) = delete;
  DatabaseHandle& operator=(const DatabaseHandle&) = delete;

  // Opens `n` read-only connections (and the observer) on the writer's
  // file. Does nothing for a database without a file (":memory:", ""):
  // another connection would see another database. Call before serving:
  // not safe against concurrent read()/changeToken().
  void openReadPool(std::size_t n);
  std::size_t readConnections() const { return readers_.size(); }

  // f(storage::Database&) on the writer connection.
  template <class F>
  auto with(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(db_);
  }

  // f(storage::Database&) on a pooled read-only connection, inside one read
  // transaction (one snapshot). f must not write (the connection is
  // read-only: a write fails with "database is read-only").
  template <class F>
  auto read(F&& f) {
    if (readers_.empty()) return with(std::forward<F>(f));
    ReadLease lease(*this);
    return f(lease.db());
  }

  storage::ChangeToken changeToken();
  const std::string& path() const { return db_.path(); }

 private:
  // A reader taken from the pool for one read(): BEGIN on construction,
  // ROLLBACK (ends the read transaction; nothing was written) and back to
  // the pool on destruction.
  class ReadLease {
   public:
    explicit ReadLease(DatabaseHandle& h);
    ~ReadLease();
    ReadLease(const ReadLease&) = delete;
    ReadLease& operator=(const ReadLease&) = delete;
    storage::Database& db() { return h_.readers_[index_]; }

   private:
    DatabaseHandle& h_;
    std::size_t index_;
  };

  std::mutex mutex_;  // the writer
  storage::Database db_;
  std::vector<storage::Database> readers_;
  std::mutex pool_mutex_;
  std::condition_variable pool_cv_;
  std::vector<std::size_t> free_;  // indexes into readers_
  std::mutex observer_mutex_;
  std::optional<storage::Database> observer_;
};

}  // namespace ogns::api
