#include "api/database_handle.h"

namespace ogns::api {

void DatabaseHandle::openReadPool(std::size_t n) {
  const std::string& file = db_.path();
  // No pool for an in-memory database (each connection would be its own)
  // nor for PostgreSQL: path() there is the URL with its password masked,
  // so readers cannot reconnect from it; PostgreSQL replicas scale out by
  // running several `ogns serve` on one database instead (README, issue 18).
  if (n == 0 || file.empty() || file == ":memory:" || file.rfind("file::memory:", 0) == 0 ||
      storage::Database::isPostgresUrl(file))
    return;
  storage::OpenOptions o;
  o.create = false;
  o.read_only = true;
  o.migrate = false;  // the writer migrated at open
  std::vector<storage::Database> readers;
  readers.reserve(n);
  for (std::size_t i = 0; i < n; ++i) readers.push_back(storage::Database::open(file, o));
  observer_.emplace(storage::Database::open(file, o));
  readers_ = std::move(readers);
  free_.clear();
  for (std::size_t i = 0; i < readers_.size(); ++i) free_.push_back(i);
}

storage::ChangeToken DatabaseHandle::changeToken() {
  if (!observer_) return with([](storage::Database& db) { return db.changeToken(); });
  std::lock_guard<std::mutex> lock(observer_mutex_);
  return observer_->changeToken();
}

DatabaseHandle::ReadLease::ReadLease(DatabaseHandle& h) : h_(h) {
  {
    std::unique_lock<std::mutex> lock(h_.pool_mutex_);
    h_.pool_cv_.wait(lock, [&] { return !h_.free_.empty(); });
    index_ = h_.free_.back();
    h_.free_.pop_back();
  }
  try {
    db().execConstant("BEGIN");
  } catch (...) {
    std::lock_guard<std::mutex> lock(h_.pool_mutex_);
    h_.free_.push_back(index_);
    h_.pool_cv_.notify_one();
    throw;
  }
}

DatabaseHandle::ReadLease::~ReadLease() {
  try {
    db().execConstant("ROLLBACK");
  } catch (...) {
    // Already out of its transaction (SQLite ends it on some errors): nothing to end.
  }
  std::lock_guard<std::mutex> lock(h_.pool_mutex_);
  h_.free_.push_back(index_);
  h_.pool_cv_.notify_one();
}

}  // namespace ogns::api
