#pragma once
// Transport-neutral HTTP request/response values. server/ converts Beast
// messages to and from these; handlers in api/ are pure functions
// Request -> Response and can be tested without sockets.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "storage/token_store.h"

namespace ogns::api {

// The authenticated caller (set by Service::handle after checking the bearer
// token; absent on public routes).
struct Principal {
  std::int64_t token_id = 0;
  std::string name;
  storage::Role role = storage::Role::kViewer;
};

struct Request {
  std::string method;                         // "GET", "POST", ...
  std::string path;                           // percent-decoded path, no query
  std::map<std::string, std::string> query;   // decoded query parameters
  std::map<std::string, std::string> headers; // lower-case names
  std::string body;
  // Routes with RouteInfo::file_body: the server streamed the body to this
  // file (in its upload directory) instead of `body`, and deletes it after
  // the response. Empty otherwise.
  std::string body_file;
  // Stamped by the server when the request was read (handlers use it
  // instead of reading a clock themselves).
  std::chrono::system_clock::time_point received_at{};
  std::optional<Principal> principal;

  const std::string* header(const std::string& lower_name) const {
    auto it = headers.find(lower_name);
    return it == headers.end() ? nullptr : &it->second;
  }
  const std::string* param(const std::string& name) const {
    auto it = query.find(name);
    return it == query.end() ? nullptr : &it->second;
  }
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

// Splits "a=1&b=x%20y" into decoded pairs. Returns false on a malformed
// percent escape.
bool parseQueryString(const std::string& text, std::map<std::string, std::string>& out);
// Percent-decodes a path or query component ('+' is a space only in queries).
bool percentDecode(const std::string& in, std::string& out, bool plus_is_space);

}  // namespace ogns::api
