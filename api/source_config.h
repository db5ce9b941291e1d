#pragma once
// Automatic ingest configuration (issue 20): the `sources` and `inboxes`
// sections of the daemon configuration, URL templates with date fields, and
// the status of each source (last success, next run, last error) as JSON.
//
// Pure: parsing and template expansion on values; the fetching (libcurl)
// and the watching (inotify) live in server/ (source_runner.h, inbox_watcher.h).
//
// URL template fields, all of the UTC day being fetched:
//   {yyyy} 4-digit year   {yy} 2-digit year   {ddd} day of year 001-366
//   {mm} month 01-12      {dd} day of month 01-31
//   {gpsweek} GPS week (full, since 1980-01-06; 4 digits)  {gpsdow} GPS day of week 0-6 (0 = Sunday)
//   {norad} one NORAD catalogue id of the source's norad_ids (one fetch per id)
// GPS week and day are counted in whole UTC days from 1980-01-06: the
// 18 s GPS-UTC offset only matters in the last seconds of a day, which a
// daily file name does not resolve.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.h"

namespace ogns::api {

// Credentials are named, never written in the configuration: each secret is
// read from a file (first line, trailing newline dropped) or an environment
// variable when the request is made, sent as a header, and never logged.
struct SourceAuth {
  std::optional<std::string> username;           // HTTP basic: user name (not secret)
  std::optional<std::string> password_file, password_env;  // HTTP basic: where the password is
  std::optional<std::string> token_file, token_env;        // bearer token (Authorization: Bearer)
  bool send_to_redirects = false;  // also to a redirect's host (NASA Earthdata login of CDDIS); default: the URL's host only
  bool any() const { return username || token_file || token_env; }
};

struct SourceConfig {
  std::string name;                      // id in /v1/sources/{id} and `ogns sources run NAME`
  std::string url;                       // template (fields above)
  std::vector<std::int64_t> norad_ids;   // with {norad}: one request per id (CelesTrak GP CATNR=)
  std::optional<std::string> satellite;  // ingest option: whose observations these are
  bool enabled = true;                   // scheduled by the daemon (a disabled source still runs on request)
  double every_s = 86400.0;              // schedule: a run this long after the previous one started [s]
  int days = 1;                          // dates per run: today and the days-1 days before (date templates)
  int retention_days = 90;               // fetch records older than this are pruned (newest per URL kept) [d]
  double timeout_s = 120.0;              // whole transfer [s]
  double connect_timeout_s = 15.0;       // TCP + TLS handshake [s]
  int retries = 3;                       // extra attempts after a timeout, a refused connection, HTTP 5xx or 429
  double backoff_s = 2.0;                // first retry delay; doubles each retry (capped at 300 s) [s]
  std::uint64_t max_bytes = 256ull << 20;  // largest body accepted [B]
  std::optional<std::string> ca_file;    // extra CA bundle (PEM) for a private archive's certificate
  SourceAuth auth;
};

struct InboxConfig {
  std::string path{};                    // the watched directory; done/ and failed/ are made inside it
  std::optional<std::string> satellite{};  // the satellite its files belong to (else the file's marker name)
  double stable_s = 2.0;                 // a file is complete when its size and mtime held this long [s]
  double rescan_s = 30.0;                // full rescan period, whatever inotify says [s]
};

// Parse the sections (`key` is "sources" / "inboxes" for error fields such
// as "sources[1].url"). Throws Error(kInvalidArgument) naming file and key:
// unknown keys, unknown template fields, a URL that is not http(s)://host/...,
// {norad} without norad_ids (or the reverse), duplicate names, inline secrets.
std::vector<SourceConfig> parseSourcesJson(const nlohmann::json& j, const std::string& file);
std::vector<InboxConfig> parseInboxesJson(const nlohmann::json& j, const std::string& file);
nlohmann::json toJson(const SourceConfig& s);  // secrets are never in it (only where they are read from)
nlohmann::json toJson(const InboxConfig& i);

struct CivilDay {
  int year = 2000, month = 1, day = 1;
};
CivilDay civilDayFromUnix(std::int64_t unix_s);
std::int64_t unixFromCivilDay(const CivilDay& d);  // 00:00 UTC

// Expands one template for one day (and NORAD id). Throws
// Error(kInvalidArgument, field) on an unknown or unclosed field.
std::string expandUrlTemplate(const std::string& tmpl, const CivilDay& day, std::optional<std::int64_t> norad = {},
                              const std::string& field = "url");
// The URLs one run of the source fetches at `now_unix`, newest day first,
// without duplicates (a template without date fields gives one per id).
std::vector<std::string> sourceUrls(const SourceConfig& s, std::int64_t now_unix);

// ISO 8601 UTC "YYYY-MM-DDTHH:MM:SS.sssZ" <-> Unix seconds.
std::string isoFromUnix(double unix_s);
std::optional<double> unixFromIso(const std::string& iso);

// Status of one source for GET /v1/sources and `ogns sources list`: the
// configuration (no secrets), last fetch / success / error, failures in a
// row, and the next scheduled run (last start + every; now when never run).
nlohmann::json sourceStatusJson(storage::Database& db, const SourceConfig& s, double now_unix);
// Prometheus text for every source (gauges computed from source_fetches).
std::string sourceMetricsText(storage::Database& db, const std::vector<SourceConfig>& sources);

}  // namespace ogns::api
