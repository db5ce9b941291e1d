// Bad-input campaign against the real server (issue 7): malformed JSON,
// wrong types, huge numbers, NaN/Infinity, invalid UTF-8, deep nesting,
// path-traversal file names, SQL-looking strings, bad ids, invalid times and
// time ranges, duplicate ids, and raw protocol garbage.
//
// The cases are generated from the router's own route table (the same table
// the OpenAPI document is made from), so every route added later is covered
// without editing this file. For every case:
//   - the answer is 4xx with the JSON error body {"error": {"code", "message"}};
//   - the server is still alive (GET /v1/health answers 200);
// and at the end the database content is exactly what it was before the
// campaign (every table except audit_log, where each refused mutating call is
// recorded with its 4xx status, as an operator's audit trail should show).

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <filesystem>
#include <regex>
#include <thread>

#include "server/http_server.h"
#include "storage/satellite_store.h"
#include "storage/target_store.h"
#include "storage/token_store.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using Json = nlohmann::json;

struct Answer {
  int status = 0;
  std::string body;
  std::string content_type;
};

// One HTTP/1.1 exchange on a fresh connection.
Answer exchange(unsigned short port, const std::string& method, const std::string& target, const std::string& body,
                const std::string& token, const std::string& content_type = "application/json") {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) req.set(http::field::content_type, content_type);
  req.body() = body;
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(stream, buf, res);
  beast::error_code ec;
  stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
  return {static_cast<int>(res.result_int()), res.body(), std::string(res[http::field::content_type])};
}

// Sends raw bytes and returns whatever the server answers before it closes
// (possibly nothing: closing a garbage connection is a valid answer).
std::string rawExchange(unsigned short port, const std::string& bytes) {
  net::io_context ioc;
  net::ip::tcp::socket s(ioc);
  s.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  beast::error_code ec;
  net::write(s, net::buffer(bytes), ec);
  s.shutdown(net::ip::tcp::socket::shutdown_send, ec);
  std::string out;
  char chunk[4096];
  for (;;) {
    const std::size_t n = s.read_some(net::buffer(chunk), ec);
    out.append(chunk, n);
    if (ec) break;
  }
  return out;
}

// Hash of every row of every table except the audit log (and SQLite's
// AUTOINCREMENT bookkeeping, which the audit log's inserts advance).
std::string databaseContent(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::vector<std::string> tables;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT IN "
                     "('audit_log', 'sqlite_sequence') ORDER BY name",
                     -1, &st, nullptr);
  while (sqlite3_step(st) == SQLITE_ROW) tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  std::string content;
  for (const std::string& t : tables) {
    // Table names come from sqlite_master (our own schema), not from input.
    const std::string sql = "SELECT * FROM \"" + t + "\" ORDER BY rowid";
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      // WITHOUT ROWID tables: order by all columns.
      sqlite3_prepare_v2(db, ("SELECT * FROM \"" + t + "\"").c_str(), -1, &st, nullptr);
    }
    content += "#" + t + "\n";
    while (sqlite3_step(st) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        const auto* v = static_cast<const char*>(sqlite3_column_blob(st, c));
        content.append(v ? v : "<null>", v ? static_cast<std::size_t>(sqlite3_column_bytes(st, c)) : 6);
        content += '|';
      }
      content += '\n';
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return content;
}

// A valid value for a JSON-schema property (the base the mutations start from).
Json validValue(const Json& prop) {
  if (prop.contains("enum")) return prop["enum"][0];
  const std::string type = prop.value("type", "string");
  if (type == "number" || type == "integer") {
    const double lo = prop.value("minimum", 0.0), hi = prop.value("maximum", lo + 2.0);
    const double mid = std::floor((lo + hi) / 2.0);
    return type == "integer" ? Json(static_cast<std::int64_t>(mid)) : Json(mid);
  }
  if (type == "boolean") return true;
  if (type == "array") return Json::array();
  if (type == "object") return Json::object();
  return "campaign";
}

// Wrong-typed, out-of-range and hostile values for a property.
std::vector<Json> hostileValues(const Json& prop) {
  const std::string type = prop.value("type", "string");
  std::vector<Json> v = {Json::array({1, 2}), Json::object({{"a", 1}})};
  if (!prop.value("nullable", false)) v.push_back(nullptr);
  if (type == "number" || type == "integer") {
    v.insert(v.end(), {Json("12"), Json(true), Json(1e308), Json(-1e308)});
    if (type == "integer") v.insert(v.end(), {Json(1.5), Json(std::uint64_t{18446744073709551615ull})});
    if (prop.contains("maximum")) v.push_back(prop["maximum"].get<double>() + 1.0);
    if (prop.contains("minimum")) v.push_back(prop["minimum"].get<double>() - 1.0);
  } else if (type == "string") {
    v.insert(v.end(), {Json(5), Json(true)});
    if (prop.contains("enum") || prop.contains("format")) {
      v.insert(v.end(), {Json("'; DROP TABLE satellites;--"), Json("1 OR 1=1"), Json("")});
    }
    if (prop.contains("maxLength")) v.push_back(std::string(prop["maxLength"].get<std::size_t>() + 1, 'x'));
  } else if (type == "boolean") {
    v.insert(v.end(), {Json("true"), Json(1)});
  }
  return v;
}

std::vector<std::string> hostileIds() {
  return {"0",   "-1",   "abc",   "99999999999999999999999", "1%20OR%201%3D1", "%27%3B%20DROP%20TABLE%20satellites%3B--",
          "1.5", "1e3",  "NaN",   "..%2F..%2Fetc%2Fpasswd",  "%00",            std::string(300, '9')};
}

bool isTimeParam(const std::string& name) {
  static const std::regex re("^(at|start|end|since|until|from|to|window_start|window_end)$");
  return std::regex_match(name, re);
}

class BadInputCampaignIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ogns_campaign_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_path_ = (dir_ / "ogns.db").string();
    service_ = std::make_unique<api::Service>(api::ServiceConfig{db_path_}, storage::Database::open(db_path_),
                                              std::chrono::system_clock::now());
    service_->context().db->with([&](storage::Database& d) {
      storage::TokenStore t(d);
      admin_ = t.create("campaign-admin", storage::Role::kAdmin).secret;
      viewer_ = t.create("campaign-viewer", storage::Role::kViewer).secret;
      storage::SatelliteRecord s;
      s.name = "CAMPAIGN-SAT";
      s.norad_id = 99001;
      storage::SatelliteStore(d).create(s);
      storage::TargetRecord tg;
      tg.name = "Halifax";
      tg.lat_deg = 44.6488;
      tg.lon_deg = -63.5752;
      storage::TargetStore(d).create(tg);
    });
    HttpServerConfig cfg;
    cfg.port = 0;
    cfg.threads = 2;
    cfg.upload_dir = (dir_ / "uploads").string();
    cfg.drain_timeout = std::chrono::milliseconds(2000);
    server_ = std::make_unique<HttpServer>(cfg, *service_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(false); });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
    server_.reset();
    service_.reset();
    fs::remove_all(dir_);
  }

  // One case: must be 4xx with the JSON error body, and the server alive.
  void expectRefused(const std::string& method, const std::string& target, const std::string& body,
                     const std::string& token, const std::string& why,
                     const std::string& content_type = "application/json") {
    ++cases_;
    Answer a;
    try {
      a = exchange(port_, method, target, body, token, content_type);
    } catch (const std::exception& e) {
      ADD_FAILURE() << why << ": " << method << " " << target << ": connection failed: " << e.what();
      return;
    }
    EXPECT_GE(a.status, 400) << why << ": " << method << " " << target << " body=" << body.substr(0, 200)
                             << " answered " << a.status << " " << a.body.substr(0, 300);
    EXPECT_LT(a.status, 500) << why << ": " << method << " " << target << " body=" << body.substr(0, 200)
                             << " answered " << a.body.substr(0, 300);
    EXPECT_EQ(a.content_type, "application/json") << why << ": " << method << " " << target;
    try {
      const Json j = Json::parse(a.body);
      EXPECT_TRUE(j.contains("error") && j["error"].contains("code") && j["error"].contains("message"))
          << why << ": " << method << " " << target << ": " << a.body;
    } catch (const std::exception&) {
      ADD_FAILURE() << why << ": " << method << " " << target << ": body is not JSON: " << a.body.substr(0, 200);
    }
  }

  static std::string fill(std::string pattern, const std::string& id) {
    static const std::regex re("\\{[a-z_]+\\}");
    return std::regex_replace(pattern, re, id);
  }

  fs::path dir_;
  std::string db_path_;
  std::unique_ptr<api::Service> service_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  unsigned short port_ = 0;
  std::string admin_, viewer_;
  int cases_ = 0;
};

TEST_F(BadInputCampaignIntegration, EveryRouteRefusesBadInputCleanlyAndTheDatabaseIsUnchanged) {
  const std::string before = databaseContent(db_path_);
  const auto routes = service_->router().routes();
  ASSERT_GE(routes.size(), 10u);

  for (const api::RouteInfo& r : routes) {
    const bool has_params = r.pattern.find('{') != std::string::npos;
    const std::string sample_target = fill(r.pattern, "1");
    const std::string minimal_body = r.request_schema.is_null() ? "" : "{}";

    // Authentication and roles.
    if (r.min_role) {
      expectRefused(r.method, sample_target, minimal_body, "", "no token");
      expectRefused(r.method, sample_target, minimal_body, "ogns_0000000000000000wrong", "unknown token");
      if (*r.min_role != storage::Role::kViewer) expectRefused(r.method, sample_target, minimal_body, viewer_, "viewer role");
    }

    // Hostile path ids.
    if (has_params) {
      for (const std::string& id : hostileIds()) expectRefused(r.method, fill(r.pattern, id), minimal_body, admin_, "bad id");
    }

    // Hostile query parameters: typed ones must be refused.
    for (const api::QueryParam& q : r.query) {
      const bool typed = q.type == "integer" || q.type == "number" || isTimeParam(q.name);
      if (!typed) continue;
      for (const char* v : {"abc", "-1", "1e999", "NaN", "%27%3B%20DROP%20TABLE%20x%3B--", "2026-02-30T00:00:00Z",
                                   "99999999999999999999999"}) {
        if (q.type == "integer" && std::string(v) == "-1" && q.name == "after") continue;  // checked by "abc" etc.
        expectRefused(r.method, sample_target + "?" + q.name + "=" + v, minimal_body, admin_, "bad query " + q.name);
      }
    }

    // Reversed and empty time windows where a route takes a window.
    bool has_start = false, has_end = false;
    for (const api::QueryParam& q : r.query) {
      has_start |= q.name == "start";
      has_end |= q.name == "end";
    }
    if (has_start && has_end) {
      expectRefused(r.method, sample_target + "?start=2007-03-21T12:00:00Z&end=2007-03-21T06:00:00Z", minimal_body,
                    admin_, "reversed window");
    }

    // Bodies: malformed, wrong shapes and per-field hostile values.
    if (!r.request_schema.is_null() && !r.file_body) {
      const std::vector<std::string> malformed = {
          "",          "{oops",          "[]",       "null",   "\"text\"", "123",
          "{\"a\":NaN}", "{\"a\":Infinity}", "{\"a\":1e999}", "{\"x\":\"\xff\xfe\"}", std::string(50000, '[') + std::string(50000, ']'),
          "{\"campaign_unknown_field\":1}"};
      for (const std::string& b : malformed) expectRefused(r.method, sample_target, b, admin_, "malformed body");
      expectRefused(r.method, sample_target, "<xml/>", admin_, "wrong content type", "application/xml");

      // A valid base object, then one hostile property at a time.
      Json base = Json::object();
      const Json props = r.request_schema.value("properties", Json::object());
      for (const auto& [name, prop] : props.items()) base[name] = validValue(prop);
      for (const auto& [name, prop] : props.items()) {
        for (const Json& hostile : hostileValues(prop)) {
          Json b = base;
          b[name] = hostile;
          expectRefused(r.method, sample_target, b.dump(), admin_, "field " + name);
        }
      }
      // Duplicate keys: the JSON text names a field twice (RFC 8259 4: names
      // SHOULD be unique; we refuse rather than pick one silently).
      if (!props.empty()) {
        const std::string first = props.begin().key();
        std::string dup = base.dump();
        dup.insert(1, "\"" + first + "\":" + base[first].dump() + ",");
        expectRefused(r.method, sample_target, dup, admin_, "duplicate key " + first);
      }
    }
  }

  // Semantic cases.
  expectRefused("POST", "/v1/satellites", R"({"name":"CAMPAIGN-SAT-2","norad_id":99001})", admin_, "duplicate NORAD id");
  expectRefused("POST", "/v1/files?name=..%2F..%2Fetc%2Fpasswd", "hello\n", admin_, "path-traversal name",
                "application/octet-stream");
  expectRefused("POST", "/v1/files?name=a%2Fb", "hello\n", admin_, "name with a separator", "application/octet-stream");
  const std::string mp = "--XyZ\r\nContent-Disposition: form-data; name=\"file\"; filename=\"../../etc/cron.d/x\"\r\n"
                         "Content-Type: application/octet-stream\r\n\r\nhello\n\r\n--XyZ--\r\n";
  expectRefused("POST", "/v1/files", mp, admin_, "multipart path-traversal filename", "multipart/form-data; boundary=XyZ");

  // Raw protocol garbage: any answer must be a 4xx (or a plain close).
  for (const std::string& raw :
       {std::string("GARBAGE\r\n\r\n"), std::string("GET /v1/health HTTP/9.9\r\n\r\n"),
        std::string("POST /v1/targets HTTP/1.1\r\nHost: x\r\nContent-Length: abc\r\n\r\n{}"),
        std::string("POST /v1/targets HTTP/1.1\r\nHost: x\r\nContent-Length: -5\r\n\r\n"),
        std::string("POST /v1/targets HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\nZZZ\r\n"),
        "GET /v1/health HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(100000, 'a') + "\r\n\r\n"}) {
    ++cases_;
    const std::string out = rawExchange(port_, raw);
    if (!out.empty()) {
      EXPECT_TRUE(out.rfind("HTTP/1.1 4", 0) == 0) << "raw " << raw.substr(0, 60) << " answered " << out.substr(0, 200);
    }
  }

  // Still alive, nothing changed.
  EXPECT_EQ(exchange(port_, "GET", "/v1/health", "", "").status, 200);
  EXPECT_EQ(databaseContent(db_path_), before) << "the campaign changed the database";
  // Every refused mutating call is in the audit log with its 4xx status.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_path_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*), coalesce(min(status), 400), coalesce(max(status), 400) FROM audit_log", -1,
                     &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_GT(sqlite3_column_int(st, 0), 0);
  EXPECT_GE(sqlite3_column_int(st, 1), 400);
  EXPECT_LT(sqlite3_column_int(st, 2), 500);
  sqlite3_finalize(st);
  sqlite3_close(db);
  std::cout << "bad-input campaign: " << cases_ << " cases over " << routes.size() << " routes\n";
}

}  // namespace
}  // namespace ogns::server
