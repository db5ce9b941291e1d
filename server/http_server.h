#pragma once
// The HTTP/1.1 listener of `ogns serve`, on Boost.Beast over Asio; HTTPS
// (TLS 1.2+, OpenSSL through beast::ssl_stream) when a certificate is set.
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
#include "server/auth_failure_limiter.h"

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
  // TLS (issue 18): with both files set this listener speaks HTTPS only,
  // TLS 1.2 or 1.3 (OpenSSL through Boost.Beast's ssl_stream; SSLv3, TLS 1.0
  // and 1.1 are refused in the handshake). PEM files: the certificate chain
  // (the server's certificate first, then intermediates) and its private key,
  // unencrypted (no passphrase prompt in a daemon; keep it readable by the
  // ogns user only). Read once at start: a renewed certificate needs a restart.
  std::string tls_cert_file;
  std::string tls_key_file;
  // A request with a bearer token over plain HTTP that reached a non-loopback
  // address of this machine is refused (403 insecure_transport): the token
  // crossed the network in clear text. Loopback (127.0.0.0/8, ::1) is always
  // allowed, also on a 0.0.0.0 listener. Set this only on a network you trust
  // (or behind a TLS-terminating proxy on another machine).
  bool allow_plain_http_tokens = false;
  // Refused tokens per client address (server/auth_failure_limiter.h).
  AuthFailureLimits auth_failures;
};

// True for 127.0.0.0/8, ::1 and IPv4-mapped 127.x addresses.
bool isLoopbackAddress(const std::string& address);

class HttpServer {
 public:
  HttpServer(HttpServerConfig config, const api::Service& service);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Opens and binds the listening socket; returns the bound port. Throws
  // ogns::Error(kIo) with a hint when the address is in use or invalid.
  // (The constructor throws ogns::Error when the TLS certificate or key
  // cannot be loaded, naming the file.)
  unsigned short bind();
  // Serves until stop() or (if handle_signals) SIGINT/SIGTERM. Blocks.
  void run(bool handle_signals = true);
  // Thread-safe; returns immediately, run() returns after the drain.
  void stop();
  bool tls() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ogns::server
