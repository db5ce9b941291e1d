// ADCS simulation and reaction-wheel identification shared by the CLI and the
// API jobs (api/adcs_jobs.h). The scenario schema and the run were moved here
// from server/cmd_adcs_sim.cpp, the fit report from server/cmd_rwa_fit.cpp,
// unchanged in behaviour and messages.
#include "api/adcs_jobs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "core/attitude/igrf.h"
#include "core/error.h"
#include "core/sim/attitude_scenario.h"
#include "ingest/igrf_coefficients_reader.h"
#include "storage/file_store.h"
#include "storage/sha256.h"

#include <zlib.h>

namespace ogns::api {
namespace {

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

}  // namespace

AdcsSimPlan parseAdcsScenario(const nlohmann::json& root, const std::string& file) {
  if (!root.is_object())
    throw Error(ErrorCode::kInvalidArgument, "adcs-sim scenario: the top level must be an object", {.file = file});
  AdcsSimPlan p;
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
    sc.dipole_estimator = c.choice("dipole_estimator", {"integral", "least_squares"}, "integral") == "least_squares"
                              ? adcs::DipoleEstimatorKind::kLeastSquares
                              : adcs::DipoleEstimatorKind::kIntegral;
    Obj ls = c.sub("dipole_ls", false);
    sc.dipole_ls_window_periods = static_cast<int>(ls.num("window_periods", 1.0, 10000.0, false, 40.0));
    sc.dipole_ls_warmup_s = ls.num("warmup_s", 0.0, 1e6, false, 600.0);
    sc.dipole_ls_forgetting = ls.num("forgetting", 0.0, 1.0, true, 0.995);
    sc.dipole_ls_torque_bias = ls.boolean("torque_bias", false);
    ls.finish();
    if (sc.dipole_estimator != adcs::DipoleEstimatorKind::kLeastSquares && c.has("dipole_ls"))
      c.fail("dipole_ls", "given without dipole_estimator \"least_squares\"", "dipole_estimator: \"least_squares\"", "integral");
    c.finish();
  }
  {
    // Sensors and the estimator in the loop (default: the MEKF when sensors are configured).
    const bool has_sensors = top.has("sensors");
    Obj se = top.sub("sensors", false);
    Obj mg = se.sub("magnetometer", false);
    sc.sensors.magnetometer.noise_sigma_T = mg.num("noise_nT", 0.0, 1e5, false, 200.0) * 1e-9;
    sc.sensors.magnetometer.bias_B = mg.vec3("bias_nT", -1e5, 1e5, false, Eigen::Vector3d::Zero()) * 1e-9;
    mg.finish();
    Obj gy = se.sub("gyro", false);
    sc.sensors.gyro.sigma_arw = gy.num("arw_deg_per_rts", 0.0, 10.0, false, 0.01) * kDeg;
    sc.sensors.gyro.sigma_rrw = gy.num("rrw_deg_per_s15", 0.0, 1.0, false, 3.17e-5) * kDeg;
    sc.sensors.gyro.bias0_B = gy.vec3("bias_degps", -10.0, 10.0, false, Eigen::Vector3d::Zero()) * kDeg;
    gy.finish();
    const std::string css = se.choice("sun_sensors", {"istsat1", "none"}, "istsat1");
    sc.sensors.css = css == "none" ? std::vector<attitude::CoarseSunSensor>{} : attitude::istsat1CoarseSunSensors();
    const double css_noise = se.num("css_noise", 0.0, 1.0, false, 1e-3);
    for (auto& cs : sc.sensors.css) cs.noise_sigma = css_noise;
    sc.sensors.seed = static_cast<std::uint64_t>(se.num("seed", 0.0, 9007199254740992.0, false, 1.0));
    se.finish();
    const std::string est = top.choice("estimator", {"truth", "mekf"}, has_sensors ? "mekf" : "truth");
    sc.estimator = est == "mekf" ? adcs::AttitudeEstimatorKind::kMekf : adcs::AttitudeEstimatorKind::kTruth;
    if (est == "truth" && has_sensors)
      top.fail("sensors", "sensors given with estimator \"truth\" (they would not be read)", "estimator: \"mekf\"", "truth");
    Obj mk = top.sub("mekf", false);
    const bool start_true = mk.choice("start", {"single_frame", "true_attitude"}, "single_frame") == "true_attitude";
    const double sig0 = mk.num("initial_sigma_deg", 0.0, 180.0, true, start_true ? 1.0 : 20.0) * kDeg;
    mk.finish();
    if (est == "truth" && top.has("mekf"))
      top.fail("mekf", "mekf options given with estimator \"truth\"", "estimator: \"mekf\"", "truth");
    if (sc.estimator == adcs::AttitudeEstimatorKind::kMekf) {
      attitude::MekfConfig cfg =
          attitude::MekfConfig::fromSensorModels(sc.sensors.css, sc.sensors.magnetometer, sc.sensors.gyro);
      cfg.P0_att_sigma_rad = sig0;
      sc.mekf = cfg;
      p.mekf_start_true = start_true;
    }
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


AdcsSimRun runAdcsSimulation(AdcsSimPlan& p, const std::string& igrf_path) {
  const attitude::IgrfModel igrf(ingest::readIgrfCoefficients(igrf_path));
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
  if (p.mekf_start_true && p.sc.mekf) p.sc.mekf->q0_BN = p.sc.q0_BN;
  return AdcsSimRun{adcs::simulateAdcs(p.sc, env, s.orbital_period_s, adcs::valladoDensity), s.orbital_period_s,
                    env[0].t.gpsSeconds()};
}

std::vector<std::string> adcsSimCsvColumns() {
  return {"t_s", "qw", "qx", "qy", "qz", "wx_degps", "wy_degps", "wz_degps", "w_BO_degps", "nadir_error_deg", "power_mW",
          "pointing", "estimate_valid", "estimate_error_deg"};
}

void writeAdcsSimCsv(std::ostream& c, const adcs::AdcsResult& r, int every) {
  const std::vector<std::string> cols = adcsSimCsvColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) c << (i ? "," : "") << cols[i];
  c << "\n";
  char b[320];
  for (std::size_t k = 0; k < r.samples.size(); k += static_cast<std::size_t>(every)) {
    const auto& x = r.samples[k];
    std::snprintf(b, sizeof b, "%.1f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%d,%d,%.4f\n", x.t_s, x.q_BN.w(),
                  x.q_BN.x(), x.q_BN.y(), x.q_BN.z(), x.omega_BN_B.x() / kDeg, x.omega_BN_B.y() / kDeg,
                  x.omega_BN_B.z() / kDeg, x.omega_BO_B.norm() / kDeg, x.nadir_error_rad / kDeg, 1e3 * x.power_W,
                  x.pointing_mode ? 1 : 0, x.estimate_valid ? 1 : 0, x.estimate_error_rad / kDeg);
    c << b;
  }
}

nlohmann::ordered_json adcsSimSummary(const AdcsSimPlan& p, const AdcsSimRun& run, const std::string& scenario_name) {
  const adcs::AdcsResult& r = run.result;
  const auto& m = r.summary;
  nlohmann::ordered_json j;
  j["scenario"] = scenario_name;
  j["estimator"] = m.estimator;
  j["estimator_kind"] = p.sc.estimator == adcs::AttitudeEstimatorKind::kMekf ? "mekf" : "truth";
  if (p.sc.estimator == adcs::AttitudeEstimatorKind::kMekf) {
    j["mekf_start"] = p.mekf_start_true ? "true_attitude" : "single_frame";
    j["estimator_valid_from_s"] = m.estimator_valid_from_s;
    j["estimate_error_rms_after_first_orbit_deg"] = m.estimate_error_rms_after_first_orbit_rad / kDeg;
    j["estimate_error_max_after_first_orbit_deg"] = m.estimate_error_max_after_first_orbit_rad / kDeg;
    j["estimator_measurements"] = {{"magnetometer_used", m.estimator_counts.mag_used},
                                   {"magnetometer_rejected", m.estimator_counts.mag_rejected},
                                   {"css_used", m.estimator_counts.css_used},
                                   {"css_rejected", m.estimator_counts.css_rejected}};
  }
  j["orbit"] = {{"elements", "seed 001 Table 7.1 ISS orbit, epoch 2025-03-04"}, {"inclination_deg", p.inclination_rad / kDeg},
                {"orbital_period_s", run.orbital_period_s}};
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
  j["dipole_estimator"] = p.sc.dipole_estimator == adcs::DipoleEstimatorKind::kLeastSquares ? "least_squares"
                          : p.sc.dipole_estimator_time_s > 0.0                              ? "integral"
                                                                                            : "none";
  j["dipole_estimate_Am2"] = {m.dipole_estimate_B.x(), m.dipole_estimate_B.y(), m.dipole_estimate_B.z()};
  if (p.sc.dipole_estimator == adcs::DipoleEstimatorKind::kLeastSquares && p.sc.dipole_ls_torque_bias)
    j["torque_bias_estimate_Nm"] = {m.torque_bias_estimate_B.x(), m.torque_bias_estimate_B.y(), m.torque_bias_estimate_B.z()};
  j["final_nadir_error_deg"] = r.samples.back().nadir_error_rad / kDeg;
  j["final_rate_BO_degps"] = r.samples.back().omega_BO_B.norm() / kDeg;
  return j;
}

namespace {

nlohmann::ordered_json paramsJson(const adcs::WheelParameters& p) {
  return {{"inertia_kgm2", p.inertia_kgm2}, {"torque_constant_NmpA", p.torque_constant_NmpA},
          {"viscous_Nms", p.viscous_Nms}, {"coulomb_Nm", p.coulomb_Nm}, {"speed_delta_radps", p.speed_delta_radps}};
}

}  // namespace

RwaFitReport rwaFit(const std::vector<ingest::RwaStepRecord>& recs, const RwaFitOptions& o) {
  if (recs.empty()) throw Error(ErrorCode::kInvalidArgument, "rwa-fit: give at least one record CSV", {.field = "RECORD.csv"});
  if (!(o.inertia_kgm2 > 0.0)) throw Error(ErrorCode::kInvalidArgument, "rwa-fit: --inertia must be > 0", {.field = "--inertia", .expected = "> 0 kg m^2"});
  for (const auto& r : recs)
    if (std::abs(r.sample_time_s - recs.front().sample_time_s) > 0.01 * recs.front().sample_time_s)
      throw Error(ErrorCode::kInvalidArgument, "rwa-fit: records have different sample times",
                  {.file = r.file, .field = "time_s", .expected = std::to_string(recs.front().sample_time_s) + " s", .got = std::to_string(r.sample_time_s)});
  adcs::WheelParameters x0;
  x0.inertia_kgm2 = o.inertia_kgm2;
  x0.torque_constant_NmpA = o.k0;
  x0.viscous_Nms = o.b0;
  x0.coulomb_Nm = o.viscous_only ? 0.0 : o.c0;
  x0.speed_delta_radps = o.w_delta_radps;
  const double ts = recs.front().sample_time_s;

  auto fitSet = [&](const std::vector<const ingest::RwaStepRecord*>& set) {
    std::vector<adcs::WheelRecord> wr;
    for (const auto* r : set) wr.push_back(r->rec);
    return adcs::fitWheel(wr, ts, x0, !o.viscous_only, o.fit_inertia);
  };
  RwaFitReport out;
  nlohmann::ordered_json& j = out.json;
  j["model"] = o.viscous_only ? "viscous (seed 000 Eq. 5.5)" : "viscous-Coulomb (seed 000 Eq. 5.14, w_delta " + std::to_string(o.w_delta_radps) + " rad/s)";
  j["sample_time_s"] = ts;
  j["inertia"] = o.fit_inertia ? "fitted (only K/J, b/J, c/J are identifiable from speed records)" : "fixed at --inertia";
  std::string& text = out.text;
  char buf[512];
  std::vector<const ingest::RwaStepRecord*> all;
  for (const auto& r : recs) all.push_back(&r);
  const adcs::WheelFitResult fit = fitSet(all);
  out.converged = fit.converged;
  j["joint_fit"] = paramsJson(fit.params);
  j["joint_fit"]["percent_fit"] = fit.percent_fit;
  j["joint_fit"]["converged"] = fit.converged;
  j["joint_fit"]["evaluations"] = fit.evaluations;
  std::snprintf(buf, sizeof buf,
                "joint fit of %zu record(s), Ts %.4g s: J %.4e kg m^2%s, K_tau %.4e N m/A, b %.4e N m s, c %.4e N m; "
                "%% fit (Eq. 5.13) %.2f%s\n",
                recs.size(), ts, fit.params.inertia_kgm2, o.fit_inertia ? "" : " (fixed)", fit.params.torque_constant_NmpA,
                fit.params.viscous_Nms, fit.params.coulomb_Nm, fit.percent_fit, fit.converged ? "" : " (NOT converged)");
  text += buf;
  auto& per = j["records"] = nlohmann::ordered_json::array();
  for (const auto& r : recs) {
    const auto yh = adcs::simulateWheelDiscrete(fit.params, r.rec.current_A, ts, r.rec.speed_radps.front());
    const double pf = adcs::percentFit(r.rec.speed_radps, yh);
    nlohmann::ordered_json e{{"file", r.file}, {"samples", r.rec.current_A.size()}, {"percent_fit_joint", pf}};
    std::snprintf(buf, sizeof buf, "  %s: %zu samples, %% fit of the joint model %.2f\n", r.file.c_str(), r.rec.current_A.size(), pf);
    text += buf;
    if (o.each) {
      const adcs::WheelFitResult f1 = fitSet({&r});
      e["fit"] = paramsJson(f1.params);
      e["fit"]["percent_fit"] = f1.percent_fit;
      std::snprintf(buf, sizeof buf, "    own fit: K_tau %.4e, b %.4e, c %.4e, %% fit %.2f\n", f1.params.torque_constant_NmpA,
                    f1.params.viscous_Nms, f1.params.coulomb_Nm, f1.percent_fit);
      text += buf;
    }
    per.push_back(e);
  }
  if (o.each && recs.size() >= 2) {
    // Least-squares slope of b and c against the record index (upload order).
    const double n = static_cast<double>(recs.size());
    double sx = 0, sxx = 0, sb = 0, sxb = 0, sc = 0, sxc = 0;
    for (std::size_t k = 0; k < recs.size(); ++k) {
      const double x = static_cast<double>(k);
      const double b = per[k]["fit"]["viscous_Nms"].get<double>(), c = per[k]["fit"]["coulomb_Nm"].get<double>();
      sx += x; sxx += x * x; sb += b; sxb += x * b; sc += c; sxc += x * c;
    }
    const double d = n * sxx - sx * sx;
    const double slope_b = (n * sxb - sx * sb) / d, slope_c = (n * sxc - sx * sc) / d;
    j["friction_trend"] = {{"viscous_Nms_per_record", slope_b}, {"coulomb_Nm_per_record", slope_c},
                           {"viscous_relative_per_record", slope_b / (sb / n)}, {"coulomb_relative_per_record", slope_c / (sc / n)}};
    std::snprintf(buf, sizeof buf, "friction trend over the records (in the order given): b %+.2f %%/record, c %+.2f %%/record\n",
                  100.0 * slope_b / (sb / n), 100.0 * slope_c / (sc / n));
    text += buf;
  }
  return out;
}

std::string adcsIgrfPath() {
  if (const char* p = std::getenv("OGNS_IGRF_COEFFS")) return p;
  if (const char* d = std::getenv("OGNS_SHARED_DATA")) return std::string(d) + "/igrf/igrf14coeffs.txt";
  return "../shared/data/igrf/igrf14coeffs.txt";
}

namespace {

// gzip (RFC 1952) of a byte string, zlib level 6.
std::string gzipBytes(const std::string& in) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error(ErrorCode::kInternal, "zlib deflateInit2 failed");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&zs, &deflateEnd);
  std::string out;
  out.resize(deflateBound(&zs, static_cast<uLong>(in.size())) + 64);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  zs.avail_in = static_cast<uInt>(in.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  if (deflate(&zs, Z_FINISH) != Z_STREAM_END) throw Error(ErrorCode::kInternal, "zlib deflate did not finish");
  out.resize(zs.total_out);
  return out;
}

// The series CSV as a product file (one row per distinct content); returns its id.
std::int64_t storeSeries(storage::Database& db, const std::string& csv, std::int64_t rows, double first_gps, double last_gps) {
  return db.transaction([&] {
    storage::FileStore fs(db);
    const storage::Sha256Digest sha = storage::sha256Of(csv);
    if (const auto f = fs.findIngested(sha)) return f->id;
    storage::NewInputFile nf;
    nf.sha256 = sha;
    nf.original_name = "adcs-sim-series.csv";
    nf.size_bytes = csv.size();
    nf.format = kAdcsSimSeriesFormat;
    nf.format_version = "1";
    nf.format_description = "ogns adcs-sim time series CSV (product of an adcs_sim job)";
    nf.received_by = "adcs_sim job";
    const std::int64_t id = fs.beginIngested(nf);
    const std::string gz = gzipBytes(csv);
    storage::ArchiveWriter w(db, id);
    w.write(gz.data(), gz.size());
    const auto [size, digest] = w.finish();
    storage::IngestCompletion c;
    c.archive_encoding = "gzip";
    c.archive_size = size;
    c.archive_sha256 = digest;
    c.record_count = rows;
    c.first_time_gps = first_gps;
    c.last_time_gps = last_gps;
    c.counts = {{"rows", rows}};
    fs.completeIngested(id, c);
    return id;
  });
}

}  // namespace

nlohmann::json executeAdcsSimJob(const nlohmann::json& params, JobContext& ctx) {
  ctx.progress(0.0, "parsing the scenario");
  AdcsSimPlan plan = parseAdcsScenario(params.at("scenario"), "scenario");
  ctx.progress(0.05, "simulating");
  const AdcsSimRun run = runAdcsSimulation(plan, adcsIgrfPath());
  ctx.progress(0.95, "storing the time series");
  const std::size_t n = run.result.samples.size();
  const int every = static_cast<int>((n + kAdcsSimSeriesMaxRows - 1) / kAdcsSimSeriesMaxRows);
  std::ostringstream os;
  writeAdcsSimCsv(os, run.result, std::max(1, every));
  const std::int64_t rows = static_cast<std::int64_t>((n + static_cast<std::size_t>(std::max(1, every)) - 1) /
                                                      static_cast<std::size_t>(std::max(1, every)));
  const double t0 = run.start_gps_s;
  const double t1 = t0 + (n ? run.result.samples.back().t_s : 0.0);
  const std::int64_t file_id =
      ctx.service().db->with([&](storage::Database& db) { return storeSeries(db, os.str(), rows, t0, t1); });
  ctx.progress(0.99, "summarising");
  nlohmann::json j = nlohmann::json::parse(adcsSimSummary(plan, run, "request body").dump());
  j["timeseries"] = {{"file_id", file_id},
                     {"rows", rows},
                     {"every_control_periods", std::max(1, every)},
                     {"step_s", std::max(1, every) * plan.sc.control_period_s},
                     {"format", kAdcsSimSeriesFormat},
                     {"columns", adcsSimCsvColumns()},
                     {"link", "/v1/adcs-sim-runs/{job id}/timeseries"}};
  return j;
}

nlohmann::json executeRwaFitJob(const nlohmann::json& params, JobContext& ctx) {
  ctx.progress(0.0, "reading the records");
  std::vector<ingest::RwaStepRecord> recs;
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& r : params.at("records")) {
    std::istringstream in(r.at("csv").get<std::string>());
    recs.push_back(ingest::readRwaStepCsv(in, r.at("name").get<std::string>()));
    nlohmann::json i{{"name", r.at("name")}, {"sha256", r.at("sha256")}, {"bytes", r.at("csv").get<std::string>().size()}};
    if (r.contains("file_id")) i["file_id"] = r.at("file_id");
    inputs.push_back(i);
  }
  const nlohmann::json& po = params.at("options");
  RwaFitOptions o;
  o.inertia_kgm2 = po.at("inertia_kgm2").get<double>();
  o.fit_inertia = po.at("fit_inertia").get<bool>();
  o.viscous_only = po.at("viscous_only").get<bool>();
  o.w_delta_radps = po.at("w_delta_radps").get<double>();
  o.each = po.at("each").get<bool>();
  ctx.progress(0.05, "fitting");
  const RwaFitReport rep = rwaFit(recs, o);
  nlohmann::json j = nlohmann::json::parse(rep.json.dump());
  j["inputs"] = inputs;
  return j;
}

}  // namespace ogns::api
