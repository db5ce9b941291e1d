// POST /v1/files over real HTTP: the GRACE-A day uploaded (201, then 200
// with the same id), a 64 MiB body streamed to the upload directory with
// the server's peak memory staying far below the body size, the spool file
// removed afterwards, and a body announced above 512 MiB refused with 413
// before it is sent.

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <thread>

#include "server/http_server.h"
#include "storage/satellite_store.h"
#include "storage/token_store.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;

// Peak resident set size of this process [kB] (VmHWM), after resetting it
// when `reset` (Linux /proc/self/clear_refs "5").
long peakRssKb(bool reset) {
  if (reset) std::ofstream("/proc/self/clear_refs") << "5";
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

class UploadIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ogns_upload_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string db = (dir_ / "ogns.db").string();
    service_ = std::make_unique<api::Service>(api::ServiceConfig{db}, storage::Database::open(db),
                                              std::chrono::system_clock::now());
    service_->context().db->with([&](storage::Database& d) {
      token_ = storage::TokenStore(d).create("ops", storage::Role::kOperator).secret;
      storage::SatelliteRecord s;
      s.name = "GRACE-A";
      storage::SatelliteStore(d).create(s);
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
  // Streams `path` as the body (Beast file_body on the client too).
  http::response<http::string_body> post(const std::string& target, const std::string& path) {
    net::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
    http::request<http::file_body> req{http::verb::post, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::authorization, "Bearer " + token_);
    req.set(http::field::content_type, "application/octet-stream");
    beast::error_code ec;
    req.body().open(path.c_str(), beast::file_mode::scan, ec);
    EXPECT_FALSE(ec) << ec.message();
    req.prepare_payload();
    http::write(stream, req);
    beast::flat_buffer buf;
    http::response<http::string_body> res;
    http::read(stream, buf, res);
    return res;
  }

  fs::path dir_;
  std::unique_ptr<api::Service> service_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  unsigned short port_ = 0;
  std::string token_;
};

TEST_F(UploadIntegration, GraceADayUploadedTwice) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  const std::string file = ogns::test::sharedData("grace-a-2007-080/graa0800.07o.gz");
  auto a = post("/v1/files?name=graa0800.07o.gz", file);
  ASSERT_EQ(a.result_int(), 201) << a.body();
  const auto ja = nlohmann::json::parse(a.body());
  EXPECT_EQ(ja["file"]["record_count"], 8640);
  EXPECT_EQ(ja["file"]["satellite_id"], 1);
  EXPECT_EQ(a[http::field::location], "/v1/files/" + std::to_string(ja["file"]["id"].get<int>()));
  auto b = post("/v1/files?name=again.gz", file);
  ASSERT_EQ(b.result_int(), 200) << b.body();
  EXPECT_EQ(nlohmann::json::parse(b.body())["file"]["id"], ja["file"]["id"]);
  EXPECT_TRUE(fs::is_empty(dir_ / "uploads"));  // spool files are removed
}

TEST_F(UploadIntegration, LargeBodiesStreamToDiskWithFlatMemory) {
  const std::string big = (dir_ / "big.bin").string();
  {
    std::ofstream out(big, std::ios::binary);
    std::string block(1 << 20, 'x');
    for (int i = 0; i < 64; ++i) out << block;  // 64 MiB of something that is no GNSS format
  }
  const long before = peakRssKb(true);
  auto res = post("/v1/files?name=big.bin", big);
  const long peak = peakRssKb(false);
  ASSERT_EQ(res.result_int(), 422) << res.body();
  EXPECT_EQ(nlohmann::json::parse(res.body())["file"]["size_bytes"], 64u << 20);
  if (before > 0 && peak > 0) {
    // Client and server share this process; neither holds the body.
    EXPECT_LT(peak - before, 24 * 1024) << "peak RSS grew by " << (peak - before) / 1024 << " MiB";
  }
  EXPECT_TRUE(fs::is_empty(dir_ / "uploads"));
}

TEST_F(UploadIntegration, AboveTheRouteLimitIs413BeforeTheBody) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
  http::request<http::empty_body> req{http::verb::post, "/v1/files", 11};
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::authorization, "Bearer " + token_);
  req.content_length((512ull << 20) + 1);
  http::request_serializer<http::empty_body> sr{req};
  http::write_header(stream, sr);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(stream, buf, res);
  EXPECT_EQ(res.result_int(), 413);
  EXPECT_NE(res.body().find("536870912"), std::string::npos) << res.body();
}

}  // namespace
}  // namespace ogns::server
