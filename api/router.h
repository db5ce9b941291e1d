#pragma once
// Method + path-pattern routing for the v1 API. Patterns use {name} for one
// path segment: "/v1/files/{id}". Unknown paths answer 404 and known paths
// with the wrong method 405, both with the JSON error body. Each route also
// carries the metadata the OpenAPI document and the server's limits need.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "api/http.h"

namespace ogns::api {

using PathParams = std::map<std::string, std::string>;
using Handler = std::function<Response(const Request&, const PathParams&)>;

struct QueryParam {
  std::string name;
  std::string description{};
  std::string type = "string";  // OpenAPI schema type
  bool required = false;
};

struct RouteInfo {
  std::string method;
  std::string pattern;
  std::string summary;
  std::optional<storage::Role> min_role = storage::Role::kViewer;  // nullopt = public (health only)
  bool mutating = false;             // written to the audit log
  std::size_t body_limit = 1 << 20;  // bytes; JSON bodies 1 MiB by default
  bool file_body = false;            // the server spools the body to a file (Request::body_file): uploads
  bool blocking = false;             // long handler (ingest, computation): the server runs it off the I/O
                                     // threads so other requests keep their latency (file_body implies it)
  bool cacheable = false;            // GET whose answer depends only on the database (api/response_cache.h)
  std::string tag{};                 // OpenAPI grouping
  std::vector<QueryParam> query{};
  nlohmann::json request_schema{};   // JSON schema of the body (null = no body)
  nlohmann::json response_schema{};  // JSON schema of a 2xx body (null = generic object)
  int success_status = 200;
  std::string response_content_type = "application/json";
};

class Router {
 public:
  void add(RouteInfo info, Handler handler);
  // Finds the route; on no match returns the 404/405 error response.
  Response dispatch(const Request& req) const;
  // The route and its path parameters, or nullptr (with *path_known telling
  // whether another method exists on the path, for 405).
  struct Match {
    const RouteInfo* info = nullptr;
    const Handler* handler = nullptr;
    PathParams params;
    bool path_known = false;
    std::string allowed;
  };
  Match find(const std::string& method, const std::string& path) const;
  // The route a request would take (for per-route body limits), or nullptr.
  const RouteInfo* match(const std::string& method, const std::string& path) const;
  const std::vector<RouteInfo> routes() const;

 private:
  struct Route {
    RouteInfo info;
    std::vector<std::string> segments;
    Handler handler;
  };
  static std::vector<std::string> split(const std::string& path);
  static bool matches(const Route& r, const std::vector<std::string>& segs, PathParams* params);
  std::vector<Route> routes_;
};

}  // namespace ogns::api
