// `ogns adcs-sim SCENARIO.json`: closed-loop magnetorquer ADCS simulation
// (core/adcs/adcs_simulator.h; seed 001 Sec. 6-7) in the seed-001 ISS orbit
// with the IGRF-14 field, from a JSON scenario. Summary JSON on standard
// output (or -o), time series CSV with --out. Every missing, unknown or
// out-of-range field of the scenario is an error naming the field (its JSON
// path) and its expected range; the schema is printed by --help. The schema
// and the run live in api/adcs_jobs.h (shared with POST /v1/adcs-sim-runs).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "api/adcs_jobs.h"
#include "core/error.h"
#include "server/command_registry.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct AdcsSimFlags {
  std::string scenario, out, output, igrf;
  int every = 1;
};

std::string igrfTable(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* d = std::getenv("OGNS_SHARED_DATA")) {
    const std::string p = std::string(d) + "/igrf/igrf14coeffs.txt";
    if (fs::exists(p)) return p;
  }
  const std::string p = "../shared/data/igrf/igrf14coeffs.txt";
  if (fs::exists(p)) return p;
  throw Error(ErrorCode::kInvalidArgument,
              "the IGRF-14 coefficient table was not found: pass --igrf PATH/igrf14coeffs.txt or set OGNS_SHARED_DATA",
              {.field = "--igrf", .expected = "the IAGA igrf14coeffs.txt"});
}

void runAdcsSim(const AdcsSimFlags& o) {
  std::ifstream f(o.scenario);
  if (!f) throw Error(ErrorCode::kIo, "adcs-sim: cannot open the scenario", {.file = o.scenario});
  json root;
  try {
    root = json::parse(f);
  } catch (const json::parse_error& e) {
    throw Error(ErrorCode::kParse, std::string("adcs-sim: the scenario is not JSON: ") + e.what(), {.file = o.scenario});
  }
  api::AdcsSimPlan p = api::parseAdcsScenario(root, o.scenario);
  const api::AdcsSimRun run = api::runAdcsSimulation(p, igrfTable(o.igrf));
  if (!o.out.empty()) {
    std::ofstream c(o.out);
    if (!c) throw Error(ErrorCode::kIo, "adcs-sim: cannot write the time series", {.file = o.out});
    api::writeAdcsSimCsv(c, run.result, o.every);
  }
  const std::string text = api::adcsSimSummary(p, run, o.scenario).dump(2) + "\n";
  if (o.output.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    std::ofstream of(o.output);
    if (!of) throw Error(ErrorCode::kIo, "adcs-sim: cannot write the summary", {.file = o.output});
    of << text;
  }
}

void setupAdcsSim(CLI::App& app) {
  auto o = std::make_shared<AdcsSimFlags>();
  CLI::App* cmd = app.add_subcommand("adcs-sim", "Closed-loop magnetorquer ADCS simulation (detumbling, nadir pointing) from a JSON scenario");
  cmd->footer(
      "Orbit: seed 001's ISS orbit (Table 7.1, epoch 2025-03-04), IGRF-14, Sun, conical shadow. Estimator in the\n"
      "loop: \"truth\" attitude and rate, or \"mekf\" on simulated sensors (said in the summary). Summary JSON on stdout.\n"
      "Scenario (JSON; [..] = range, * = required, others default as shown):\n"
      "  duration_orbits* (0, 30]          control_period_s* (0, 10] s (seed: 2 detumbling, 0.5 pointing)\n"
      "  substeps [1, 100] = 5 (RK4 per period)   environment_step_s (0, 60] = largest multiple of the period <= 5 s\n"
      "  orbit: { inclination_deg [0, 180] = 51.95846 }\n"
      "  spacecraft*: { inertia_kgm2* [Jx, Jy, Jz] (0, 100], residual_dipole_Am2 [x, y, z] [-10, 10] = 0 }\n"
      "  initial: { rate_degps [x, y, z] (body, inertial) = 0, attitude_rotvec_deg [x, y, z] from LVLH = 0 }\n"
      "  actuators: { magnetorquer: { max_dipole_Am2 = 0.131, voltage_V = 3.3, resistance_ohm = 42,\n"
      "               min_duty = 0.0001, max_duty = 0.8 } }          (seed 001 Table 4.5, Eq. 4.21)\n"
      "  controller*: { mode* \"detumble\" | \"pointing\" | \"detumble_then_pointing\",\n"
      "     detumble_law \"bdot\" | \"bangbang\" | \"gyro\" = bdot, bdot_gain = 0.00025, bangbang_duty = 0.1,\n"
      "     gyro_gain = 3500 (Sec. 7.2), detumbled_rate_degps = 5, switch_rate_degps = 1,\n"
      "     pointing_law \"nadir\" (tilt only, ogns) | \"quaternion\" (seed Eq. 6.19) = nadir,\n"
      "     pd: { k_e [0, 1e-2] = 3e-8 N m, k_w [0, 1] = 1e-5 N m s },\n"
      "     dipole_compensation_Am2 [x, y, z] = 0, dipole_estimator_time_s [0, 1e6] = 0 (off),\n"
      "     dipole_estimator \"integral\" | \"least_squares\" = integral (on-board residual-dipole estimate),\n"
      "     dipole_ls: { window_periods [1, 1e4] = 40, warmup_s [0, 1e6] = 600, forgetting (0, 1] = 0.995,\n"
      "                  torque_bias = false } }\n"
      "  estimator \"truth\" | \"mekf\" = mekf if sensors are given, else truth\n"
      "  sensors: { magnetometer: { noise_nT = 200, bias_nT [x, y, z] = 0 }, gyro: { arw_deg_per_rts = 0.01,\n"
      "     rrw_deg_per_s15 = 3.17e-5, bias_degps [x, y, z] = 0 }, sun_sensors \"istsat1\" | \"none\" = istsat1,\n"
      "     css_noise [0, 1] = 0.001, seed = 1 }          (seed 001 Tables 4.1-4.3; five photodiodes, 70 deg)\n"
      "  mekf: { start \"single_frame\" (needs the Sun) | \"true_attitude\" = single_frame,\n"
      "     initial_sigma_deg (0, 180] = 20 (single_frame) / 1 (true_attitude) }\n"
      "  disturbances: { gravity_gradient = true, aerodynamic = true, aero_model \"fixed_cp\" | \"moving_cp_eq312a\",\n"
      "     drag_area_m2 = 0.02655, cp_offset_m [x, y, z] = [0.01, 0, 0], solar_pressure = true }\n"
      "Unknown, missing (*) or out-of-range fields are errors naming the field and its range.\n"
      "Example (the ogns-tuned seed 001 Sec. 7.3 run, MEKF in the loop, ~1.5 s):\n"
      "  {\"duration_orbits\": 7, \"control_period_s\": 0.5,\n"
      "   \"spacecraft\": {\"inertia_kgm2\": [1.7e-3, 1.7e-3, 1.7e-3], \"residual_dipole_Am2\": [0.005, 0, 0]},\n"
      "   \"initial\": {\"rate_degps\": [0.577, 0.577, -0.577], \"attitude_rotvec_deg\": [11.5, -17.2, 22.9]},\n"
      "   \"controller\": {\"mode\": \"pointing\", \"pd\": {\"k_e\": 7e-8, \"k_w\": 2e-5},\n"
      "                  \"dipole_estimator\": \"least_squares\"},\n"
      "   \"sensors\": {}}\n"
      "  ogns adcs-sim pointing.json --out series.csv --every 20 > summary.json");
  cmd->add_option("scenario", o->scenario, "scenario JSON file")->required();
  cmd->add_option("--out", o->out, "time series CSV (t, q_BN, omega, |omega_BO|, nadir error, power, mode)");
  cmd->add_option("--every", o->every, "write every N-th control period to --out (default 1)")->check(CLI::Range(1, 1000000));
  cmd->add_option("-o,--output", o->output, "write the summary JSON to this file");
  cmd->add_option("--igrf", o->igrf, "IGRF-14 coefficient table (default $OGNS_SHARED_DATA/igrf/igrf14coeffs.txt)");
  cmd->callback([o] { runAdcsSim(*o); });
}

const CommandRegistrar reg{"adcs-sim", 61, &setupAdcsSim};

}  // namespace
}  // namespace ogns::server
