#pragma once
// The operator dashboard's static files (web/, issue 17), served by `ogns
// serve` at `/` on the API's own port.
//
// Every regular file under the asset directory is read once at start into
// memory (the dashboard is ~0.3 MB: pages, vendored libraries, the Natural
// Earth coastlines), so a request never touches the file system: a URL can
// only name a file that was loaded, and "..", "." or empty segments, a
// backslash or a NUL answer 404 before any lookup (no directory traversal
// by construction). Responses carry the Content-Type of the extension, a
// strong ETag (FNV-1a 64 of the bytes) with Cache-Control: no-cache, so a
// browser revalidates and gets 304 until the install changes, and
// headers that keep the pages to their own origin (Content-Security-Policy
// default-src 'self': nothing is fetched from outside at run time).
// Paths under /v1/ and /metrics are never static: the API answers them
// (with its JSON 404 for unknown ones).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "api/http.h"

namespace ogns::server {

class StaticFiles {
 public:
  StaticFiles() = default;
  // Reads every regular file under `dir` (recursively; symbolic links are
  // followed only when they stay inside `dir`). Throws Error(kIo) naming
  // the directory when it is missing or a file cannot be read.
  static StaticFiles load(const std::filesystem::path& dir);

  // The first directory of `candidates` that holds index.html, or empty.
  static std::filesystem::path find(const std::vector<std::filesystem::path>& candidates);

  bool empty() const { return files_.empty(); }
  std::size_t size() const { return files_.size(); }
  std::size_t bytes() const;
  const std::filesystem::path& dir() const { return dir_; }

  // Whether a request path belongs to the dashboard rather than the API:
  // not /v1 or below, not /metrics.
  static bool isStaticPath(const std::string& path);
  // GET/HEAD answer for a percent-decoded path ("/" is index.html): 200 with
  // the file, 304 when `if_none_match` holds its ETag, 404 (JSON error) for
  // a name that is not served.
  api::Response respond(const std::string& path, const std::string* if_none_match) const;

  // The Content-Type of a file name by its extension (application/octet-stream when unknown).
  static std::string contentType(const std::string& name);

 private:
  struct File {
    std::string body;
    std::string content_type;
    std::string etag;  // quoted
  };
  std::filesystem::path dir_;
  std::map<std::string, File> files_;  // key: relative path with '/' separators
};

}  // namespace ogns::server
