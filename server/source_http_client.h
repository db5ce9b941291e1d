#pragma once
// One HTTP(S) GET into a file, through libcurl (Debian libcurl4-openssl-dev:
// TLS with the system CA store, redirects, timeouts, HTTP/1.1 and 2 — the
// protocol code is libcurl's, not ours). Used by server/source_runner.h;
// retries and back-off are the caller's.
//
// Limits: `timeout_s` for the whole transfer, `connect_timeout_s` for TCP +
// TLS, `max_bytes` for the body (the transfer is aborted past it), http and
// https only (also after redirects, at most 5). The body is stored as
// received: no Accept-Encoding, so a .gz file arrives as the archive's bytes.
// Credentials (basic or bearer) go in headers, are sent to the URL's host
// only (unless `auth_to_redirects`), and never appear in errors or logs.

#include <cstdint>
#include <optional>
#include <string>

namespace ogns::server {

struct HttpGetRequest {
  std::string url;
  std::string dest_path;                         // the body is written here (truncated first)
  double timeout_s = 120.0;                      // whole transfer [s]
  double connect_timeout_s = 15.0;               // TCP + TLS handshake [s]
  std::uint64_t max_bytes = 256ull << 20;        // largest body accepted [B]
  std::optional<std::string> if_none_match;      // ETag of the copy held
  std::optional<std::string> if_modified_since;  // Last-Modified of the copy held (HTTP date)
  std::optional<std::string> username, password; // HTTP basic
  std::optional<std::string> bearer_token;       // Authorization: Bearer
  bool auth_to_redirects = false;                // send the credentials to redirect targets too (NASA Earthdata)
  std::optional<std::string> ca_file;            // extra CA bundle (PEM)
};

struct HttpGetResult {
  bool responded = false;  // an HTTP status line came back (even 500)
  int status = 0;          // final HTTP status (after redirects)
  std::uint64_t bytes = 0; // body bytes written [B]
  std::optional<std::string> etag, last_modified;
  std::string error;       // transport failure (timeout, refused, TLS, too large); empty when none
  bool timed_out = false;
  bool too_large = false;
};

// Never throws for network trouble (see `error`); Error(kIo) when the
// destination file cannot be written.
HttpGetResult httpGet(const HttpGetRequest& req);

}  // namespace ogns::server
