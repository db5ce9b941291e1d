// The dashboard's files over real HTTP (server/http_server.cpp with
// HttpServerConfig::web_dir): GET and HEAD of / and a module, revalidation
// (If-None-Match -> 304), percent-encoded traversal refused, and the API's
// own answers unchanged beside it (JSON 404 under /v1, /metrics still the
// API's, POST / not a file).

#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "server/http_server.h"

namespace ogns::server {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace fs = std::filesystem;

http::response<http::string_body> fetch(unsigned short port, http::verb verb, const std::string& target,
                                        const std::string& if_none_match = "") {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!if_none_match.empty()) req.set(http::field::if_none_match, if_none_match);
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buf;
  http::response_parser<http::string_body> parser;
  parser.skip(verb == http::verb::head);  // a HEAD answer has a Content-Length but no body
  http::read(stream, buf, parser);
  beast::error_code ec;
  stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
  return parser.release();
}

class DashboardHttpIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ogns_dash_http_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "web" / "js");
    std::ofstream(dir_ / "web" / "index.html") << "<!doctype html><title>ogns</title>";
    std::ofstream(dir_ / "web" / "js" / "app.js") << "export {};\n";
    std::ofstream(dir_ / "secret") << "no";
    service_ = std::make_unique<api::Service>(api::ServiceConfig{":memory:"}, storage::Database::open(":memory:"),
                                              std::chrono::system_clock::now());
    HttpServerConfig cfg;
    cfg.port = 0;
    cfg.web_dir = (dir_ / "web").string();
    cfg.drain_timeout = std::chrono::milliseconds(2000);
    server_ = std::make_unique<HttpServer>(cfg, *service_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(false); });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
    fs::remove_all(dir_);
  }
  fs::path dir_;
  std::unique_ptr<api::Service> service_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  unsigned short port_ = 0;
};

TEST_F(DashboardHttpIntegration, ServesTheFilesBesideTheApi) {
  auto res = fetch(port_, http::verb::get, "/");
  ASSERT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(res.body(), "<!doctype html><title>ogns</title>");
  const std::string etag(res[http::field::etag]);
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(fetch(port_, http::verb::get, "/", etag).result_int(), 304);
  auto head = fetch(port_, http::verb::head, "/");
  EXPECT_EQ(head.result_int(), 200);
  EXPECT_TRUE(head.body().empty());
  EXPECT_EQ(head[http::field::content_length], "34");
  res = fetch(port_, http::verb::get, "/js/app.js?v=1");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/javascript; charset=utf-8");
  for (const char* bad : {"/%2e%2e/secret", "/js/%2E%2E/%2e%2e/secret", "/nothing.js"}) {
    res = fetch(port_, http::verb::get, bad);
    EXPECT_EQ(res.result_int(), 404) << bad;
    EXPECT_EQ(nlohmann::json::parse(res.body())["error"]["code"], "not_found") << bad;
  }
  res = fetch(port_, http::verb::get, "/v1/nope");
  EXPECT_EQ(res.result_int(), 404);
  EXPECT_NE(res.body().find("no such route"), std::string::npos);          // the router's 404, not the dashboard's
  EXPECT_EQ(fetch(port_, http::verb::get, "/metrics").result_int(), 401);  // the API's route, which wants a token
  EXPECT_EQ(fetch(port_, http::verb::get, "/v1/health").result_int(), 200);
  res = fetch(port_, http::verb::post, "/");
  EXPECT_EQ(res.result_int(), 404);
  EXPECT_NE(res.body().find("no such route"), std::string::npos);
}

}  // namespace
}  // namespace ogns::server
