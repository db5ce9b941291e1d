#include "api/source_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <set>

#include "core/error.h"
#include "storage/sha256.h"
#include "storage/source_fetch_store.h"

namespace ogns::api {

using Json = nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& file, const std::string& key, const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, "configuration: " + why, {.file = file, .field = key});
}

template <class T>
T get(const Json& j, const std::string& key, const std::string& file) {
  try {
    return j.get<T>();
  } catch (const Json::exception&) {
    bad(file, key, "wrong type (" + std::string(j.type_name()) + ")");
  }
}

double getPositive(const Json& j, const std::string& key, const std::string& file, double lo, double hi) {
  const double v = get<double>(j, key, file);
  if (!(v >= lo && v <= hi)) bad(file, key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

// "90s", "15m", "6h", "1d" or a number of seconds.
double parseDuration(const Json& j, const std::string& key, const std::string& file) {
  if (j.is_number()) return getPositive(j, key, file, 1.0, 366.0 * 86400.0);
  const std::string s = get<std::string>(j, key, file);
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  const std::string unit = end ? std::string(end) : std::string();
  double k = 0.0;
  if (unit == "s") k = 1.0;
  else if (unit == "m") k = 60.0;
  else if (unit == "h") k = 3600.0;
  else if (unit == "d") k = 86400.0;
  if (end == s.c_str() || k == 0.0 || !(x > 0.0)) bad(file, key, "expected a duration such as \"90s\", \"15m\", \"6h\", \"1d\", got \"" + s + "\"");
  const double v = x * k;
  if (v < 1.0 || v > 366.0 * 86400.0) bad(file, key, "must be between 1 s and 366 d");
  return v;
}

const std::set<std::string>& knownFields() {
  static const std::set<std::string> k = {"yyyy", "yy", "ddd", "mm", "dd", "gpsweek", "gpsdow", "norad"};
  return k;
}

// The fields a template uses; throws naming `key` on an unknown or unclosed one.
std::set<std::string> templateFields(const std::string& t, const std::string& file, const std::string& key) {
  std::set<std::string> out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '}') bad(file, key, "'}' without '{' at column " + std::to_string(i + 1));
    if (t[i] != '{') continue;
    const std::size_t close = t.find('}', i);
    if (close == std::string::npos) bad(file, key, "unclosed '{' at column " + std::to_string(i + 1));
    const std::string f = t.substr(i + 1, close - i - 1);
    if (!knownFields().count(f)) {
      bad(file, key, "unknown template field {" + f + "} (known: {yyyy} {yy} {ddd} {mm} {dd} {gpsweek} {gpsdow} {norad})");
    }
    out.insert(f);
    i = close;
  }
  return out;
}

// http(s)://host[:port]/... with no credentials, blanks or fragment.
void checkUrl(const std::string& url, const std::string& file, const std::string& key) {
  std::size_t rest = 0;
  if (url.rfind("https://", 0) == 0) rest = 8;
  else if (url.rfind("http://", 0) == 0) rest = 7;
  else bad(file, key, "must start with http:// or https:// (got \"" + url.substr(0, 40) + "\")");
  const std::size_t host_end = url.find_first_of("/?#", rest);
  const std::string authority = url.substr(rest, host_end == std::string::npos ? std::string::npos : host_end - rest);
  if (authority.empty()) bad(file, key, "has no host");
  if (authority.find('@') != std::string::npos) {
    bad(file, key, "must not carry credentials (user:password@): use auth.username with auth.password_file or auth.password_env");
  }
  for (char c : url) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == '"' || c == '<' || c == '>' || c == '\\') {
      bad(file, key, "contains a blank or a character that must be percent-encoded");
    }
  }
  if (url.find('#') != std::string::npos) bad(file, key, "must not have a #fragment");
}

SourceAuth parseAuth(const Json& j, const std::string& file, const std::string& key) {
  if (!j.is_object()) bad(file, key, "must be an object");
  SourceAuth a;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string k = key + "." + it.key();
    if (it.key() == "username") a.username = get<std::string>(it.value(), k, file);
    else if (it.key() == "password_file") a.password_file = get<std::string>(it.value(), k, file);
    else if (it.key() == "password_env") a.password_env = get<std::string>(it.value(), k, file);
    else if (it.key() == "token_file") a.token_file = get<std::string>(it.value(), k, file);
    else if (it.key() == "token_env") a.token_env = get<std::string>(it.value(), k, file);
    else if (it.key() == "send_to_redirects") a.send_to_redirects = get<bool>(it.value(), k, file);
    else if (it.key() == "password" || it.key() == "token") {
      bad(file, k, "secrets are not written in the configuration: use " + it.key() + "_file or " + it.key() + "_env");
    } else {
      bad(file, k, "unknown key (username, password_file, password_env, token_file, token_env, send_to_redirects)");
    }
  }
  if (a.username && !a.password_file && !a.password_env) bad(file, key, "username needs password_file or password_env");
  if (!a.username && (a.password_file || a.password_env)) bad(file, key, "a password needs a username");
  if (a.password_file && a.password_env) bad(file, key, "give password_file or password_env, not both");
  if (a.token_file && a.token_env) bad(file, key, "give token_file or token_env, not both");
  if (a.username && (a.token_file || a.token_env)) bad(file, key, "give basic (username + password) or a bearer token, not both");
  return a;
}

}  // namespace

CivilDay civilDayFromUnix(std::int64_t unix_s) {
  // Days to civil (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms").
  std::int64_t z = (unix_s >= 0 ? unix_s : unix_s - 86399) / 86400 + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const std::int64_t d = doy - (153 * mp + 2) / 5 + 1;
  const std::int64_t m = mp < 10 ? mp + 3 : mp - 9;
  return {static_cast<int>(yoe + era * 400 + (m <= 2)), static_cast<int>(m), static_cast<int>(d)};
}

std::int64_t unixFromCivilDay(const CivilDay& c) {
  const std::int64_t y = c.year - (c.month <= 2);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (c.month > 2 ? c.month - 3 : c.month + 9) + 2) / 5 + c.day - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return (era * 146097 + doe - 719468) * 86400;
}

std::string expandUrlTemplate(const std::string& t, const CivilDay& day, std::optional<std::int64_t> norad,
                              const std::string& field) {
  templateFields(t, "", field);  // validates
  const std::int64_t days = unixFromCivilDay(day) / 86400;
  const std::int64_t doy = days - unixFromCivilDay({day.year, 1, 1}) / 86400 + 1;
  const std::int64_t gps_days = days - unixFromCivilDay({1980, 1, 6}) / 86400;  // GPS epoch 1980-01-06
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '{') {
      out.push_back(t[i]);
      continue;
    }
    const std::size_t close = t.find('}', i);
    const std::string f = t.substr(i + 1, close - i - 1);
    char b[32];
    if (f == "yyyy") std::snprintf(b, sizeof b, "%04d", day.year);
    else if (f == "yy") std::snprintf(b, sizeof b, "%02d", day.year % 100);
    else if (f == "ddd") std::snprintf(b, sizeof b, "%03lld", static_cast<long long>(doy));
    else if (f == "mm") std::snprintf(b, sizeof b, "%02d", day.month);
    else if (f == "dd") std::snprintf(b, sizeof b, "%02d", day.day);
    else if (f == "gpsweek") std::snprintf(b, sizeof b, "%04lld", static_cast<long long>(gps_days / 7));
    else if (f == "gpsdow") std::snprintf(b, sizeof b, "%lld", static_cast<long long>(gps_days % 7));
    else {  // norad
      if (!norad) throw Error(ErrorCode::kInvalidArgument, "{norad} in a template without a NORAD id", {.field = field});
      std::snprintf(b, sizeof b, "%lld", static_cast<long long>(*norad));
    }
    out += b;
    i = close;
  }
  return out;
}

std::vector<std::string> sourceUrls(const SourceConfig& s, std::int64_t now_unix) {
  const std::set<std::string> fields = templateFields(s.url, "", "url");
  const bool dated = fields.size() > fields.count("norad");
  const int days = dated ? s.days : 1;
  std::vector<std::optional<std::int64_t>> ids;
  if (s.norad_ids.empty()) ids.push_back(std::nullopt);
  for (std::int64_t id : s.norad_ids) ids.push_back(id);
  std::vector<std::string> out;
  for (int d = 0; d < days; ++d) {
    const CivilDay day = civilDayFromUnix(now_unix - std::int64_t{86400} * d);
    for (const auto& id : ids) {
      std::string u = expandUrlTemplate(s.url, day, id);
      if (std::find(out.begin(), out.end(), u) == out.end()) out.push_back(std::move(u));
    }
  }
  return out;
}

std::vector<SourceConfig> parseSourcesJson(const Json& j, const std::string& file) {
  if (!j.is_array()) bad(file, "sources", "must be an array of source objects");
  std::vector<SourceConfig> out;
  std::set<std::string> names;
  for (std::size_t n = 0; n < j.size(); ++n) {
    const std::string key = "sources[" + std::to_string(n) + "]";
    const Json& o = j[n];
    if (!o.is_object()) bad(file, key, "must be an object");
    SourceConfig s;
    bool has_url = false;
    for (auto it = o.begin(); it != o.end(); ++it) {
      const std::string k = key + "." + it.key();
      const Json& v = it.value();
      const std::string& name = it.key();
      if (name == "name") s.name = get<std::string>(v, k, file);
      else if (name == "url") {
        s.url = get<std::string>(v, k, file);
        has_url = true;
      } else if (name == "norad_ids") {
        if (!v.is_array() || v.empty() || v.size() > 10000) bad(file, k, "must be a non-empty array of NORAD ids");
        for (const Json& e : v) {
          const auto id = get<std::int64_t>(e, k, file);
          if (id < 1 || id > 999999999) bad(file, k, "NORAD ids are 1..999999999 (got " + std::to_string(id) + ")");
          s.norad_ids.push_back(id);
        }
      } else if (name == "satellite") s.satellite = get<std::string>(v, k, file);
      else if (name == "enabled") s.enabled = get<bool>(v, k, file);
      else if (name == "every") s.every_s = parseDuration(v, k, file);
      else if (name == "days") s.days = static_cast<int>(getPositive(v, k, file, 1, 31));
      else if (name == "retention_days") s.retention_days = static_cast<int>(getPositive(v, k, file, 1, 36600));
      else if (name == "timeout_s") s.timeout_s = getPositive(v, k, file, 0.05, 86400);
      else if (name == "connect_timeout_s") s.connect_timeout_s = getPositive(v, k, file, 0.05, 600);
      else if (name == "retries") s.retries = static_cast<int>(getPositive(v, k, file, 0, 10));
      else if (name == "backoff_s") s.backoff_s = getPositive(v, k, file, 0, 300);
      else if (name == "max_mb") s.max_bytes = static_cast<std::uint64_t>(getPositive(v, k, file, 0.001, 4096) * 1048576.0);
      else if (name == "ca_file") s.ca_file = get<std::string>(v, k, file);
      else if (name == "auth") s.auth = parseAuth(v, file, k);
      else {
        bad(file, k,
            "unknown key (name, url, norad_ids, satellite, enabled, every, days, retention_days, timeout_s, "
            "connect_timeout_s, retries, backoff_s, max_mb, ca_file, auth)");
      }
    }
    if (s.name.empty()) bad(file, key + ".name", "is required");
    for (char c : s.name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
        bad(file, key + ".name", "use letters, digits, '-', '_' and '.' only (it is a URL path segment)");
      }
    }
    if (!names.insert(s.name).second) bad(file, key + ".name", "duplicate source name '" + s.name + "'");
    if (!has_url) bad(file, key + ".url", "is required");
    checkUrl(s.url, file, key + ".url");
    const std::set<std::string> fields = templateFields(s.url, file, key + ".url");
    if (fields.count("norad") && s.norad_ids.empty()) bad(file, key + ".norad_ids", "the url uses {norad}: list the NORAD ids");
    if (!fields.count("norad") && !s.norad_ids.empty()) bad(file, key + ".url", "norad_ids are given but the url has no {norad} field");
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<InboxConfig> parseInboxesJson(const Json& j, const std::string& file) {
  if (!j.is_array()) bad(file, "inboxes", "must be an array of inbox objects");
  std::vector<InboxConfig> out;
  std::set<std::string> paths;
  for (std::size_t n = 0; n < j.size(); ++n) {
    const std::string key = "inboxes[" + std::to_string(n) + "]";
    const Json& o = j[n];
    if (!o.is_object()) bad(file, key, "must be an object");
    InboxConfig b;
    for (auto it = o.begin(); it != o.end(); ++it) {
      const std::string k = key + "." + it.key();
      if (it.key() == "path") b.path = get<std::string>(it.value(), k, file);
      else if (it.key() == "satellite") b.satellite = get<std::string>(it.value(), k, file);
      else if (it.key() == "stable_s") b.stable_s = getPositive(it.value(), k, file, 0.0, 3600);
      else if (it.key() == "rescan_s") b.rescan_s = getPositive(it.value(), k, file, 0.05, 86400);
      else bad(file, k, "unknown key (path, satellite, stable_s, rescan_s)");
    }
    if (b.path.empty()) bad(file, key + ".path", "is required");
    if (!paths.insert(b.path).second) bad(file, key + ".path", "the same directory is listed twice");
    out.push_back(std::move(b));
  }
  return out;
}

Json toJson(const SourceConfig& s) {
  Json j = {{"name", s.name},           {"url", s.url},
            {"enabled", s.enabled},     {"every_s", s.every_s},
            {"days", s.days},           {"retention_days", s.retention_days},
            {"timeout_s", s.timeout_s}, {"connect_timeout_s", s.connect_timeout_s},
            {"retries", s.retries},     {"backoff_s", s.backoff_s},
            {"max_bytes", s.max_bytes}};
  if (!s.norad_ids.empty()) j["norad_ids"] = s.norad_ids;
  if (s.satellite) j["satellite"] = *s.satellite;
  if (s.ca_file) j["ca_file"] = *s.ca_file;
  if (s.auth.any()) {
    Json a = Json::object();
    if (s.auth.username) a["username"] = *s.auth.username;
    if (s.auth.password_file) a["password_file"] = *s.auth.password_file;
    if (s.auth.password_env) a["password_env"] = *s.auth.password_env;
    if (s.auth.token_file) a["token_file"] = *s.auth.token_file;
    if (s.auth.token_env) a["token_env"] = *s.auth.token_env;
    if (s.auth.send_to_redirects) a["send_to_redirects"] = true;
    j["auth"] = a;
  }
  return j;
}

Json toJson(const InboxConfig& i) {
  Json j = {{"path", i.path}, {"stable_s", i.stable_s}, {"rescan_s", i.rescan_s}};
  if (i.satellite) j["satellite"] = *i.satellite;
  return j;
}

std::string isoFromUnix(double unix_s) {
  const double fl = std::floor(unix_s);
  const auto secs = static_cast<std::int64_t>(fl);
  int ms = static_cast<int>(std::lround((unix_s - fl) * 1000.0));
  std::int64_t s = secs;
  if (ms >= 1000) {
    ms -= 1000;
    ++s;
  }
  const CivilDay d = civilDayFromUnix(s);
  const std::int64_t sod = s - unixFromCivilDay(d);
  char b[40];
  std::snprintf(b, sizeof b, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", d.year, d.month, d.day,
                static_cast<int>(sod / 3600), static_cast<int>(sod / 60 % 60), static_cast<int>(sod % 60), ms);
  return b;
}

std::optional<double> unixFromIso(const std::string& iso) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0.0;
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%lf", &y, &mo, &d, &h, &mi, &sec) != 6) return std::nullopt;
  return static_cast<double>(unixFromCivilDay({y, mo, d})) + h * 3600.0 + mi * 60.0 + sec;
}

namespace {
Json fetchJson(const storage::SourceFetchRecord& r) {
  Json j = {{"id", r.id},
            {"url", r.url},
            {"started_at", r.started_at},
            {"finished_at", r.finished_at},
            {"attempts", r.attempts},
            {"http_status", r.http_status ? Json(*r.http_status) : Json(nullptr)},
            {"bytes", r.bytes},
            {"outcome", storage::fetchOutcomeName(r.outcome)},
            {"file_id", r.file_id ? Json(*r.file_id) : Json(nullptr)}};
  if (r.sha256) j["sha256"] = storage::toHex(*r.sha256);
  if (r.error) j["error"] = *r.error;
  return j;
}
}  // namespace

Json sourceStatusJson(storage::Database& db, const SourceConfig& s, double now_unix) {
  const storage::SourceFetchSummary sum = storage::SourceFetchStore(db).summary(s.name);
  Json j = {{"id", s.name}, {"configuration", toJson(s)}};
  j["last_fetch"] = sum.last ? fetchJson(*sum.last) : Json(nullptr);
  j["last_success"] = sum.last_success ? fetchJson(*sum.last_success) : Json(nullptr);
  j["last_error"] = sum.last_failure ? Json{{"at", sum.last_failure->started_at},
                                            {"url", sum.last_failure->url},
                                            {"error", sum.last_failure->error.value_or("")}}
                                      : Json(nullptr);
  j["consecutive_failures"] = sum.consecutive_failures;
  j["fetches"] = {{"total", sum.total}, {"failed", sum.failed}};
  double next = now_unix;
  if (sum.last) {
    if (auto t = unixFromIso(sum.last->started_at)) next = std::max(now_unix, *t + s.every_s);
  }
  j["next_run"] = s.enabled ? Json(isoFromUnix(next)) : Json(nullptr);
  j["urls_now"] = sourceUrls(s, static_cast<std::int64_t>(now_unix));
  return j;
}

std::string sourceMetricsText(storage::Database& db, const std::vector<SourceConfig>& sources) {
  if (sources.empty()) return {};
  std::string up = "# HELP ogns_source_up 1 when the newest fetch of the source succeeded (ingested, already held or not modified).\n"
                   "# TYPE ogns_source_up gauge\n";
  std::string last_ok = "# HELP ogns_source_last_success_timestamp_seconds Unix time of the newest successful fetch (0: never).\n"
                        "# TYPE ogns_source_last_success_timestamp_seconds gauge\n";
  std::string fails = "# HELP ogns_source_consecutive_failures Failed fetches since the newest success.\n"
                      "# TYPE ogns_source_consecutive_failures gauge\n";
  std::string total = "# HELP ogns_source_fetches Fetches recorded (within retention) by outcome class.\n"
                      "# TYPE ogns_source_fetches gauge\n";
  char b[512];
  for (const SourceConfig& s : sources) {
    const storage::SourceFetchSummary sum = storage::SourceFetchStore(db).summary(s.name);
    const char* n = s.name.c_str();  // names are [A-Za-z0-9._-]: no label escaping needed
    std::snprintf(b, sizeof b, "ogns_source_up{source=\"%s\"} %d\n", n,
                  sum.last && storage::fetchSucceeded(sum.last->outcome) ? 1 : 0);
    up += b;
    double t = 0.0;
    if (sum.last_success) t = unixFromIso(sum.last_success->started_at).value_or(0.0);
    std::snprintf(b, sizeof b, "ogns_source_last_success_timestamp_seconds{source=\"%s\"} %.3f\n", n, t);
    last_ok += b;
    std::snprintf(b, sizeof b, "ogns_source_consecutive_failures{source=\"%s\"} %d\n", n, sum.consecutive_failures);
    fails += b;
    std::snprintf(b, sizeof b, "ogns_source_fetches{source=\"%s\",outcome=\"ok\"} %lld\n", n,
                  static_cast<long long>(sum.total - sum.failed));
    total += b;
    std::snprintf(b, sizeof b, "ogns_source_fetches{source=\"%s\",outcome=\"failed\"} %lld\n", n,
                  static_cast<long long>(sum.failed));
    total += b;
  }
  return up + last_ok + fails + total;
}

}  // namespace ogns::api
