#include "server/server_config.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <algorithm>

#include "core/error.h"

namespace ogns::server {

using Json = nlohmann::json;

namespace {
[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, "configuration: " + why, {.file = source, .field = key});
}

template <class T>
T get(const Json& j, const std::string& key, const std::string& source) {
  try {
    return j.get<T>();
  } catch (const Json::exception&) {
    bad(source, key, "wrong type (" + std::string(j.type_name()) + ")");
  }
}

int parseIntEnv(const char* name, const char* v, int lo, int hi) {
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (!end || *end || x < lo || x > hi) bad(std::string("environment ") + name, name, std::string("expected an integer in [") + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
  return static_cast<int>(x);
}
}  // namespace

int defaultReadConnections() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void applyConfigJson(ServerConfig& c, const Json& j, const std::string& source) {
  if (!j.is_object()) bad(source, "", "the configuration must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const Json& v = it.value();
    if (k == "listen") c.http.address = get<std::string>(v, k, source);
    else if (k == "port") c.http.port = get<unsigned short>(v, k, source);
    else if (k == "threads") c.http.threads = get<int>(v, k, source);
    else if (k == "database") c.db_path = get<std::string>(v, k, source);
    else if (k == "log_level") c.log_level = get<std::string>(v, k, source);
    else if (k == "job_workers") c.job_workers = get<int>(v, k, source);
    else if (k == "read_connections") c.read_connections = get<int>(v, k, source);
    else if (k == "upload_dir") c.upload_dir = get<std::string>(v, k, source);
    else if (k == "web_dir") c.web_dir = get<std::string>(v, k, source);
    else if (k == "upload_limit_mb") c.upload_limit_bytes = get<std::size_t>(v, k, source) << 20;
    else if (k == "header_limit_bytes") c.http.header_limit = get<std::size_t>(v, k, source);
    else if (k == "read_timeout_ms") c.http.read_timeout = std::chrono::milliseconds(get<long>(v, k, source));
    else if (k == "write_timeout_ms") c.http.write_timeout = std::chrono::milliseconds(get<long>(v, k, source));
    else if (k == "idle_timeout_ms") c.http.idle_timeout = std::chrono::milliseconds(get<long>(v, k, source));
    else if (k == "drain_timeout_ms") c.http.drain_timeout = std::chrono::milliseconds(get<long>(v, k, source));
    else if (k == "tls_cert_file") c.http.tls_cert_file = get<std::string>(v, k, source);
    else if (k == "tls_key_file") c.http.tls_key_file = get<std::string>(v, k, source);
    else if (k == "allow_plain_http_tokens") c.http.allow_plain_http_tokens = get<bool>(v, k, source);
    else if (k == "auth_failure_limit") c.http.auth_failures.max_failures = get<int>(v, k, source);
    else if (k == "auth_failure_window_s") c.http.auth_failures.window = std::chrono::seconds(get<long>(v, k, source));
    else if (k == "reprocess") {
      if (!v.is_object()) bad(source, k, "must be an object");
      for (auto r = v.begin(); r != v.end(); ++r) {
        if (r.key() == "enabled") c.reprocess.enabled = get<bool>(r.value(), "reprocess.enabled", source);
        else if (r.key() == "time_utc") c.reprocess.time_utc = get<std::string>(r.value(), "reprocess.time_utc", source);
        else if (r.key() == "lookback_days") c.reprocess.lookback_days = get<int>(r.value(), "reprocess.lookback_days", source);
        else bad(source, "reprocess." + r.key(), "unknown key");
      }
    } else if (k == "sources") {
      c.sources = api::parseSourcesJson(v, source);
    } else if (k == "inboxes") {
      c.inboxes = api::parseInboxesJson(v, source);
    } else if (k == "spool_dir") {
      c.spool_dir = get<std::string>(v, k, source);
    } else {
      bad(source, k, "unknown key (see deploy/ogns.example.jsonc for every option)");
    }
  }
  if (c.http.threads < 1 || c.http.threads > 256) bad(source, "threads", "must be 1..256");
  if (c.job_workers < 0 || c.job_workers > 64) bad(source, "job_workers", "must be 0..64");
  if (c.read_connections < 0 || c.read_connections > 256) bad(source, "read_connections", "must be 0..256");
  if (c.http.auth_failures.max_failures < 0) bad(source, "auth_failure_limit", "must be >= 0 (0 = no limit)");
  if (c.http.auth_failures.window.count() < 1 || c.http.auth_failures.window.count() > 86400) {
    bad(source, "auth_failure_window_s", "must be 1..86400");
  }
}

void applyConfigFile(ServerConfig& c, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, "cannot read the configuration file", {.file = path});
  std::stringstream ss;
  ss << in.rdbuf();
  Json j;
  try {
    j = Json::parse(ss.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const Json::parse_error& e) {
    throw Error(ErrorCode::kParse, std::string("malformed configuration JSON: ") + e.what(), {.file = path});
  }
  applyConfigJson(c, j, path);
}

void applyEnvironment(ServerConfig& c) {
  if (const char* v = std::getenv("OGNS_LISTEN")) c.http.address = v;
  if (const char* v = std::getenv("OGNS_PORT")) c.http.port = static_cast<unsigned short>(parseIntEnv("OGNS_PORT", v, 0, 65535));
  if (const char* v = std::getenv("OGNS_DB")) c.db_path = v;
  if (const char* v = std::getenv("OGNS_THREADS")) c.http.threads = parseIntEnv("OGNS_THREADS", v, 1, 256);
  if (const char* v = std::getenv("OGNS_WORKERS")) c.job_workers = parseIntEnv("OGNS_WORKERS", v, 0, 64);
  if (const char* v = std::getenv("OGNS_READ_CONNECTIONS")) c.read_connections = parseIntEnv("OGNS_READ_CONNECTIONS", v, 0, 256);
  if (const char* v = std::getenv("OGNS_LOG_LEVEL")) c.log_level = v;
  if (const char* v = std::getenv("OGNS_UPLOAD_DIR")) c.upload_dir = v;
  if (const char* v = std::getenv("OGNS_WEB_DIR")) c.web_dir = v;
  if (const char* v = std::getenv("OGNS_TLS_CERT")) c.http.tls_cert_file = v;
  if (const char* v = std::getenv("OGNS_TLS_KEY")) c.http.tls_key_file = v;
  if (const char* v = std::getenv("OGNS_REPROCESS")) {
    const std::string s(v);
    if (s == "on" || s == "1" || s == "true") c.reprocess.enabled = true;
    else if (s == "off" || s == "0" || s == "false") c.reprocess.enabled = false;
    else bad("environment OGNS_REPROCESS", "OGNS_REPROCESS", "expected on/off, got '" + s + "'");
  }
  if (const char* v = std::getenv("OGNS_REPROCESS_TIME")) c.reprocess.time_utc = v;
}

Json toJson(const ServerConfig& c) {
  Json sources = Json::array(), inboxes = Json::array();
  for (const auto& s : c.sources) sources.push_back(api::toJson(s));
  for (const auto& i : c.inboxes) inboxes.push_back(api::toJson(i));
  return {{"sources", sources},
          {"inboxes", inboxes},
          {"spool_dir", c.spool_dir},
          {"listen", c.http.address},
          {"port", c.http.port},
          {"threads", c.http.threads},
          {"database", c.db_path},
          {"log_level", c.log_level},
          {"job_workers", c.job_workers},
          {"read_connections", c.read_connections},
          {"upload_dir", c.upload_dir},
          {"upload_limit_mb", c.upload_limit_bytes >> 20},
          {"web_dir", c.web_dir},
          {"header_limit_bytes", c.http.header_limit},
          {"read_timeout_ms", c.http.read_timeout.count()},
          {"write_timeout_ms", c.http.write_timeout.count()},
          {"idle_timeout_ms", c.http.idle_timeout.count()},
          {"drain_timeout_ms", c.http.drain_timeout.count()},
          {"tls_cert_file", c.http.tls_cert_file},
          {"tls_key_file", c.http.tls_key_file},
          {"allow_plain_http_tokens", c.http.allow_plain_http_tokens},
          {"auth_failure_limit", c.http.auth_failures.max_failures},
          {"auth_failure_window_s", c.http.auth_failures.window.count()},
          {"reprocess", {{"enabled", c.reprocess.enabled}, {"time_utc", c.reprocess.time_utc},
                         {"lookback_days", c.reprocess.lookback_days}}}};
}

}  // namespace ogns::server
