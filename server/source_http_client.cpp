#include "server/source_http_client.h"

#include <curl/curl.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string_view>

#include "core/error.h"

namespace ogns::server {

namespace {

void globalInit() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

struct Sink {
  std::FILE* file = nullptr;
  std::uint64_t bytes = 0, max_bytes = 0;
  bool too_large = false;
  std::optional<std::string> etag, last_modified;
};

std::size_t onBody(char* data, std::size_t size, std::size_t n, void* user) {
  auto* s = static_cast<Sink*>(user);
  const std::size_t len = size * n;
  if (s->bytes + len > s->max_bytes) {
    s->too_large = true;
    return 0;  // aborts the transfer (CURLE_WRITE_ERROR)
  }
  if (std::fwrite(data, 1, len, s->file) != len) return 0;
  s->bytes += len;
  return len;
}

std::string trim(std::string_view v) {
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == '\r' || v.back() == '\n' || v.back() == ' ')) v.remove_suffix(1);
  return std::string(v);
}

bool headerIs(std::string_view line, std::string_view name) {
  if (line.size() <= name.size() || line[name.size()] != ':') return false;
  for (std::size_t i = 0; i < name.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(line[i])) != name[i]) return false;
  return true;
}

std::size_t onHeader(char* data, std::size_t size, std::size_t n, void* user) {
  auto* s = static_cast<Sink*>(user);
  const std::string_view line(data, size * n);
  if (line.rfind("HTTP/", 0) == 0) {  // a new response (after a redirect or 100): forget the last one's
    s->etag.reset();
    s->last_modified.reset();
  } else if (headerIs(line, "etag")) {
    s->etag = trim(line.substr(5));
  } else if (headerIs(line, "last-modified")) {
    s->last_modified = trim(line.substr(14));
  }
  return size * n;
}

struct CurlDeleter {
  void operator()(CURL* c) const { curl_easy_cleanup(c); }
};
struct SlistDeleter {
  void operator()(curl_slist* l) const { curl_slist_free_all(l); }
};
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

HttpGetResult httpGet(const HttpGetRequest& req) {
  globalInit();
  HttpGetResult out;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(req.dest_path.c_str(), "wb"));
  if (!file) throw Error(ErrorCode::kIo, std::string("cannot write the download: ") + std::strerror(errno), {.file = req.dest_path});
  std::unique_ptr<CURL, CurlDeleter> curl(curl_easy_init());
  if (!curl) throw Error(ErrorCode::kInternal, "curl_easy_init failed");
  CURL* c = curl.get();
  Sink sink;
  sink.file = file.get();
  sink.max_bytes = req.max_bytes;
  char errbuf[CURL_ERROR_SIZE] = {0};
  std::unique_ptr<curl_slist, SlistDeleter> headers;
  auto add = [&](const std::string& h) { headers.reset(curl_slist_append(headers.release(), h.c_str())); };
  if (req.if_none_match) add("If-None-Match: " + *req.if_none_match);
  if (req.if_modified_since) add("If-Modified-Since: " + *req.if_modified_since);
  add("Accept: */*");

  curl_easy_setopt(c, CURLOPT_URL, req.url.c_str());
  curl_easy_setopt(c, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(c, CURLOPT_REDIR_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(c, CURLOPT_FOLLOWLOCATION, 1L);
  curl_easy_setopt(c, CURLOPT_MAXREDIRS, 5L);
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);  // worker threads: no SIGALRM for DNS timeouts
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, static_cast<long>(req.timeout_s * 1000.0));
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(req.connect_timeout_s * 1000.0));
  curl_easy_setopt(c, CURLOPT_MAXFILESIZE_LARGE, static_cast<curl_off_t>(req.max_bytes));
  curl_easy_setopt(c, CURLOPT_USERAGENT, "ogns (ground-segment orbit determination; automatic ingest)");
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers.get());
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, &onBody);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &sink);
  curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, &onHeader);
  curl_easy_setopt(c, CURLOPT_HEADERDATA, &sink);
  curl_easy_setopt(c, CURLOPT_ERRORBUFFER, errbuf);
  curl_easy_setopt(c, CURLOPT_COOKIEFILE, "");  // in-memory cookies: login redirects (Earthdata) set one
  if (req.ca_file) curl_easy_setopt(c, CURLOPT_CAINFO, req.ca_file->c_str());
  if (req.username) {
    curl_easy_setopt(c, CURLOPT_HTTPAUTH, CURLAUTH_BASIC);
    curl_easy_setopt(c, CURLOPT_USERNAME, req.username->c_str());
    curl_easy_setopt(c, CURLOPT_PASSWORD, req.password ? req.password->c_str() : "");
  } else if (req.bearer_token) {
    curl_easy_setopt(c, CURLOPT_HTTPAUTH, CURLAUTH_BEARER);
    curl_easy_setopt(c, CURLOPT_XOAUTH2_BEARER, req.bearer_token->c_str());
  }
  if (req.auth_to_redirects) curl_easy_setopt(c, CURLOPT_UNRESTRICTED_AUTH, 1L);

  const CURLcode rc = curl_easy_perform(c);
  long status = 0;
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &status);
  out.status = static_cast<int>(status);
  out.responded = status != 0;
  out.bytes = sink.bytes;
  out.etag = sink.etag;
  out.last_modified = sink.last_modified;
  if (std::fflush(file.get()) != 0) throw Error(ErrorCode::kIo, std::string("cannot write the download: ") + std::strerror(errno), {.file = req.dest_path});
  if (rc != CURLE_OK) {
    out.timed_out = rc == CURLE_OPERATION_TIMEDOUT;
    out.too_large = sink.too_large || rc == CURLE_FILESIZE_EXCEEDED;
    if (out.too_large) {
      out.error = "the body is larger than the source's limit (" + std::to_string(req.max_bytes) + " bytes; raise max_mb)";
    } else {
      out.error = std::string(curl_easy_strerror(rc)) + (errbuf[0] ? std::string(": ") + errbuf : std::string());
    }
  }
  return out;
}

}  // namespace ogns::server
