#pragma once
// A loopback HTTP/1.1 server for the source tests (Boost.Beast,
// synchronous, one thread per connection): the test's own handler decides
// each response; every request is kept for the test to inspect.

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ogns::test {

namespace http = boost::beast::http;

class TestHttpServer {
 public:
  using Request = http::request<http::string_body>;
  using Response = http::response<http::string_body>;
  using Handler = std::function<Response(const Request&)>;

  explicit TestHttpServer(Handler h)
      : handler_(std::move(h)), acceptor_(ioc_, {boost::asio::ip::make_address("127.0.0.1"), 0}) {
    port_ = acceptor_.local_endpoint().port();
    thread_ = std::thread([this] { acceptLoop(); });
  }
  ~TestHttpServer() {
    stopping_ = true;
    try {  // wake the blocking accept
      boost::asio::io_context io;
      boost::asio::ip::tcp::socket s(io);
      s.connect({boost::asio::ip::make_address("127.0.0.1"), port_});
    } catch (...) {
    }
    thread_.join();
    for (auto& t : conns_) t.join();
  }
  unsigned short port() const { return port_; }
  std::string base() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::vector<Request> requests() const {
    std::lock_guard<std::mutex> l(mutex_);
    return requests_;
  }
  std::size_t count(const std::string& path_prefix) const {
    std::lock_guard<std::mutex> l(mutex_);
    std::size_t n = 0;
    for (const auto& r : requests_)
      if (std::string(r.target()).rfind(path_prefix, 0) == 0) ++n;
    return n;
  }

  static Response reply(const Request& req, http::status st, std::string body = {}) {
    Response r{st, req.version()};
    r.set(http::field::content_type, "application/octet-stream");
    r.body() = std::move(body);
    r.prepare_payload();
    return r;
  }

 private:
  void acceptLoop() {
    for (;;) {
      boost::asio::ip::tcp::socket sock(ioc_);
      boost::system::error_code ec;
      acceptor_.accept(sock, ec);
      if (stopping_ || ec) return;
      conns_.emplace_back([this, s = std::move(sock)]() mutable { serve(std::move(s)); });
    }
  }
  void serve(boost::asio::ip::tcp::socket sock) {
    boost::beast::flat_buffer buf;
    boost::system::error_code ec;
    for (;;) {
      Request req;
      http::read(sock, buf, req, ec);
      if (ec) return;
      {
        std::lock_guard<std::mutex> l(mutex_);
        requests_.push_back(req);
      }
      Response res = handler_(req);
      res.keep_alive(req.keep_alive());
      http::write(sock, res, ec);
      if (ec || !req.keep_alive()) return;
    }
  }

  Handler handler_;
  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  unsigned short port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  std::vector<std::thread> conns_;
  mutable std::mutex mutex_;
  std::vector<Request> requests_;
};

}  // namespace ogns::test
