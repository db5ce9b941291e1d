#pragma once
// The demo scenario `make run` loads (`ogns serve --demo`): on an empty
// database, a simulated CubeSat day that needs no data from outside the
// repository, so that a newcomer sees a satellite, its flybys over real
// cities and a GPS duty-cycle schedule through the API within a minute.
//
// Steps (each through the same code the API and CLI use):
//   1. `ogns simulate` (server/simulate_files.h): the default 2U CubeSat in
//      a 500 km Sun-synchronous orbit, the GPS reference constellation, a
//      zenith receiver, 24 h at 10 s, seed 1 -> truth SP3, RINEX 3 nav/obs;
//   2. the satellite "OGNS-SIM 2U" (NORAD 99999) and eight target cities;
//   3. the three files ingested (api/ingest_pipeline.h);
//   4. a reprocessing job (api/reprocess_service.h): a smoothed RDEKF run over
//      the simulated span and a TLE fitted to it, ingested;
//   5. a draft duty-cycle schedule for the 24 h from 1 h after the span
//      (api/planning_service.h, SGP4 from the fitted TLE);
//   6. an operator token "demo", written to <dir>/token (mode 0600).
// Nothing happens when the database already holds a satellite.

#include <cstdint>
#include <filesystem>
#include <string>

#include "api/service.h"

namespace ogns::server {

struct DemoSummary {
  bool loaded = false;
  std::string reason;  // why not loaded
  std::int64_t satellite_id = 0;
  std::int64_t od_run_id = 0;
  std::int64_t schedule_id = 0;
  int targets = 0;
  int flybys = 0;   // in the schedule
  int windows = 0;  // receiver on windows
  double duty_pct = 0.0;
  std::string plan_start, plan_stop;  // the schedule's horizon
  double od_rmse_m = 0.0;  // RDEKF vs the simulated truth
  std::string start, stop;  // the simulated span, ISO 8601 UTC
  std::string od_start, od_stop;  // a window inside the OD run (for the printed flyby query)
  std::string token;        // the demo operator token (also in <dir>/token)
  std::filesystem::path token_file;
  double seconds = 0.0;  // wall time of the load
};

// Loads the demo into the service's database (see above). `dir` receives
// the simulated files and the token file. Progress lines go to the log.
DemoSummary loadDemoScenario(api::ServiceContext& ctx, const std::filesystem::path& dir);

// What to print after the load: the token and curl commands to try.
std::string demoInstructions(const DemoSummary& d, const std::string& base_url);

}  // namespace ogns::server
