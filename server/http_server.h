#pragma once
// The HTTP/1.1 listener of `ogns serve`, on Boost.Beast over Asio.
//
// Shape follows Beast's advanced server: one io_context shared by N threads,
// one strand per connection, a free request handler (api::Service::handle)
// that knows nothing of sockets. Every limit is explicit: header size, body
// size per route (from the route table), read/write/idle timeouts; upload
// routes are spooled to files (see HttpServerConfig::upload_dir). stop()
// (also on SIGINT/SIGTERM) closes the listener, lets in-flight requests
// finish, closes idle keep-alive connections, and ends after drain_timeout at
// the latest.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "api/service.h"

namespace ogns::server {

struct HttpServerConfig {
  std::string address = "127.0.0.1";
  unsigned short port = 8080;  // 0 = pick an ephemeral port (tests)
  int threads = 2;
  // Handlers of blocking routes (uploads, RouteInfo::blocking) run on this
  // many extra threads, so a 6 MB ingest does not stall the I/O threads
  // that answer everyone else (bench/RESULTS.md, API load).
  int blocking_threads = 2;
  std::size_t header_limit = 16 * 1024;                 // bytes
  std::chrono::milliseconds read_timeout{30'000};       // header+body of one request
  std::chrono::milliseconds write_timeout{60'000};      // one response
  std::chrono::milliseconds idle_timeout{60'000};       // keep-alive wait for the next request
  std::chrono::milliseconds drain_timeout{15'000};      // after stop(), before forcing close
  // Uploads (routes with RouteInfo::file_body, POST /v1/files): the body is
  // streamed to a file in upload_dir as it arrives (Beast file_body), never
  // held in memory; the file is removed after the response. Its limit is the
  // smaller of the route's body_limit and upload_limit, and it may take up
  // to upload_timeout to arrive (a 512 MiB upload over a slow link needs
  // more than read_timeout).
  std::string upload_dir = "var/uploads";
  std::size_t upload_limit = 512ull << 20;              // bytes
  std::chrono::milliseconds upload_timeout{600'000};    // body of one upload
  // The operator dashboard (web/, server/static_files.h): the directory of
  // its files, read once by the constructor and served at / for GET and
  // HEAD on every path outside /v1/ and /metrics. Empty = no dashboard
  // (those paths answer the API's JSON 404).
  std::string web_dir;
};

class HttpServer {
 public:
  HttpServer(HttpServerConfig config, const api::Service& service);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Opens and binds the listening socket; returns the bound port. Throws
  // ogns::Error(kIo) with a hint when the address is in use or invalid.
  unsigned short bind();
  // Serves until stop() or (if handle_signals) SIGINT/SIGTERM. Blocks.
  void run(bool handle_signals = true);
  // Thread-safe; returns immediately, run() returns after the drain.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ogns::server
