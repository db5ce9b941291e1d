#include "server/database_path.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace ogns::server {

void ensureDatabaseDir(const std::string& path) {
  const std::filesystem::path p(path);
  if (path == ":memory:" || storage::Database::isPostgresUrl(path) || !p.has_parent_path()) return;
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw Error(ErrorCode::kIo, "cannot create directory '" + p.parent_path().string() + "': " + ec.message());
}

std::filesystem::path databaseSideDir(const std::string& path) {
  if (path == ":memory:") return std::filesystem::temp_directory_path();
  if (storage::Database::isPostgresUrl(path)) return "var";
  return std::filesystem::path(path).parent_path();
}

storage::Database openDatabase(const std::string& path) {
  ensureDatabaseDir(path);
  return storage::Database::open(path);
}

}  // namespace ogns::server
