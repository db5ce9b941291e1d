#pragma once
// multipart/form-data (RFC 7578) uploads for POST /v1/files: the file part
// of a spooled request body is copied, streaming, to its own file so the
// ingest pipeline reads the file's bytes exactly (and hashes exactly those).
// Memory is one 1 MiB buffer whatever the upload size. Small text fields
// (e.g. satellite=GRACE-A from `curl -F satellite=GRACE-A -F file=@x.07o`)
// are returned; at most 4 KiB each.

#include <map>
#include <optional>
#include <string>

namespace ogns::api {

// The boundary of a "multipart/form-data; boundary=..." content type, or
// nullopt for any other content type.
std::optional<std::string> multipartBoundary(const std::string& content_type);

struct MultipartUpload {
  std::string filename;                       // the file part's filename parameter (a label only)
  std::map<std::string, std::string> fields;  // the text parts by name
};

// Copies the one file part (the part named "file", or else the part with a
// filename) of the body in `body_path` to `out_path`. Throws
// Error(kInvalidArgument) naming the problem for a malformed body, no file
// part, or more than one file part.
MultipartUpload extractMultipartFile(const std::string& body_path, const std::string& boundary,
                                     const std::string& out_path);

}  // namespace ogns::api
