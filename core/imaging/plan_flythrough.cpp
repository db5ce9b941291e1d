#include "core/imaging/plan_flythrough.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/adcs/adcs_simulator.h"
#include "core/attitude/earth_shadow.h"
#include "core/attitude/rigid_body.h"
#include "core/attitude/sun_direction.h"
#include "core/error.h"
#include "core/frames/geodetic.h"

namespace ogns::imaging {

namespace {

constexpr double kMu = 3.986004415e14;       // [m^3/s^2]
constexpr double kEarthRadius = 6378137.0;   // height = |r| - R_e [m]
constexpr double kAu = 1.495978707e11;       // [m]
// IGRF 2005 degree-1 Gauss coefficients [T]: the centred tilted dipole
// B = (a/r)^3 [3 (m.r^) r^ - m], m = (g11, h11, g10) in ITRF.
const Eigen::Vector3d kDipole(-1671.8e-9, 5080.0e-9, -29556.8e-9);

Eigen::Vector3d dipoleFieldItrf(const Eigen::Vector3d& r) {
  const double n = r.norm();
  const Eigen::Vector3d u = r / n;
  const double s = kEarthRadius / n;
  return s * s * s * (3.0 * kDipole.dot(u) * u - kDipole);
}

class Normal {
 public:
  explicit Normal(std::uint64_t seed) : eng_(seed) {}
  double operator()() {  // Box-Muller, both deviates used
    if (have_) {
      have_ = false;
      return spare_;
    }
    const double u1 = 1.0 - static_cast<double>(eng_() >> 11) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(eng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
    have_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * u2);
  }
  Eigen::Vector3d vec(double sigma) {
    const double a = (*this)(), b = (*this)(), c = (*this)();
    return sigma * Eigen::Vector3d(a, b, c);
  }

 private:
  std::mt19937_64 eng_;
  bool have_ = false;
  double spare_ = 0.0;
};

[[noreturn]] void bad(const char* field, const std::string& msg, const std::string& got) {
  throw Error(ErrorCode::kInvalidArgument, "imaging fly-through: " + msg, {.field = field, .got = got});
}

}  // namespace

adcs::WheelParameters lorisFlightWheel() {
  adcs::WheelParameters p = adcs::lorisWheelTable7();
  // Table 7's ratios K_tau/J, b/J, c/J (all a speed record determines,
  // reaction_wheel.h) with the CAD inertia.
  const double s = 1.011e-5 / p.inertia_kgm2;
  p.inertia_kgm2 = 1.011e-5;
  p.torque_constant_NmpA *= s;
  p.viscous_Nms *= s;
  p.coulomb_Nm *= s;
  p.current_limit_A = 0.85;
  return p;
}

adcs::WheelParameters flightWheelFor(const AgilityConfig& a) {
  validateAgility(a);
  adcs::WheelParameters p = lorisFlightWheel();
  const double kh = a.wheel_momentum_nms / 1.906e-3, kt = a.wheel_torque_nm / 1.157e-3;
  p.inertia_kgm2 *= kh;
  p.torque_constant_NmpA *= kt;
  p.viscous_Nms *= kt;
  p.coulomb_Nm *= kt;
  return p;
}

adcs::TrackingGains defaultFlightGains() {
  adcs::TrackingGains g;
  g.natural_frequency_radps = 1.0;
  g.damping = 0.9;
  g.integral_pole_radps = 0.3;
  return g;
}

void validateFlythrough(const FlythroughConfig& c) {
  if (!(c.control_period_s > 0.0) || c.control_period_s > 10.0)
    bad("control_period_s", "the control period must be in (0, 10] s", std::to_string(c.control_period_s));
  if (c.substeps < 1 || c.substeps > 100) bad("substeps", "RK4 steps per period must be 1..100", std::to_string(c.substeps));
  if (!(c.lead_s >= 0.0) || !std::isfinite(c.lead_s)) bad("lead_s", "must be >= 0", std::to_string(c.lead_s));
  if (!(c.friction_compensation >= 0.0)) bad("friction_compensation", "must be >= 0", std::to_string(c.friction_compensation));
  for (double v : {c.star_tracker_sigma_rad, c.gyro_sigma_radps, c.wheel_speed_sigma_radps, c.current_noise_sigma_A})
    if (!(v >= 0.0) || !std::isfinite(v)) bad("noise", "noise sigmas must be finite and >= 0", std::to_string(v));
  if (!(c.tolerance_rad > 0.0)) bad("tolerance_rad", "must be > 0", std::to_string(c.tolerance_rad));
}

FlythroughResult flyImagingPlan(const PointingGeometry& geo, const ImagingPlan& plan, std::span<const Target> targets,
                                const FlythroughConfig& cfg) {
  validateFlythrough(cfg);
  const Eigen::Matrix3d& J = plan.config.agility.inertia_kgm2;
  const attitude::RigidBody body(J);
  adcs::TrackingController ctrl(J, cfg.gains);
  const adcs::ReactionWheelArray wheels(cfg.wheel_axes_B, cfg.wheel);
  const double T = cfg.control_period_s;
  const double h = T / cfg.substeps;
  const Eigen::Vector3d boresight_B = plan.config.pointing.boresight_B.normalized();
  const int nw = wheels.size();

  FlythroughResult res;
  for (std::size_t fi = 0; fi < plan.flybys.size(); ++fi) {
    const FlybyImaging& f = plan.flybys[fi];
    if (f.status != ImagingStatus::kImageable || !f.slew) continue;
    FlybyFlight fl;
    fl.flyby = fi;
    fl.start = std::max(plan.start, f.slew->start - Duration::seconds(cfg.lead_s));
    fl.end = f.image_end;
    fl.image_start = f.image_start;
    fl.image_end = f.image_end;
    const Eigen::Vector3d site = geodeticToItrf(targets[f.target].site);
    Normal rng(cfg.seed * 1000003ULL + fi);
    ctrl.resetIntegral();

    const std::size_t n = static_cast<std::size_t>(std::floor((fl.end - fl.start).toSeconds() / T + 1e-9)) + 1;
    auto refAt = [&](std::size_t k) {
      const Instant t = std::min(fl.start + Duration::seconds(static_cast<double>(k) * T), plan.stop);
      const AttitudeSample a = attitudeAt(geo, plan, targets, t);
      adcs::AttitudeReference r;
      r.q_RN = a.q_BN;
      r.omega_RN_R = a.omega_BN_B;
      return r;
    };
    // Sun (geocentric) and shadow once per flight
    const SatelliteGeometry g0 = geo.at(fl.start);
    const Eigen::Vector3d sun_N = attitude::sunPositionGcrsPrecise(fl.start);
    const double sunlit = attitude::sunlitFraction(g0.r_gcrs_m, sun_N);

    adcs::AttitudeReference ref = refAt(0), ref_next = refAt(1);
    attitude::RigidBodyState st;
    st.q_BN = ref.q_RN;
    st.omega_BN_B = ref.omega_RN_R;
    st.h_wheels_B = -(J * st.omega_BN_B);  // total momentum zero
    double sum2 = 0.0;
    std::size_t within = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Instant t = fl.start + Duration::seconds(static_cast<double>(k) * T);
      const SatelliteGeometry g = geo.at(t);
      // metric on the true attitude
      const Eigen::VectorXd w_true = wheels.speeds(st.h_wheels_B);
      fl.max_wheel_speed_radps = std::max(fl.max_wheel_speed_radps, w_true.cwiseAbs().maxCoeff());
      fl.max_attitude_error_rad = std::max(fl.max_attitude_error_rad, attitude::errorAngle(st.q_BN, ref.q_RN));
      if (!(t < f.image_start) && !(t > f.image_end)) {
        const Eigen::Vector3d b_N = st.q_BN.conjugate() * boresight_B;
        const double e = std::acos(std::clamp(b_N.dot(geo.lineOfSight(g, site)), -1.0, 1.0));
        if (fl.window_samples == 0) fl.error_at_image_start_rad = e;
        ++fl.window_samples;
        within += e <= cfg.tolerance_rad;
        sum2 += e * e;
        fl.max_error_rad = std::max(fl.max_error_rad, e);
      }
      if (k + 1 == n) break;
      // sensors
      const attitude::Quaternion q_m = attitude::applyError(st.q_BN, rng.vec(cfg.star_tracker_sigma_rad));
      const Eigen::Vector3d w_m = st.omega_BN_B + rng.vec(cfg.gyro_sigma_radps);
      Eigen::VectorXd ws_m = w_true;
      for (int i = 0; i < nw; ++i) ws_m[i] += cfg.wheel_speed_sigma_radps * rng();
      // control
      adcs::AttitudeReference r = ref;
      r.alpha_RN_R = (ref_next.omega_RN_R - ref.omega_RN_R) / T;
      const adcs::TrackingOutput u = ctrl.step(q_m, w_m, wheels.momentum(ws_m), r, T);
      Eigen::VectorXd i_cmd = wheels.currents(-u.torque_B, ws_m, cfg.friction_compensation);
      for (int i = 0; i < nw; ++i) i_cmd[i] += cfg.current_noise_sigma_A * rng();
      const Eigen::VectorXd i_app = wheels.appliedCurrents(i_cmd, w_true);
      fl.max_current_A = std::max(fl.max_current_A, i_app.cwiseAbs().maxCoeff());
      fl.limited_samples += (i_app - i_cmd).cwiseAbs().maxCoeff() > 1e-12;
      // plant over the period
      const Eigen::Vector3d B_N = g.itrf_to_gcrs * dipoleFieldItrf(g.r_itrf_m);
      const Eigen::Vector3d s_N = (sun_N - g.r_gcrs_m).normalized();
      const double sun_au = (sun_N - g.r_gcrs_m).norm() / kAu;
      const double rho = cfg.aerodynamic ? adcs::valladoDensity(g.r_gcrs_m.norm() - kEarthRadius) : 0.0;
      const attitude::TorqueFunction torques = [&](double, const attitude::RigidBodyState& x) {
        attitude::BodyTorques tq;
        tq.tau_wheels_B = wheels.netTorque(i_cmd, wheels.speeds(x.h_wheels_B));
        if (cfg.gravity_gradient) tq.tau_ext_B += attitude::gravityGradientTorque(J, x.q_BN, g.r_gcrs_m, kMu);
        if (cfg.aerodynamic) tq.tau_ext_B += adcs::aerodynamicTorque(rho, cfg.aero, x.q_BN * g.v_gcrs_mps);
        if (cfg.solar_pressure) tq.tau_ext_B += adcs::solarRadiationTorque(cfg.srp, x.q_BN * s_N, sunlit, sun_au);
        if (!cfg.residual_dipole_B.isZero()) tq.tau_ext_B += adcs::residualDipoleTorque(cfg.residual_dipole_B, x.q_BN * B_N);
        return tq;
      };
      for (int j = 0; j < cfg.substeps; ++j) st = body.step(st, j * h, h, torques);
      ++res.steps;
      ref = ref_next;
      if (k + 2 < n) ref_next = refAt(k + 2);
    }
    fl.within_fraction = fl.window_samples ? static_cast<double>(within) / static_cast<double>(fl.window_samples) : 0.0;
    fl.rms_error_rad = fl.window_samples ? std::sqrt(sum2 / static_cast<double>(fl.window_samples)) : 0.0;
    res.worst_within_fraction = std::min(res.worst_within_fraction, fl.within_fraction);
    res.worst_max_error_rad = std::max(res.worst_max_error_rad, fl.max_error_rad);
    res.flights.push_back(fl);
  }
  return res;
}

}  // namespace ogns::imaging
