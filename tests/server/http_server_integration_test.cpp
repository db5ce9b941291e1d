// Starts the real HTTP server on an ephemeral loopback port and talks to it
// with a real HTTP client (Beast), as an operator's curl would.

#include "server/http_server.h"

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <thread>

#include "storage/token_store.h"

namespace ogns::server {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;

http::response<http::string_body> request(unsigned short port, http::verb verb, const std::string& target,
                                          const std::string& body = "", const std::string& token = "") {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) req.set(http::field::content_type, "application/json");
  req.body() = body;
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(stream, buf, res);
  beast::error_code ec;
  stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
  return res;
}

class ServerIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    service_ = std::make_unique<api::Service>(api::ServiceConfig{":memory:"}, storage::Database::open(":memory:"),
                                              std::chrono::system_clock::now());
    HttpServerConfig cfg;
    cfg.port = 0;
    cfg.threads = 2;
    cfg.drain_timeout = std::chrono::milliseconds(2000);
    server_ = std::make_unique<HttpServer>(cfg, *service_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(false); });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }
  std::unique_ptr<api::Service> service_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  unsigned short port_ = 0;
};

TEST_F(ServerIntegration, HealthAnswersJson) {
  auto res = request(port_, http::verb::get, "/v1/health");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "application/json");
  auto j = nlohmann::json::parse(res.body());
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GE(j["database"]["schema_version"].get<int>(), 1);
}

TEST_F(ServerIntegration, UnknownRouteIs404WithJsonBody) {
  auto res = request(port_, http::verb::get, "/v1/nope");
  EXPECT_EQ(res.result_int(), 404);
  EXPECT_EQ(nlohmann::json::parse(res.body())["error"]["code"], "not_found");
}

TEST_F(ServerIntegration, OversizeBodyIs413BeforeTheBodyIsSent) {
  // Announce 2 MiB and send only the header: the server must refuse from the
  // Content-Length alone, without waiting for (or buffering) the body.
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
  http::request<http::empty_body> req{http::verb::post, "/v1/health", 11};
  req.set(http::field::host, "127.0.0.1");
  req.content_length(2u << 20);
  http::request_serializer<http::empty_body> sr{req};
  http::write_header(stream, sr);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(stream, buf, res);
  EXPECT_EQ(res.result_int(), 413);
  EXPECT_EQ(nlohmann::json::parse(res.body())["error"]["code"], "payload_too_large");
}

TEST_F(ServerIntegration, AuthenticationOverRealHttp) {
  std::string viewer, op;
  service_->context().db->with([&](storage::Database& db) {
    storage::TokenStore t(db);
    viewer = t.create("v", storage::Role::kViewer).secret;
    op = t.create("o", storage::Role::kOperator).secret;
  });
  EXPECT_EQ(request(port_, http::verb::get, "/v1/targets").result_int(), 401);
  EXPECT_EQ(request(port_, http::verb::get, "/v1/targets", "", "ogns_wrong").result_int(), 401);
  EXPECT_EQ(request(port_, http::verb::get, "/v1/targets", "", viewer).result_int(), 200);
  const std::string body = R"({"name":"Rio","lat_deg":-22.9068,"lon_deg":-43.1729})";
  EXPECT_EQ(request(port_, http::verb::post, "/v1/targets", body, viewer).result_int(), 403);
  auto created = request(port_, http::verb::post, "/v1/targets", body, op);
  EXPECT_EQ(created.result_int(), 201);
  EXPECT_EQ(nlohmann::json::parse(created.body())["lat_deg"], -22.9068);
  auto bad = request(port_, http::verb::post, "/v1/targets", "{oops", op);
  EXPECT_EQ(bad.result_int(), 400);
  EXPECT_EQ(nlohmann::json::parse(bad.body())["error"]["code"], "invalid_argument");
  // A revoked token is refused at once (no cache of verified tokens).
  service_->context().db->with([&](storage::Database& db) {
    storage::TokenStore t(db);
    for (const auto& rec : t.list()) {
      if (rec.name == "o") t.revoke(rec.id);
    }
  });
  auto revoked = request(port_, http::verb::get, "/v1/targets", "", op);
  EXPECT_EQ(revoked.result_int(), 401);
  EXPECT_EQ(nlohmann::json::parse(revoked.body())["error"]["code"], "unauthorized");
  EXPECT_EQ(request(port_, http::verb::get, "/v1/targets", "", viewer).result_int(), 200);
}

TEST_F(ServerIntegration, ConcurrentRequests) {
  std::vector<std::thread> clients;
  std::atomic<int> ok{0};
  for (int i = 0; i < 8; ++i) {
    clients.emplace_back([&] {
      for (int k = 0; k < 20; ++k)
        if (request(port_, http::verb::get, "/v1/health").result_int() == 200) ++ok;
    });
  }
  for (auto& c : clients) c.join();
  EXPECT_EQ(ok.load(), 160);
}

}  // namespace
}  // namespace ogns::server
