#pragma once
// Nightly batch reprocessing (issue 7): what `ogns reprocess --since
// yesterday` (deploy/ogns-reprocess.timer) and POST /v1/reprocessing/run do.
//
// For a window (by default the previous UTC day) and every satellite with
// observations in it (or the ones named):
//   1. one OD run over the window (runOdRun, api/od_run_service.h) with the
//      reprocessing method — by default the RDEKF with the RTS smoother, the
//      most accurate product ogns makes from a stored day (issue 4);
//   2. a TLE fitted to that run's states (core/orbit/tle_fit.h, SGP4 mean
//      elements with B*), ingested as a file through the normal pipeline
//      (api/ingest_pipeline.h: hashed, archived, provenance kept), so SGP4
//      flyby predictions and schedules start from the freshest orbit. The
//      fit needs the satellite's NORAD id (a TLE carries one); without it
//      the step is skipped and the result says why.
// A satellite whose run fails does not stop the others; each outcome is
// in the result. The result JSON is stored as the job's result, which is
// what GET /v1/reprocessing shows as the last results.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "api/job_runner.h"
#include "core/time/instant.h"
#include "storage/database.h"

namespace ogns::api {

struct ReprocessRequest {
  Instant start, stop;                      // the window [start, stop)
  std::vector<std::int64_t> satellite_ids;  // empty = every satellite with observations in the window
  std::string method = "rdekf";             // sps | rdekf (sgp4 would only re-propagate the TLE)
  nlohmann::json configuration = {{"smooth", true}};  // OD configuration (api/od_run_service.h)
  bool fit_tle = true;
  double tle_sample_step_s = 60.0;  // states used by the fit, one per this step
  std::string created_by = "reprocess";
};

// The defaults, as GET /v1/reprocessing shows them.
nlohmann::json reprocessDefaults();

// The window of "--since": "yesterday" = the previous UTC day of `now`,
// "today" = the current UTC day up to now, or an ISO 8601 UTC time (window
// from it to `now`). Throws Error(kInvalidArgument) otherwise.
void reprocessWindow(const std::string& since, const Instant& now, Instant& start, Instant& stop);

// Job parameters <-> request (satellites by id; times ISO 8601 UTC).
nlohmann::json reprocessJobParams(const ReprocessRequest& r);
ReprocessRequest reprocessRequestFromJobParams(const nlohmann::json& params);

// Runs the reprocessing; progress and cancellation through ctx. Returns
// {"window": {...}, "satellites": [{satellite_id, name, run_id, status,
// metrics, tle: {...} | null, error: "..." | null}], "runs", "failed",
// "missing_inputs": [{input: broadcast_navigation | eop | element_sets,
// detail, satellite_id?}]} — what the window lacked (issue 20).
nlohmann::json runReprocess(storage::Database& db, const ReprocessRequest& request, JobContext& ctx);

// The "reprocess" job executor (its own connection, like executeOdRunJob).
nlohmann::json executeReprocessJob(const nlohmann::json& params, JobContext& ctx);

}  // namespace ogns::api
