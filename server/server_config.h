#pragma once
// Configuration of `ogns serve`: built-in defaults, then a JSON config file
// (comments allowed; --config or OGNS_CONFIG), then OGNS_* environment
// variables, then command-line flags: later sources win. The effective
// configuration is printed at start with secrets masked.

#include <nlohmann/json.hpp>

#include <string>

#include "api/source_config.h"
#include "server/http_server.h"

namespace ogns::server {

struct ReprocessConfig {
  bool enabled = false;          // nightly batch reprocessing (off in `make run`, on in deploy/)
  std::string time_utc = "02:00";  // HH:MM UTC
  int lookback_days = 2;
};

// One per hardware thread (at least 1).
int defaultReadConnections();

struct ServerConfig {
  HttpServerConfig http;
  std::string db_path = "var/ogns.db";
  std::string log_level = "info";
  int job_workers = 1;
  // Read-only SQLite connections for GET handlers (api/database_handle.h):
  // one per hardware thread by default, so cold GETs compute on every core;
  // 0 = GETs share the writer connection.
  int read_connections = defaultReadConnections();
  std::string upload_dir = "var/uploads";
  std::size_t upload_limit_bytes = 512ull << 20;  // 512 MiB
  // The dashboard's files (web/): empty = look next to the binary
  // (<bin>/web, the build tree) and then <bin>/../share/ogns/web (the
  // install rule); "off" = do not serve the dashboard.
  std::string web_dir;
  ReprocessConfig reprocess;
  // Automatic ingest (issue 20; api/source_config.h): scheduled downloads and
  // watched inbox directories. Checked again at start (server/source_runner.h,
  // server/inbox_watcher.h: readable inboxes, credentials present).
  std::vector<api::SourceConfig> sources;
  std::vector<api::InboxConfig> inboxes;
  std::string spool_dir;  // downloads land here before ingest (removed after); empty: <database dir>/spool
};

// Applies a JSON config object (unknown keys are errors naming the key).
void applyConfigJson(ServerConfig& c, const nlohmann::json& j, const std::string& source);
// Reads a config file (JSON with // comments). Throws Error(kIo/kParse).
void applyConfigFile(ServerConfig& c, const std::string& path);
// Applies OGNS_LISTEN, OGNS_PORT, OGNS_DB, OGNS_THREADS, OGNS_WORKERS, OGNS_READ_CONNECTIONS,
// OGNS_LOG_LEVEL, OGNS_UPLOAD_DIR, OGNS_WEB_DIR, OGNS_TLS_CERT, OGNS_TLS_KEY,
// OGNS_REPROCESS (on/off), OGNS_REPROCESS_TIME.
void applyEnvironment(ServerConfig& c);
// The effective configuration as JSON (for the start-up log and /v1/config).
nlohmann::json toJson(const ServerConfig& c);

}  // namespace ogns::server
