#pragma once
// ADCS simulation and reaction-wheel identification (issue 15) shared by the
// CLI (`ogns adcs-sim`, `ogns rwa-fit`) and the API jobs "adcs_sim" (POST
// /v1/adcs-sim-runs) and "rwa_fit" (POST /v1/rwa-fits), whose result (the
// same summary JSON as the CLI's) is stored with the job (GET /v1/jobs/{id}).
//
// The scenario JSON schema lives here (nlohmann-json is api/'s): every
// missing, unknown or out-of-range field is Error(kInvalidArgument) naming the
// field (its JSON path) and its expected range (a 400 through the API).

#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "api/job_runner.h"
#include "core/adcs/adcs_simulator.h"
#include "core/adcs/reaction_wheel.h"
#include "ingest/rwa_step_csv.h"

namespace ogns::api {

// A parsed scenario: the core scenario plus what the run around it needs.
struct AdcsSimPlan {
  adcs::AdcsScenario sc;
  double orbits = 0.0;                                       // duration [orbits]
  double env_step_s = 5.0;                                   // environment table step [s]
  double inclination_rad = -1.0;                             // orbit inclination [rad]
  Eigen::Vector3d rotvec0 = Eigen::Vector3d::Zero();         // initial attitude from LVLH, rotation vector [rad]
  // estimator "mekf" with mekf.start "true_attitude": q0 of the filter = the
  // true initial attitude (set by runAdcsSimulation once q0_BN is known).
  bool mekf_start_true = false;
};

// `file` names the scenario in errors (a path, or "request body").
AdcsSimPlan parseAdcsScenario(const nlohmann::json& root, const std::string& file);

struct AdcsSimRun {
  adcs::AdcsResult result;
  double orbital_period_s = 0.0;
  double start_gps_s = 0.0;  // time of the first sample [GPS s since 1980-01-06]
};

// Seed 001's ISS orbit (Table 7.1) with the IGRF-14 table at `igrf_path`;
// sets plan.sc.q0_BN from the initial LVLH attitude.
AdcsSimRun runAdcsSimulation(AdcsSimPlan& plan, const std::string& igrf_path);
// The summary JSON (the CLI's): pointing percentages, power, detumbling times.
nlohmann::ordered_json adcsSimSummary(const AdcsSimPlan& plan, const AdcsSimRun& run, const std::string& scenario_name);
// The time series CSV, every `every`-th control period.
void writeAdcsSimCsv(std::ostream& out, const adcs::AdcsResult& r, int every);

// Reaction-wheel identification options (seed 000 Sec. 5.2; CLI flags).
struct RwaFitOptions {
  double inertia_kgm2 = 8.238e-6;  // J, fixed unless fit_inertia (seed 000 Table 7)
  bool fit_inertia = false;
  bool viscous_only = false;       // Eq. 5.5 (c = 0)
  double w_delta_radps = 8.0;      // w_delta of Eq. 5.14 [rad/s]
  double k0 = 5.88e-3, b0 = 5.16e-6, c0 = 1.0e-3;  // initial K_tau [N m/A], b [N m s], c [N m]
  bool each = false;               // fit every record alone too, and the friction trend
};

struct RwaFitReport {
  nlohmann::ordered_json json;  // the CLI's --json report
  std::string text;             // the CLI's text report
  bool converged = false;
};

RwaFitReport rwaFit(const std::vector<ingest::RwaStepRecord>& records, const RwaFitOptions& options);

// The adcs_sim job's time series is stored as a product file (input_files +
// file_archive_chunks, gzip, format kAdcsSimSeriesFormat, received_by
// "adcs_sim job"): identical series share one row (SHA-256). The job result's
// "timeseries" object names it: {file_id, rows, every_control_periods,
// step_s, format, columns, link}. GET /v1/adcs-sim-runs/{job id}/timeseries
// serves it (routes_adcs.cpp). At most kAdcsSimSeriesMaxRows rows are stored
// (every k-th control period otherwise).
inline constexpr const char* kAdcsSimSeriesFormat = "adcs_sim_series_csv";
inline constexpr std::size_t kAdcsSimSeriesMaxRows = 100000;
// The CSV's column names, in order (writeAdcsSimCsv).
std::vector<std::string> adcsSimCsvColumns();

// Job executors (server/builtin_jobs.cpp). adcs_sim params: {"scenario": {...}}.
// rwa_fit params: {"records": [{"name", "csv", "file_id"?, "sha256"}], "options": {...}}.
nlohmann::json executeAdcsSimJob(const nlohmann::json& params, JobContext& ctx);
nlohmann::json executeRwaFitJob(const nlohmann::json& params, JobContext& ctx);
// The IGRF-14 table for jobs: $OGNS_IGRF_COEFFS, else $OGNS_SHARED_DATA/igrf/igrf14coeffs.txt,
// else ../shared/data/igrf/igrf14coeffs.txt.
std::string adcsIgrfPath();

}  // namespace ogns::api
