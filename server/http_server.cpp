#include "server/http_server.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <openssl/ssl.h>

#include <boost/asio.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <list>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "api/error_mapping.h"
#include "core/error.h"
#include "server/static_files.h"

#include <nlohmann/json.hpp>

namespace ogns::server {

namespace net = boost::asio;
namespace ssl = net::ssl;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = net::ip::tcp;

bool isLoopbackAddress(const std::string& address) {
  beast::error_code ec;
  net::ip::address a = net::ip::make_address(address, ec);
  if (ec) return false;
  if (a.is_v6() && a.to_v6().is_v4_mapped()) a = net::ip::make_address_v4(net::ip::v4_mapped, a.to_v6());
  return a.is_loopback();
}

namespace {

// The TLS context of an HTTPS listener: TLS 1.2 minimum (RFC 8996 deprecates
// 1.0 and 1.1), OpenSSL's default cipher list at its default security level
// (forward-secret AEAD suites first), no compression, no session tickets
// reused across restarts (no ticket key to manage), server cipher order.
// Throws Error(kInvalidArgument) naming the file that cannot be used.
std::unique_ptr<ssl::context> makeTlsContext(const std::string& cert_file, const std::string& key_file) {
  if (cert_file.empty() != key_file.empty()) {
    throw Error(ErrorCode::kInvalidArgument,
                "TLS needs both a certificate and its private key (--tls-cert and --tls-key, or tls_cert_file and "
                "tls_key_file in the configuration)",
                {.field = cert_file.empty() ? "tls_cert_file" : "tls_key_file"});
  }
  if (cert_file.empty()) return nullptr;
  for (const auto& [file, field] : {std::pair{cert_file, "tls_cert_file"}, std::pair{key_file, "tls_key_file"}}) {
    std::ifstream in(file);
    if (!in) {
      throw Error(ErrorCode::kInvalidArgument, "cannot read the TLS " + std::string(field == std::string("tls_cert_file") ? "certificate" : "private key") +
                                                   " file (check the path and that the ogns user may read it)",
                  {.file = file, .field = field});
    }
  }
  auto ctx = std::make_unique<ssl::context>(ssl::context::tls_server);
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                   ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 | ssl::context::single_dh_use |
                   ssl::context::no_compression);
  SSL_CTX_set_min_proto_version(ctx->native_handle(), TLS1_2_VERSION);
  SSL_CTX_set_options(ctx->native_handle(), SSL_OP_CIPHER_SERVER_PREFERENCE | SSL_OP_NO_TICKET | SSL_OP_NO_RENEGOTIATION);
  beast::error_code ec;
  ctx->use_certificate_chain_file(cert_file, ec);
  if (ec) {
    throw Error(ErrorCode::kInvalidArgument,
                "the TLS certificate file is not a PEM certificate chain (" + ec.message() +
                    "); give the server certificate first, then its intermediates",
                {.file = cert_file, .field = "tls_cert_file"});
  }
  ctx->use_private_key_file(key_file, ssl::context::pem, ec);
  if (ec) {
    throw Error(ErrorCode::kInvalidArgument,
                "the TLS private key file is not an unencrypted PEM private key (" + ec.message() +
                    "); remove a passphrase with 'openssl pkey -in KEY -out KEY.plain'",
                {.file = key_file, .field = "tls_key_file"});
  }
  if (SSL_CTX_check_private_key(ctx->native_handle()) != 1) {
    throw Error(ErrorCode::kInvalidArgument, "the TLS private key does not match the certificate",
                {.file = key_file, .field = "tls_key_file", .expected = "the key of " + cert_file});
  }
  std::error_code fec;
  const auto perms = std::filesystem::status(key_file, fec).permissions();
  if (!fec && (perms & (std::filesystem::perms::group_read | std::filesystem::perms::others_read)) !=
                  std::filesystem::perms::none) {
    spdlog::warn("TLS private key {} is readable by other users: chmod 600 it (or 640 with group ogns)", key_file);
  }
  return ctx;
}

struct SessionBase {
  virtual ~SessionBase() = default;
  virtual void onStop() = 0;
};

struct Shared {
  Shared(HttpServerConfig c, const api::Service& s)
      : config(std::move(c)),
        service(s),
        tls(makeTlsContext(config.tls_cert_file, config.tls_key_file)),
        auth_failures(config.auth_failures),
        blocking_work(net::make_work_guard(blocking_pool)) {
    if (!config.web_dir.empty()) web = StaticFiles::load(config.web_dir);
    for (int i = 0; i < std::max(1, config.blocking_threads); ++i) {
      blocking_threads.emplace_back([this] {
        // Lower priority than the I/O threads (Linux: per-thread nice value),
        // so on a small machine an ingest takes the CPU the readers leave.
        setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
        blocking_pool.run();
      });
    }
  }
  ~Shared() {
    blocking_work.reset();
    for (auto& t : blocking_threads) t.join();
  }
  HttpServerConfig config;
  const api::Service& service;
  std::unique_ptr<ssl::context> tls;  // null: plain HTTP
  AuthFailureLimiter auth_failures;
  StaticFiles web;  // the dashboard (empty: not served)
  net::io_context blocking_pool;  // handlers of blocking routes
  net::executor_work_guard<net::io_context::executor_type> blocking_work;
  std::vector<std::thread> blocking_threads;
  std::atomic<bool> stopping{false};
  std::mutex sessions_mutex;
  std::list<std::weak_ptr<SessionBase>> sessions;
  std::atomic<int> live_sessions{0};
  std::function<void()> on_drained;  // called when stopping and the last session ends
};

template <class Body>
api::Request toApiRequest(const http::request<Body>& req, bool& ok) {
  api::Request out;
  out.method = std::string(req.method_string());
  const std::string target(req.target());
  const std::size_t q = target.find('?');
  ok = api::percentDecode(target.substr(0, q), out.path, false);
  if (ok && q != std::string::npos) ok = api::parseQueryString(target.substr(q + 1), out.query);
  for (const auto& field : req) {
    std::string name(field.name_string());
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out.headers[name] = std::string(field.value());
  }
  if constexpr (std::is_same_v<Body, http::string_body>) out.body = req.body();
  out.received_at = std::chrono::system_clock::now();
  return out;
}

// A spooled upload body: a new file in the upload directory, removed when
// the request is done (or the connection drops).
class SpoolFile {
 public:
  SpoolFile() = default;
  SpoolFile(const SpoolFile&) = delete;
  SpoolFile& operator=(const SpoolFile&) = delete;
  ~SpoolFile() { remove(); }
  // Picks a fresh name under `dir` (created when missing).
  void create(const std::string& dir) {
    static std::atomic<std::uint64_t> counter{0};
    std::filesystem::create_directories(dir);
    path_ = (std::filesystem::path(dir) / ("upload-" + std::to_string(::getpid()) + "-" +
                                           std::to_string(++counter) + ".part")).string();
  }
  void remove() {
    if (path_.empty()) return;
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    path_.clear();
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// One connection. Stream = beast::tcp_stream (plain HTTP) or
// beast::ssl_stream<beast::tcp_stream> (HTTPS: the TLS handshake comes
// first, under the read timeout, and close() sends close_notify).
template <class Stream>
class Session : public SessionBase, public std::enable_shared_from_this<Session<Stream>> {
  static constexpr bool kTls = !std::is_same_v<Stream, beast::tcp_stream>;

 public:
  Session(tcp::socket&& socket, Shared& shared) : stream_(makeStream(std::move(socket), shared)), shared_(shared) {
    ++shared_.live_sessions;
    beast::error_code ec;
    const auto local = lowest().socket().local_endpoint(ec);
    local_loopback_ = !ec && isLoopbackAddress(local.address().to_string());
    const auto peer = lowest().socket().remote_endpoint(ec);
    client_ = ec ? std::string("unknown") : peer.address().to_string();
  }
  ~Session() {
    if (--shared_.live_sessions == 0 && shared_.stopping && shared_.on_drained) shared_.on_drained();
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void start() {
    net::dispatch(stream_.get_executor(), [self = this->shared_from_this()] {
      if constexpr (kTls) {
        self->lowest().expires_after(self->shared_.config.read_timeout);
        self->stream_.async_handshake(ssl::stream_base::server, [self](beast::error_code ec) {
          if (ec) {
            // A client offering TLS 1.1 or less, plain HTTP on the HTTPS port, a scanner: nothing to answer.
            spdlog::debug("TLS handshake with {} failed: {}", self->client_, ec.message());
            return self->lowest().close();
          }
          self->readHeader();
        });
      } else {
        self->readHeader();
      }
    });
  }

  // Called (via post on our strand) when the server stops.
  void onStop() override {
    net::post(stream_.get_executor(), [self = this->shared_from_this()] {
      if (self->idle_) {
        beast::error_code ec;
        self->lowest().socket().shutdown(tcp::socket::shutdown_both, ec);
        self->lowest().close();
      }
    });
  }

 private:
  static Stream makeStream(tcp::socket&& socket, Shared& shared) {
    if constexpr (kTls) {
      return Stream(std::move(socket), *shared.tls);
    } else {
      return Stream(std::move(socket));
    }
  }
  beast::tcp_stream& lowest() { return beast::get_lowest_layer(stream_); }

  void readHeader() {
    if (shared_.stopping) return close();
    idle_ = true;
    spool_.remove();
    header_parser_.emplace();
    header_parser_->header_limit(static_cast<std::uint32_t>(shared_.config.header_limit));
    // No body limit while reading the header: the route decides it (onHeader).
    header_parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    lowest().expires_after(shared_.config.idle_timeout);
    http::async_read_header(stream_, buffer_, *header_parser_,
                            beast::bind_front_handler(&Session<Stream>::onHeader, this->shared_from_this()));
  }

  void onHeader(beast::error_code ec, std::size_t) {
    idle_ = false;
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == net::error::operation_aborted) {
      return close();
    }
    if (ec == http::error::header_limit) {
      return writeError(431, "header_too_large", "request header exceeds " +
                                                     std::to_string(shared_.config.header_limit) + " bytes");
    }
    if (ec) {
      return writeError(400, "bad_request", "malformed HTTP request: " + ec.message());
    }
    const auto& req = header_parser_->get();
    std::string path(req.target());
    path = path.substr(0, path.find('?'));
    std::size_t limit = 1 << 20;
    bool to_file = false;
    if (const api::RouteInfo* route = shared_.service.router().match(std::string(req.method_string()), path)) {
      limit = route->body_limit;
      to_file = route->file_body;
      if (to_file) limit = std::min(limit, shared_.config.upload_limit);
    }
    if (header_parser_->content_length() && *header_parser_->content_length() > limit) {
      return writeError(413, "payload_too_large",
                        "request body of " + std::to_string(*header_parser_->content_length()) +
                            " bytes exceeds this route's limit of " + std::to_string(limit) + " bytes");
    }
    if (!to_file) {
      parser_.emplace(std::move(*header_parser_));
      parser_->body_limit(limit);
      lowest().expires_after(shared_.config.read_timeout);
      http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&Session<Stream>::onRead, this->shared_from_this()));
      return;
    }
    // Upload: stream the body into a new file of the upload directory.
    file_parser_.emplace(std::move(*header_parser_));
    file_parser_->body_limit(limit);
    try {
      spool_.create(shared_.config.upload_dir);
    } catch (const std::exception& e) {
      spdlog::error("cannot create upload directory '{}': {}", shared_.config.upload_dir, e.what());
      return writeError(500, "internal_error", "the server cannot store uploads (upload directory unusable); "
                                                "the operator must fix upload_dir");
    }
    beast::error_code fec;
    file_parser_->get().body().open(spool_.path().c_str(), beast::file_mode::write_new, fec);
    if (fec) {
      spdlog::error("cannot create upload file '{}': {}", spool_.path(), fec.message());
      spool_.remove();
      return writeError(500, "internal_error", "the server cannot store uploads (upload file not writable); "
                                                "the operator must fix upload_dir");
    }
    auto readBody = [self = this->shared_from_this()] {
      self->lowest().expires_after(self->shared_.config.upload_timeout);
      http::async_read(self->stream_, self->buffer_, *self->file_parser_,
                       beast::bind_front_handler(&Session<Stream>::onReadFile, self));
    };
    if (beast::iequals(file_parser_->get()[http::field::expect], "100-continue")) {
      // curl asks before sending large bodies; answer at once instead of making it wait a second.
      auto cont = std::make_shared<http::response<http::empty_body>>(http::status::continue_, 11);
      lowest().expires_after(shared_.config.write_timeout);
      http::async_write(stream_, *cont, [self = this->shared_from_this(), cont, readBody](beast::error_code wec, std::size_t) {
        if (wec) return self->close();
        readBody();
      });
      return;
    }
    readBody();
  }

  void onReadFile(beast::error_code ec, std::size_t) {
    beast::error_code cec;
    file_parser_->get().body().file().close(cec);
    if (ec == http::error::body_limit) {
      spool_.remove();
      return writeError(413, "payload_too_large", "upload exceeds this route's limit");
    }
    if (ec == beast::error::timeout) {
      spool_.remove();
      return writeError(408, "request_timeout", "upload not received in time");
    }
    if (ec) {
      spool_.remove();
      return close();
    }
    const auto& req = file_parser_->get();
    bool ok = true;
    api::Request areq = toApiRequest(req, ok);
    areq.body_file = spool_.path();
    // The spool file is removed after the handler: it has stored what it
    // needed (the ingest archives the bytes).
    handleBlocking(std::move(areq), ok, req.version(), req.keep_alive(), req.method() == http::verb::head, true);
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec == http::error::body_limit) {
      return writeError(413, "payload_too_large", "request body exceeds this route's limit");
    }
    if (ec == beast::error::timeout) return writeError(408, "request_timeout", "request not received in time");
    if (ec) return close();
    const auto& req = parser_->get();
    bool ok = true;
    api::Request areq = toApiRequest(req, ok);
    if (ok && !shared_.web.empty() && (req.method() == http::verb::get || req.method() == http::verb::head) &&
        StaticFiles::isStaticPath(areq.path)) {
      return write(serveStatic(areq), req.version(), req.keep_alive(), req.method() == http::verb::head);
    }
    const api::RouteInfo* route = ok ? shared_.service.router().match(areq.method, areq.path) : nullptr;
    if (route && route->blocking) {
      return handleBlocking(std::move(areq), ok, req.version(), req.keep_alive(), req.method() == http::verb::head);
    }
    api::Response aresp = handle(std::move(areq), ok);
    write(std::move(aresp), req.version(), req.keep_alive(), req.method() == http::verb::head);
  }

  // Runs the handler on the blocking pool, then writes the answer back on
  // this connection's strand. The session (shared_ptr) lives until then, so
  // a drain waits for it like for any in-flight request.
  void handleBlocking(api::Request areq, bool ok, unsigned version, bool keep_alive, bool head,
                      bool remove_spool = false) {
    net::post(shared_.blocking_pool, [self = this->shared_from_this(), areq = std::move(areq), ok, version, keep_alive, head,
                                      remove_spool]() mutable {
      api::Response aresp = self->handle(std::move(areq), ok);
      net::post(self->stream_.get_executor(), [self, aresp = std::move(aresp), version, keep_alive, head,
                                               remove_spool]() mutable {
        if (remove_spool) self->spool_.remove();
        self->write(std::move(aresp), version, keep_alive, head);
      });
    });
  }

  // Refuses a request carrying a bearer token that came over plain HTTP to
  // a non-loopback address (unless allowed), or from a client whose tokens
  // were refused too often (429 with Retry-After); nullopt = go ahead.
  std::optional<api::Response> refuseToken(const api::Request& areq) {
    if (!areq.header("authorization")) return std::nullopt;
    if (!kTls && !local_loopback_ && !shared_.config.allow_plain_http_tokens) {
      return api::errorResponse(
          403, "insecure_transport",
          "bearer tokens are refused over plain HTTP on a non-loopback address: the token crossed the network "
          "unencrypted. Use https:// (start 'ogns serve' with --tls-cert FILE --tls-key FILE), or connect on "
          "127.0.0.1, or, on a trusted network only, start it with --allow-plain-http-tokens. If this network is "
          "not trusted, revoke the token ('ogns token revoke') and create a new one.");
    }
    if (auto wait = shared_.auth_failures.retryAfter(client_, AuthFailureLimiter::Clock::now())) {
      const auto& lim = shared_.auth_failures.limits();
      nlohmann::json body = {
          {"error",
           {{"code", "too_many_requests"},
            {"message", "too many refused bearer tokens from " + client_ + " (" + std::to_string(lim.max_failures) +
                            " within " + std::to_string(lim.window.count()) + " s): retry after " +
                            std::to_string(*wait) + " s with a valid token (check it with 'ogns token list')"},
            {"details", {{"client", client_}, {"retry_after_s", *wait}}}}}};
      api::Response r;
      r.status = 429;
      r.body = body.dump();
      r.headers.emplace_back("Retry-After", std::to_string(*wait));
      return r;
    }
    return std::nullopt;
  }

  // Runs the handler (synchronously, on this connection's strand) and records the metrics.
  api::Response handle(api::Request areq, bool ok) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string method = areq.method, path = areq.path;
    const bool has_token = areq.header("authorization") != nullptr;
    std::optional<api::Response> refused = ok ? refuseToken(areq) : std::nullopt;
    api::Response aresp = refused ? std::move(*refused)
                          : ok    ? shared_.service.handle(std::move(areq))
                                  : api::errorResponse(400, "bad_request", "malformed percent-encoding in the request target");
    if (has_token && aresp.status == 401) {
      shared_.auth_failures.recordFailure(client_, AuthFailureLimiter::Clock::now());
      spdlog::info("refused bearer token from {} for {} {}", client_, method, path);  // never the token itself
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    shared_.service.recordRequest(method, path, aresp.status, ms / 1000.0);
    if (aresp.status >= 500) {
      spdlog::warn("{} {} {} {:.2f} ms: {}", method, path, aresp.status, ms, aresp.body.substr(0, 200));
    } else {
      spdlog::debug("{} {} {} {:.2f} ms", method, path, aresp.status, ms);
    }
    return aresp;
  }

  // A dashboard file (server/static_files.h); counted in the metrics under "(dashboard)".
  api::Response serveStatic(const api::Request& areq) {
    const auto t0 = std::chrono::steady_clock::now();
    api::Response r = shared_.web.respond(areq.path, areq.header("if-none-match"));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    shared_.service.context().metrics.recordRequest(areq.method, "(dashboard)", r.status, s);
    return r;
  }

  void writeError(int status, const std::string& code, const std::string& message) {
    write(api::errorResponse(status, code, message), 11, false, false);
  }

  void write(api::Response aresp, unsigned version, bool keep_alive, bool head) {
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(aresp.status), version);
    res->set(http::field::server, "ogns");
    res->set(http::field::content_type, aresp.content_type);
    for (const auto& [name, value] : aresp.headers) res->set(name, value);
    keep_alive = keep_alive && !shared_.stopping;
    res->keep_alive(keep_alive);
    res->body() = std::move(aresp.body);
    res->prepare_payload();
    if (head) res->body().clear();
    lowest().expires_after(shared_.config.write_timeout);
    http::async_write(stream_, *res,
                      [self = this->shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
                        if (ec || !keep_alive) return self->close();
                        self->readHeader();
                      });
  }

  void close() {
    if constexpr (kTls) {
      // close_notify, then the socket; a peer that does not answer gets the write timeout.
      lowest().expires_after(std::chrono::seconds(5));
      stream_.async_shutdown([self = this->shared_from_this()](beast::error_code) { self->lowest().close(); });
    } else {
      beast::error_code ec;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      stream_.close();
    }
  }

  Stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> header_parser_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::request_parser<http::file_body>> file_parser_;
  SpoolFile spool_;
  Shared& shared_;
  bool idle_ = false;
  bool local_loopback_ = false;  // the client reached a loopback address of ours
  std::string client_;           // the peer's address (rate limit of refused tokens)
};

}  // namespace

struct HttpServer::Impl {
  Impl(HttpServerConfig cfg, const api::Service& service)
      : shared(std::move(cfg), service), ioc(std::max(1, shared.config.threads)), acceptor(net::make_strand(ioc)),
        signals(ioc), drain_timer(ioc) {
    shared.on_drained = [this] { net::post(ioc, [this] { drain_timer.cancel(); }); };
  }

  void accept() {
    acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
      if (ec) {
        if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
        spdlog::warn("accept failed: {}", ec.message());
      } else {
        std::shared_ptr<SessionBase> session;
        if (shared.tls) {
          auto s = std::make_shared<Session<beast::ssl_stream<beast::tcp_stream>>>(std::move(socket), shared);
          s->start();
          session = s;
        } else {
          auto s = std::make_shared<Session<beast::tcp_stream>>(std::move(socket), shared);
          s->start();
          session = s;
        }
        {
          std::lock_guard<std::mutex> lock(shared.sessions_mutex);
          shared.sessions.remove_if([](const std::weak_ptr<SessionBase>& w) { return w.expired(); });
          shared.sessions.push_back(session);
        }
      }
      if (!shared.stopping) accept();
    });
  }

  void beginStop() {
    if (shared.stopping.exchange(true)) return;
    spdlog::info("stopping: draining connections (at most {} ms)", shared.config.drain_timeout.count());
    net::post(acceptor.get_executor(), [this] {
      beast::error_code ec;
      acceptor.close(ec);
    });
    signals.cancel();
    {
      std::lock_guard<std::mutex> lock(shared.sessions_mutex);
      for (auto& w : shared.sessions)
        if (auto s = w.lock()) s->onStop();
    }
    drain_timer.expires_after(shared.config.drain_timeout);
    drain_timer.async_wait([this](beast::error_code ec) {
      if (!ec) {
        spdlog::warn("drain timeout reached; closing remaining connections");
        ioc.stop();
      }
    });
    if (shared.live_sessions == 0) shared.on_drained();
  }

  Shared shared;
  net::io_context ioc;
  tcp::acceptor acceptor;
  net::signal_set signals;
  net::steady_timer drain_timer;
};

HttpServer::HttpServer(HttpServerConfig config, const api::Service& service)
    : impl_(std::make_unique<Impl>(std::move(config), service)) {}

HttpServer::~HttpServer() = default;

unsigned short HttpServer::bind() {
  beast::error_code ec;
  const auto address = net::ip::make_address(impl_->shared.config.address, ec);
  if (ec) {
    throw Error(ErrorCode::kInvalidArgument, "invalid listen address", {.field = "listen", .got = impl_->shared.config.address});
  }
  const tcp::endpoint endpoint{address, impl_->shared.config.port};
  auto& acc = impl_->acceptor;
  acc.open(endpoint.protocol(), ec);
  if (!ec) acc.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acc.bind(endpoint, ec);
  if (!ec) acc.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw Error(ErrorCode::kIo, "cannot listen on " + impl_->shared.config.address + ":" +
                                    std::to_string(impl_->shared.config.port) + ": " + ec.message() +
                                    " (is another ogns running? choose another --port)");
  }
  return acc.local_endpoint().port();
}

void HttpServer::run(bool handle_signals) {
  if (!impl_->acceptor.is_open()) bind();
  if (handle_signals) {
    impl_->signals.add(SIGINT);
    impl_->signals.add(SIGTERM);
    impl_->signals.async_wait([this](beast::error_code ec, int sig) {
      if (!ec) {
        spdlog::info("received signal {}", sig);
        impl_->beginStop();
      }
    });
  }
  impl_->accept();
  const int n = std::max(1, impl_->shared.config.threads);
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(n - 1));
  for (int i = 1; i < n; ++i) workers.emplace_back([this] { impl_->ioc.run(); });
  impl_->ioc.run();
  for (auto& t : workers) t.join();
  spdlog::info("stopped");
}

bool HttpServer::tls() const { return impl_->shared.tls != nullptr; }

void HttpServer::stop() {
  net::post(impl_->ioc, [this] { impl_->beginStop(); });
}

}  // namespace ogns::server
