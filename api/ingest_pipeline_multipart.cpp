#include "api/ingest_pipeline_multipart.h"

#include <cerrno>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/error.h"

namespace ogns::api {

namespace {

[[noreturn]] void bad(const std::string& msg) {
  throw Error(ErrorCode::kInvalidArgument, "malformed multipart/form-data upload: " + msg +
                                               " (send the file as the raw body, or as one form part: "
                                               "curl -F file=@FILE)", {.field = "body"});
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A parameter of a header value: name="value" or name=value.
std::optional<std::string> parameter(const std::string& header, const std::string& name) {
  const std::string h = lower(header);
  std::size_t at = 0;
  while ((at = h.find(name + "=", at)) != std::string::npos) {
    if (at > 0 && h[at - 1] != ' ' && h[at - 1] != ';' && h[at - 1] != '\t') {
      at += name.size();
      continue;
    }
    std::size_t v = at + name.size() + 1;
    if (v < header.size() && header[v] == '"') {
      const std::size_t end = header.find('"', v + 1);
      if (end == std::string::npos) return std::nullopt;
      return header.substr(v + 1, end - v - 1);
    }
    std::size_t end = header.find(';', v);
    std::string out = header.substr(v, end == std::string::npos ? std::string::npos : end - v);
    while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
    return out;
  }
  return std::nullopt;
}

class Input {
 public:
  explicit Input(const std::string& path) : f_(std::fopen(path.c_str(), "rb"), &std::fclose) {
    if (!f_) throw Error(ErrorCode::kIo, std::string("cannot read the spooled upload: ") + std::strerror(errno));
  }
  // Makes at least n bytes available unless at end of input; returns the bytes available.
  std::size_t want(std::size_t n) {
    if (pos_ > 0 && buf_.size() - pos_ < n) {
      buf_.erase(0, pos_);
      pos_ = 0;
    }
    while (buf_.size() - pos_ < n && !eof_) {
      const std::size_t old = buf_.size();
      buf_.resize(old + (1 << 20));
      const std::size_t got = std::fread(buf_.data() + old, 1, 1 << 20, f_.get());
      buf_.resize(old + got);
      if (got == 0) eof_ = true;
    }
    return buf_.size() - pos_;
  }
  const char* data() const { return buf_.data() + pos_; }
  void skip(std::size_t n) { pos_ += n; }
  bool startsWith(const std::string& s) { return want(s.size()) >= s.size() && std::memcmp(data(), s.data(), s.size()) == 0; }

 private:
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  std::string buf_;
  std::size_t pos_ = 0;
  bool eof_ = false;
};

}  // namespace

std::optional<std::string> multipartBoundary(const std::string& content_type) {
  if (lower(content_type).rfind("multipart/form-data", 0) != 0) return std::nullopt;
  auto b = parameter(content_type, "boundary");
  if (!b || b->empty() || b->size() > 70) bad("the Content-Type has no valid boundary parameter");
  return b;
}

MultipartUpload extractMultipartFile(const std::string& body_path, const std::string& boundary,
                                     const std::string& out_path) {
  Input in(body_path);
  const std::string first = "--" + boundary;
  const std::string delim = "\r\n--" + boundary;
  // Skip a preamble up to the first boundary line.
  for (;;) {
    if (in.startsWith(first)) break;
    if (in.want(1) == 0) bad("no boundary line '" + first + "' in the body");
    in.skip(1);
  }
  in.skip(first.size());
  MultipartUpload up;
  bool have_file = false;
  for (;;) {
    if (in.startsWith("--")) break;  // closing boundary
    if (!in.startsWith("\r\n")) bad("a boundary line is not followed by CRLF");
    in.skip(2);
    // Part headers, up to an empty line (16 KiB at most).
    const std::size_t avail = in.want(16 * 1024);
    const std::string_view head(in.data(), avail);
    const std::size_t end = head.find("\r\n\r\n");
    if (end == std::string::npos) bad("part headers do not end with an empty line within 16 KiB");
    std::string disposition;
    std::size_t line_at = 0;
    while (line_at < end) {
      std::size_t eol = head.find("\r\n", line_at);
      if (eol == std::string::npos || eol > end) eol = end;
      const std::string line(head.substr(line_at, eol - line_at));
      if (lower(line).rfind("content-disposition:", 0) == 0) disposition = line.substr(20);
      line_at = eol + 2;
    }
    in.skip(end + 4);
    const auto name = parameter(disposition, "name");
    const auto filename = parameter(disposition, "filename");
    const bool is_file = filename.has_value() || (name && *name == "file");
    if (is_file && have_file) bad("more than one file part (one file per upload)");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(nullptr, &std::fclose);
    if (is_file) {
      out.reset(std::fopen(out_path.c_str(), "wb"));
      if (!out) throw Error(ErrorCode::kIo, std::string("cannot write the upload: ") + std::strerror(errno));
      have_file = true;
      up.filename = filename.value_or("");
    }
    std::string field;
    // Content up to the next delimiter, streamed; the last delim.size()-1
    // bytes stay buffered in case a delimiter straddles two reads.
    for (;;) {
      const std::size_t n = in.want(delim.size() + (1 << 16));
      if (n < delim.size()) bad("the body ends inside a part (no closing boundary)");
      const std::string_view view(in.data(), n);
      const std::size_t hit = view.find(delim);
      const std::size_t take = hit == std::string_view::npos ? n - (delim.size() - 1) : hit;
      if (out) {
        if (std::fwrite(in.data(), 1, take, out.get()) != take) {
          throw Error(ErrorCode::kIo, std::string("cannot write the upload: ") + std::strerror(errno));
        }
      } else {
        if (field.size() + take > 4096) bad("form field '" + name.value_or("") + "' is longer than 4 KiB");
        field.append(in.data(), take);
      }
      in.skip(take);
      if (hit != std::string_view::npos) {
        in.skip(delim.size());
        break;
      }
    }
    if (out && std::fclose(out.release()) != 0) {
      throw Error(ErrorCode::kIo, std::string("cannot write the upload: ") + std::strerror(errno));
    }
    if (!is_file && name) up.fields[*name] = field;
  }
  if (!have_file) bad("no file part (name the part 'file' or give it a filename)");
  return up;
}

}  // namespace ogns::api
