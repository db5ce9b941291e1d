#pragma once
// Orbit determination runs through the service: POST /v1/od-runs queues a
// job of kind "od_run" (server/builtin_jobs.cpp) whose executor calls
// runOdRun; `ogns reprocess` calls runOdRun directly.
//
// A run reads its inputs from the database for its window — the satellite's
// observation epochs, the GPS broadcast records (or precise orbits/clocks)
// covering the window, the latest element set before the window (SGP4, and
// the RDEKF's initial condition when asked for) and the satellite's truth
// orbit (metrics only) — runs core's SPS (core/gnss/sps.h), RDEKF
// (core/orbit/rdekf_run.h) or SGP4 (core/flyby/sgp4_ephemeris.h), and
// stores the run (storage/od_run_store.h): method, the full configuration
// (every option with its default filled in), the exact input files read
// (provenance: the files whose records the run loaded, by role), software
// version, status, metrics and the ITRF states.
//
// Methods and their configuration members (all optional):
//   sps:   mode thesis|best (best), observable auto|c1|p1|p2|if-p1p2|if-c1p2
//          (auto), ephemeris broadcast|precise (broadcast), raim (true),
//          elevation_mask_deg, fit_margin_s (60)
//   rdekf: force_model tb|tbj2|zonal|NxM (tbj2), preset recommended|thesis (recommended),
//          observable auto|c1|p1|if-p1p2|if-c1p2|graphic (auto), antenna_up_m, carrier_smoothing_s,
//          sigma_pseudorange_m: unset = the recommended measurement set-up for the stored
//          observations and the satellite (core/orbit/rdekf_recommended.h: if-p1p2 when P1
//          and P2 are stored, else c1; GRACE A/B antenna 0.45 m; smoothing 300 s when the
//          carrier phases are stored; 1.5 m for c1/p1, 2.0 m for the combinations), or with
//          preset thesis raw c1 without antenna offset or smoothing,
//          noise psd|thesis (psd), initial_condition sps|sgp4 (sps),
//          ephemeris broadcast|precise (broadcast), output_step_s (10),
//          measurement_interval_s (0 = every epoch), ttff_s (180), smooth (false)
//   sgp4:  step_s (60)
// Metrics vs truth (truth_pos_rmse_m, truth_pos_p95_m, truth_pos_max_m,
// truth_samples; truth_vel_rmse_mps when the truth has velocities) are
// added when a truth orbit of the satellite covers the window; the truth
// file is then an input with role 'truth'.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "api/job_runner.h"
#include "core/time/instant.h"
#include "storage/database.h"
#include "storage/od_run_store.h"

namespace ogns::api {

struct OdRunRequest {
  std::int64_t satellite_id = 0;
  std::string method;  // "sps" | "rdekf" | "sgp4"
  Instant start, stop;
  nlohmann::json configuration = nlohmann::json::object();  // as given (validated)
  std::string created_by = "api";
  std::optional<std::int64_t> job_id;
};

// The longest window one run may cover [s] (7 days).
inline constexpr double kMaxOdWindowS = 7 * 86400.0;

// Validates a POST /v1/od-runs body {satellite, method, window {start, end},
// configuration {...}}: satellite by id, name or NORAD id; start < end,
// at most 7 days; the configuration's members for the method. Throws
// Error(kInvalidArgument) naming the member (400), kNotFound for an unknown
// satellite, kUnprocessable when the window holds no observations of the
// satellite (sps, rdekf) or no element set precedes it (sgp4) — 422 at once,
// before any job is queued.
OdRunRequest parseOdRunRequest(storage::Database& db, const nlohmann::json& body, const std::string& created_by);

// The job parameters of a request and back (satellite by id).
nlohmann::json odRunJobParams(const OdRunRequest& r);
OdRunRequest odRunRequestFromJobParams(const nlohmann::json& params);

struct OdRunResult {
  std::int64_t run_id = 0;
  storage::RunStatus status = storage::RunStatus::kRunning;
  std::int64_t states = 0;
  std::vector<storage::RunInput> inputs;
  std::vector<std::pair<std::string, double>> metrics;
  std::string message;
};

// Runs one OD run to its end and stores it. Progress goes to ctx (which
// throws Error(kCancelled) on a cancel request: the run is then stored as
// cancelled and the error rethrown). Input or algorithm failures store the
// run as failed with the message and rethrow. `db` must not be the
// connection the JobContext reports progress through when both are
// guarded by one lock (the job executor opens its own connection).
OdRunResult runOdRun(storage::Database& db, const OdRunRequest& request, JobContext& ctx);

// The "od_run" job executor: opens its own connection to the service's
// database file and calls runOdRun. Returns {"run_id", "status", "states",
// "inputs", "metrics"}.
nlohmann::json executeOdRunJob(const nlohmann::json& params, JobContext& ctx);

nlohmann::json toJson(const OdRunResult& r);
nlohmann::json toJson(const storage::OdRunRecord& r);
nlohmann::json toJson(const storage::OdState& s);

// Accuracy class of a method's states, for GET /v1/satellites/{id}/state.
const char* accuracyClass(const std::string& method);

}  // namespace ogns::api
