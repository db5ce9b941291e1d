#pragma once
// The API service: the router with every v1 route, authentication and roles,
// the audit log of mutating calls, and the context handlers share. Built
// once by server/; Service::handle is a pure Request -> Response function
// (safe to call from several threads).

#include <chrono>
#include <memory>
#include <string>

#include "api/database_handle.h"
#include "api/metrics.h"
#include "api/response_cache.h"
#include "api/router.h"
#include "api/source_config.h"
#include "storage/database.h"

namespace ogns::api {

struct ServiceConfig {
  std::string database_path = "var/ogns.db";
  // Read-only connections for GET handlers (api/database_handle.h); 0 = none
  // (GETs share the writer connection). Opened on the file of the Database
  // given to Service; none for ":memory:". `ogns serve` passes its
  // read_connections setting (one per hardware thread by default,
  // server/server_config.h).
  int read_connections = 2;
};

struct ServiceContext {
  ServiceConfig config;
  std::unique_ptr<DatabaseHandle> db;
  std::chrono::system_clock::time_point started_at;
  Metrics metrics;
  ResponseCache cache;  // cacheable GETs (flybys, schedules)
  std::vector<SourceConfig> sources{};  // scheduled sources (GET /v1/sources), set by the server at start
};

class Service {
 public:
  Service(ServiceConfig config, storage::Database db, std::chrono::system_clock::time_point started_at);

  // Authenticates (bearer token), checks the route's role, dispatches, maps
  // errors to JSON, and audits mutating calls.
  Response handle(Request req) const;
  const Router& router() const { return router_; }
  ServiceContext& context() const { return *ctx_; }
  // Called by the server after each request with the latency it measured.
  void recordRequest(const std::string& method, const std::string& path, int status, double seconds) const;

 private:
  std::unique_ptr<ServiceContext> ctx_;
  Router router_;
};

// Route groups (one file each).
void addSystemRoutes(Router& r, ServiceContext& ctx);
void addSatelliteRoutes(Router& r, ServiceContext& ctx);
void addTargetRoutes(Router& r, ServiceContext& ctx);
void addGroundStationRoutes(Router& r, ServiceContext& ctx);  // issue 16
void addJobRoutes(Router& r, ServiceContext& ctx);
void addTokenRoutes(Router& r, ServiceContext& ctx);
void addFileRoutes(Router& r, ServiceContext& ctx);
void addOdRunRoutes(Router& r, ServiceContext& ctx);     // also /v1/satellites/{id}/state and /tles
void addFlybyRoutes(Router& r, ServiceContext& ctx);
void addScheduleRoutes(Router& r, ServiceContext& ctx);
void addAttitudeRunRoutes(Router& r, ServiceContext& ctx);   // /v1/attitude-runs
void addReprocessingRoutes(Router& r, ServiceContext& ctx);  // /v1/reprocessing
void addDashboardRoutes(Router& r, ServiceContext& ctx);     // /v1/whoami, satellite track, OD run errors (web/)
void addSourceRoutes(Router& r, ServiceContext& ctx);        // /v1/sources (automatic ingest)
void addAdcsRoutes(Router& r, ServiceContext& ctx);          // /v1/adcs-sim-runs, /v1/rwa-fits

}  // namespace ogns::api
