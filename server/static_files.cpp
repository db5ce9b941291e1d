#include "server/static_files.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "api/error_mapping.h"
#include "core/error.h"

namespace ogns::server {

namespace fs = std::filesystem;

namespace {

// FNV-1a, 64 bit (Fowler/Noll/Vo): a content hash for the ETag, not a
// security measure.
std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "a/b.js" from "/a/b.js"; empty when the path has an empty, "." or ".."
// segment, a backslash or a NUL (refused, never looked up).
std::string relativeKey(const std::string& path) {
  if (path.empty() || path[0] != '/') return {};
  if (path == "/") return "index.html";
  std::string key = path.substr(1);
  if (key.find('\\') != std::string::npos || key.find('\0') != std::string::npos) return {};
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t slash = key.find('/', start);
    const std::string seg = key.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (seg.empty() || seg == "." || seg == "..") return {};
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return key;
}

}  // namespace

std::string StaticFiles::contentType(const std::string& name) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".map", "application/json"},
  };
  for (const auto& [ext, type] : kTypes) {
    if (endsWith(name, ext)) return type;
  }
  return "application/octet-stream";
}

bool StaticFiles::isStaticPath(const std::string& path) {
  if (path == "/v1" || path.rfind("/v1/", 0) == 0) return false;
  if (path == "/metrics") return false;
  return true;
}

fs::path StaticFiles::find(const std::vector<fs::path>& candidates) {
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (!c.empty() && fs::is_regular_file(c / "index.html", ec)) return c;
  }
  return {};
}

StaticFiles StaticFiles::load(const fs::path& dir) {
  StaticFiles out;
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(dir, ec);
  if (ec || !fs::is_directory(root, ec)) {
    throw Error(ErrorCode::kIo, "the dashboard's asset directory does not exist (set web_dir or OGNS_WEB_DIR)",
                {.file = dir.string()});
  }
  out.dir_ = root;
  const std::string root_text = root.string() + "/";
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::follow_directory_symlink, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const fs::path real = fs::weakly_canonical(it->path());
    if (real.string().rfind(root_text, 0) != 0) continue;  // a link leaving the directory
    const std::string key = fs::relative(it->path(), root).generic_string();
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in) throw Error(ErrorCode::kIo, "cannot read a dashboard file", {.file = it->path().string()});
    File f;
    f.body = ss.str();
    f.content_type = contentType(key);
    char tag[24];
    std::snprintf(tag, sizeof tag, "\"%016llx\"", static_cast<unsigned long long>(fnv1a64(f.body)));
    f.etag = tag;
    out.files_.emplace(key, std::move(f));
  }
  if (ec)
    throw Error(ErrorCode::kIo, "cannot list the dashboard's asset directory: " + ec.message(), {.file = dir.string()});
  return out;
}

std::size_t StaticFiles::bytes() const {
  std::size_t n = 0;
  for (const auto& [k, f] : files_) n += f.body.size();
  return n;
}

api::Response StaticFiles::respond(const std::string& path, const std::string* if_none_match) const {
  const std::string key = relativeKey(path);
  const auto it = key.empty() ? files_.end() : files_.find(key);
  if (it == files_.end()) {
    return api::errorResponse(404, "not_found", "no such page or file: the dashboard is at /, the API under /v1/");
  }
  const File& f = it->second;
  api::Response r;
  r.headers.emplace_back("ETag", f.etag);
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  if (endsWith(key, ".html")) {
    // Own origin only: scripts, styles, data and API calls come from this
    // daemon; inline style attributes are what the SVG/uPlot code sets.
    r.headers.emplace_back("Content-Security-Policy",
                           "default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; "
                           "frame-ancestors 'none'; base-uri 'none'; form-action 'self'");
    r.headers.emplace_back("Referrer-Policy", "no-referrer");
  }
  r.content_type = f.content_type;
  if (if_none_match && *if_none_match == f.etag) {
    r.status = 304;
    return r;
  }
  r.body = f.body;
  return r;
}

}  // namespace ogns::server
