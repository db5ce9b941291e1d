// `ogns adcs-sim SCENARIO.json`: closed-loop magnetorquer ADCS simulation
// (core/adcs/adcs_simulator.h; seed 001 Sec. 6-7) in the seed-001 ISS orbit
// with the IGRF-14 field, from a JSON scenario. Summary JSON on standard
// output (or -o), time series CSV with --out. Every missing, unknown or
// out-of-range field of the scenario is an error naming the field (its JSON
// path) and its expected range; the schema is printed by --help.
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

#include "core/adcs/adcs_simulator.h"
#include "core/attitude/igrf.h"
#include "core/error.h"
#include "core/sim/attitude_scenario.h"
#include "ingest/igrf_coefficients_reader.h"
#include "server/command_registry.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// One JSON object of the scenario with the names read from it, so that the
// rest can be reported as unknown. Every accessor throws Error(kInvalidArgument)
// with .file = the scenario, .field = the JSON path, .expected = the range.
class Obj {
 public:
  Obj(const json& j, std::string path, std::string file) : j_(j), path_(std::move(path)), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& name, const std::string& msg, const std::string& expected,
                         const std::string& got) const {
    throw Error(ErrorCode::kInvalidArgument, "adcs-sim scenario: " + msg,
                {.file = file_, .field = path_ + name, .expected = expected, .got = got});
  }
  bool has(const std::string& n) const { return j_.contains(n); }
  const json* find(const std::string& n, bool required, const std::string& expected) {
    seen_.insert(n);
    if (!j_.contains(n)) {
      if (required) fail(n, "missing field", expected, "(absent)");
      return nullptr;
    }
    return &j_.at(n);
  }
  double num(const std::string& n, double lo, double hi, bool lo_open, std::optional<double> def) {
    const std::string range = std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]";
    const json* v = find(n, !def.has_value(), "a number in " + range);
    if (!v) return *def;
    if (!v->is_number()) fail(n, "not a number", "a number in " + range, v->dump());
    const double x = v->get<double>();
    if (!std::isfinite(x) || x > hi || (lo_open ? x <= lo : x < lo)) fail(n, "out of range", range, fmt(x));
    return x;
  }
  bool boolean(const std::string& n, bool def) {
    const json* v = find(n, false, "true or false");
    if (!v) return def;
    if (!v->is_boolean()) fail(n, "not a boolean", "true or false", v->dump());
    return v->get<bool>();
  }
  std::string choice(const std::string& n, const std::vector<std::string>& allowed, std::optional<std::string> def) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + std::string("\"") + a + "\"";
    const json* v = find(n, !def.has_value(), "one of " + list);
    if (!v) return *def;
    if (!v->is_string()) fail(n, "not a string", "one of " + list, v->dump());
    const std::string s = v->get<std::string>();
    for (const auto& a : allowed)
      if (s == a) return s;
    fail(n, "unknown value", "one of " + list, s);
  }
  Eigen::Vector3d vec3(const std::string& n, double lo, double hi, bool lo_open, std::optional<Eigen::Vector3d> def) {
    const std::string range = std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]";
    const json* v = find(n, !def.has_value(), "an array of 3 numbers in " + range);
    if (!v) return *def;
    if (!v->is_array() || v->size() != 3) fail(n, "not an array of 3 numbers", "[x, y, z] in " + range, v->dump());
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      const json& e = (*v)[static_cast<std::size_t>(i)];
      const std::string ni = n + "[" + std::to_string(i) + "]";
      if (!e.is_number()) fail(ni, "not a number", "a number in " + range, e.dump());
      const double x = e.get<double>();
      if (!std::isfinite(x) || x > hi || (lo_open ? x <= lo : x < lo)) fail(ni, "out of range", range, fmt(x));
      out[i] = x;
    }
    return out;
  }
  // A sub-object; absent and not required: an empty object (all defaults).
  Obj sub(const std::string& n, bool required) {
    const json* v = find(n, required, "an object");
    if (v && !v->is_object()) fail(n, "not an object", "an object", v->dump().substr(0, 40));
    return Obj(v ? *v : empty(), path_ + n + ".", file_);
  }
  // Unknown names: an error listing the known ones.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) {
        std::string list;
        for (const auto& s : seen_) list += (list.empty() ? "" : ", ") + s;
        fail(it.key(), "unknown field", "one of " + list, it.key());
      }
  }

 private:
  static const json& empty() {
    static const json e = json::object();
    return e;
  }
  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
  }
  const json& j_;
  std::string path_, file_;
  std::set<std::string> seen_;
};

struct SimPlan {
  adcs::AdcsScenario sc;
  double orbits = 0.0;
  double env_step_s = 5.0;
  double inclination_rad = -1.0;
  Eigen::Vector3d rotvec0 = Eigen::Vector3d::Zero();
};

SimPlan parseScenario(const json& root, const std::string& file) {
  if (!root.is_object())
    throw Error(ErrorCode::kInvalidArgument, "adcs-sim scenario: the top level must be an object", {.file = file});
  SimPlan p;
  adcs::AdcsScenario& sc = p.sc;
  Obj top(root, "", file);
  p.orbits = top.num("duration_orbits", 0.0, 30.0, true, std::nullopt);
  sc.control_period_s = top.num("control_period_s", 0.0, 10.0, true, std::nullopt);
  sc.substeps = static_cast<int>(top.num("substeps", 1, 100, false, 5.0));
  // Default: the largest multiple of the period not above 5 s (at least one period).
  const double def_env = std::max(1.0, std::floor(5.0 / sc.control_period_s + 1e-9)) * sc.control_period_s;
  p.env_step_s = top.num("environment_step_s", 0.0, 60.0, true, def_env);
  const double ratio = p.env_step_s / sc.control_period_s;
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6)
    top.fail("environment_step_s", "must be a whole multiple of control_period_s",
             "k x " + std::to_string(sc.control_period_s) + " s, k >= 1", std::to_string(p.env_step_s));
  {
    Obj o = top.sub("orbit", false);
    p.inclination_rad = o.num("inclination_deg", 0.0, 180.0, false, 51.95846) * kDeg;
    o.finish();
  }
  {
    Obj s = top.sub("spacecraft", true);
    const Eigen::Vector3d J = s.vec3("inertia_kgm2", 0.0, 100.0, true, std::nullopt);
    sc.inertia_B = J.asDiagonal();
    sc.residual_dipole_B = s.vec3("residual_dipole_Am2", -10.0, 10.0, false, Eigen::Vector3d::Zero());
    s.finish();
  }
  {
    Obj i = top.sub("initial", false);
    sc.omega0_BN_B = i.vec3("rate_degps", -180.0, 180.0, false, Eigen::Vector3d::Zero()) * kDeg;
    p.rotvec0 = i.vec3("attitude_rotvec_deg", -180.0, 180.0, false, Eigen::Vector3d::Zero()) * kDeg;
    i.finish();
  }
  {
    Obj a = top.sub("actuators", false);
    Obj m = a.sub("magnetorquer", false);
    sc.magnetorquers.max_dipole_Am2 = m.num("max_dipole_Am2", 0.0, 100.0, true, 0.131);
    sc.magnetorquers.voltage_V = m.num("voltage_V", 0.0, 100.0, true, 3.3);
    sc.magnetorquers.resistance_ohm = m.num("resistance_ohm", 0.0, 1e5, true, 42.0);
    sc.magnetorquers.min_duty = m.num("min_duty", 0.0, 0.5, false, 0.0001);
    sc.magnetorquers.max_duty = m.num("max_duty", 0.0, 1.0, true, 0.8);
    if (sc.magnetorquers.min_duty >= sc.magnetorquers.max_duty)
      m.fail("min_duty", "must be below max_duty", "< " + std::to_string(sc.magnetorquers.max_duty),
             std::to_string(sc.magnetorquers.min_duty));
    m.finish();
    a.finish();
  }
  {
    Obj c = top.sub("controller", true);
    const std::string mode = c.choice("mode", {"detumble", "pointing", "detumble_then_pointing"}, std::nullopt);
    sc.pointing = mode != "detumble";
    sc.start_in_pointing = mode == "pointing";
    const std::string law = c.choice("detumble_law", {"bdot", "bangbang", "gyro"}, "bdot");
    sc.detumble_law = law == "bdot" ? adcs::DetumbleLaw::kBdot
                      : law == "bangbang" ? adcs::DetumbleLaw::kBangBangBdot : adcs::DetumbleLaw::kGyroFeedback;
    sc.detumble_gains.bdot_gain = c.num("bdot_gain", 0.0, 1.0, false, 0.00025);
    sc.detumble_gains.bangbang_duty = c.num("bangbang_duty", 0.0, 1.0, false, 0.1);
    sc.detumble_gains.gyro_gain = c.num("gyro_gain", 0.0, 1e7, false, 3500.0);
    sc.pointing_switch_rate_radps = c.num("switch_rate_degps", 0.0, 30.0, true, 1.0) * kDeg;
    sc.detumbled_rate_radps = c.num("detumbled_rate_degps", 0.0, 30.0, true, 5.0) * kDeg;
    sc.pd_nadir_only = c.choice("pointing_law", {"nadir", "quaternion"}, "nadir") == "nadir";
    Obj pd = c.sub("pd", false);
    sc.pd_gains.k_e = pd.num("k_e", 0.0, 1e-2, false, 3e-8);
    sc.pd_gains.k_w = pd.num("k_w", 0.0, 1.0, false, 1e-5);
    pd.finish();
    sc.dipole_compensation_B = c.vec3("dipole_compensation_Am2", -10.0, 10.0, false, Eigen::Vector3d::Zero());
    sc.dipole_estimator_time_s = c.num("dipole_estimator_time_s", 0.0, 1e6, false, 0.0);
    c.finish();
  }
  {
    Obj d = top.sub("disturbances", false);
    sc.gravity_gradient = d.boolean("gravity_gradient", true);
    sc.aerodynamic = d.boolean("aerodynamic", true);
    sc.aero.moving_cp_eq312a = d.choice("aero_model", {"fixed_cp", "moving_cp_eq312a"}, "fixed_cp") == "moving_cp_eq312a";
    sc.aero.drag_area_m2 = d.num("drag_area_m2", 0.0, 10.0, false, adcs::kTable72DragArea_m2);
    sc.aero.r_cp_B = d.vec3("cp_offset_m", -1.0, 1.0, false, Eigen::Vector3d(0.01, 0.0, 0.0));
    sc.solar_pressure = d.boolean("solar_pressure", true);
    d.finish();
  }
  top.finish();
  return p;
}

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
  SimPlan p = parseScenario(root, o.scenario);
  const attitude::IgrfModel igrf(ingest::readIgrfCoefficients(igrfTable(o.igrf)));
  sim::AttitudeScenario as = sim::istsat1Scenario(1, p.orbits);
  as.mode = sim::TruthAttitudeMode::kNadirPointing;
  as.css.clear();
  as.albedo = false;
  as.sample_interval_s = p.env_step_s;
  as.dynamics_step_s = p.env_step_s;
  as.elements.i_rad = p.inclination_rad;
  const sim::AttitudeSimulation s = sim::simulateAttitude(as, igrf);
  const int factor = static_cast<int>(std::lround(p.env_step_s / p.sc.control_period_s));
  const std::vector<attitude::ReferenceVectors> env = adcs::interpolateEnvironment(s.reference, factor);
  p.sc.q0_BN = attitude::quaternionFromRotationVector(p.rotvec0) * adcs::lvlhAttitude(env[0].r_N, env[0].v_N);
  const adcs::AdcsResult r = adcs::simulateAdcs(p.sc, env, s.orbital_period_s, adcs::valladoDensity);

  if (!o.out.empty()) {
    std::ofstream c(o.out);
    if (!c) throw Error(ErrorCode::kIo, "adcs-sim: cannot write the time series", {.file = o.out});
    c << "t_s,qw,qx,qy,qz,wx_degps,wy_degps,wz_degps,w_BO_degps,nadir_error_deg,power_mW,pointing\n";
    char b[256];
    for (std::size_t k = 0; k < r.samples.size(); k += static_cast<std::size_t>(o.every)) {
      const auto& x = r.samples[k];
      std::snprintf(b, sizeof b, "%.1f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%d\n", x.t_s, x.q_BN.w(), x.q_BN.x(),
                    x.q_BN.y(), x.q_BN.z(), x.omega_BN_B.x() / kDeg, x.omega_BN_B.y() / kDeg, x.omega_BN_B.z() / kDeg,
                    x.omega_BO_B.norm() / kDeg, x.nadir_error_rad / kDeg, 1e3 * x.power_W, x.pointing_mode ? 1 : 0);
      c << b;
    }
  }
  const auto& m = r.summary;
  nlohmann::ordered_json j;
  j["scenario"] = o.scenario;
  j["estimator"] = m.estimator;
  j["orbit"] = {{"elements", "seed 001 Table 7.1 ISS orbit, epoch 2025-03-04"}, {"inclination_deg", p.inclination_rad / kDeg},
                {"orbital_period_s", s.orbital_period_s}};
  j["environment"] = {{"field", "IGRF-14 degree 13"}, {"table_step_s", p.env_step_s}, {"interpolated_to_s", p.sc.control_period_s}};
  j["samples"] = r.samples.size();
  j["detumble_time_s"] = m.detumble_time_s;
  j["detumble_energy_J"] = m.detumble_energy_J;
  j["switch_to_pointing_s"] = m.switch_time_s;
  j["total_energy_J"] = m.total_energy_J;
  j["mean_power_mW"] = 1e3 * m.mean_power_W;
  j["peak_power_mW"] = 1e3 * m.peak_power_W;
  j["mean_power_after_first_orbit_mW"] = 1e3 * m.mean_power_after_first_orbit_W;
  j["within_20deg_after_first_orbit"] = m.within20_after_first_orbit;
  j["within_10deg_after_first_orbit"] = m.within10_after_first_orbit;
  j["within_5deg_after_first_orbit"] = m.within5_after_first_orbit;
  j["dipole_estimate_Am2"] = {m.dipole_estimate_B.x(), m.dipole_estimate_B.y(), m.dipole_estimate_B.z()};
  j["final_nadir_error_deg"] = r.samples.back().nadir_error_rad / kDeg;
  j["final_rate_BO_degps"] = r.samples.back().omega_BO_B.norm() / kDeg;
  const std::string text = j.dump(2) + "\n";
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
      "loop: the truth attitude and rate (said in the summary). Summary JSON on standard output.\n"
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
      "     dipole_compensation_Am2 [x, y, z] = 0, dipole_estimator_time_s [0, 1e6] = 0 (off) }\n"
      "  disturbances: { gravity_gradient = true, aerodynamic = true, aero_model \"fixed_cp\" | \"moving_cp_eq312a\",\n"
      "     drag_area_m2 = 0.02655, cp_offset_m [x, y, z] = [0.01, 0, 0], solar_pressure = true }\n"
      "Unknown, missing (*) or out-of-range fields are errors naming the field and its range.\n"
      "Example (the ogns-tuned seed 001 Sec. 7.3 run, ~1 s):\n"
      "  {\"duration_orbits\": 7, \"control_period_s\": 0.5,\n"
      "   \"spacecraft\": {\"inertia_kgm2\": [1.7e-3, 1.7e-3, 1.7e-3], \"residual_dipole_Am2\": [0.005, 0, 0]},\n"
      "   \"initial\": {\"rate_degps\": [0.577, 0.577, -0.577], \"attitude_rotvec_deg\": [11.5, -17.2, 22.9]},\n"
      "   \"controller\": {\"mode\": \"pointing\", \"pd\": {\"k_e\": 1e-7, \"k_w\": 3e-5}, \"dipole_estimator_time_s\": 700}}\n"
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
