#include "core/adcs/adcs_simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "core/adcs/dipole_estimator.h"
#include "core/attitude/rigid_body.h"
#include "core/error.h"
#include "core/orbit/exponential_atmosphere.h"

namespace ogns::adcs {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEarthRadius = 6378137.0;  // height = |r| - R_e (spherical Earth) [m]
constexpr double kMu = 3.986004415e14;

[[noreturn]] void bad(const char* field, const std::string& msg, const std::string& expected, const std::string& got) {
  throw Error(ErrorCode::kInvalidArgument, "ADCS scenario: " + msg, {.field = field, .expected = expected, .got = got});
}

double nadirError(const attitude::Quaternion& q_BN, const Eigen::Vector3d& r_N) {
  const Eigen::Vector3d z_N = q_BN.conjugate() * Eigen::Vector3d::UnitZ();
  const double c = std::clamp(z_N.dot(-r_N.normalized()), -1.0, 1.0);
  return std::acos(c);
}

// Reproducible N(0, 1) deviates for the simulated sensors, one stream per
// noise process: std::mt19937_64 (its sequence is fixed by the C++ standard)
// seeded by the SplitMix64 finaliser (Steele, Lea & Flood 2014) of (seed,
// stream), Box-Muller (Box & Muller 1958) on 53-bit uniforms, both deviates
// used. (core/sim has the same scheme, but core/adcs sits below core/sim.)
class NormalStream {
 public:
  NormalStream(std::uint64_t seed, std::uint64_t stream) : eng_(mix(mix(seed) ^ (stream * 0x9E3779B97F4A7C15ULL))) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

 private:
  static std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
  }
  double uniform() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 eng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace

double valladoDensity(double height_m) {
  static const orbit::ExponentialAtmosphere atm = orbit::ExponentialAtmosphere::vallado();
  return atm.density(height_m);
}

std::vector<attitude::ReferenceVectors> interpolateEnvironment(const std::vector<attitude::ReferenceVectors>& c,
                                                               int factor) {
  if (factor < 1) bad("factor", "interpolation factor must be >= 1", ">= 1", std::to_string(factor));
  if (c.size() < 2) bad("environment", "needs at least two samples", ">= 2", std::to_string(c.size()));
  std::vector<attitude::ReferenceVectors> out;
  out.reserve((c.size() - 1) * static_cast<std::size_t>(factor) + 1);
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    const auto& a = c[k];
    const auto& b = c[k + 1];
    const double span = (b.t - a.t).toSeconds();
    for (int j = 0; j < factor; ++j) {
      const double f = static_cast<double>(j) / factor;
      attitude::ReferenceVectors e;
      e.t = a.t + Duration::seconds(f * span);
      e.r_N = (1.0 - f) * a.r_N + f * b.r_N;
      e.v_N = (1.0 - f) * a.v_N + f * b.v_N;
      e.B_N = (1.0 - f) * a.B_N + f * b.B_N;
      e.s_sun_N = ((1.0 - f) * a.s_sun_N + f * b.s_sun_N).normalized();
      e.sunlit_fraction = (1.0 - f) * a.sunlit_fraction + f * b.sunlit_fraction;
      e.sun_distance_m = (1.0 - f) * a.sun_distance_m + f * b.sun_distance_m;
      out.push_back(e);
    }
  }
  out.push_back(c.back());
  return out;
}

AdcsResult simulateAdcs(const AdcsScenario& sc, const std::vector<attitude::ReferenceVectors>& env,
                        double orbital_period_s, DensityFunction density) {
  const double T = sc.control_period_s;
  if (!(T > 0.0) || T > 60.0) bad("control_period_s", "the control period must be in (0, 60] s", "(0, 60]", std::to_string(T));
  if (sc.substeps < 1 || sc.substeps > 1000) bad("substeps", "RK4 steps per period out of range", "1..1000", std::to_string(sc.substeps));
  if (env.size() < 2) bad("environment", "needs at least two samples", ">= 2", std::to_string(env.size()));
  if (!(orbital_period_s > 0.0)) bad("orbital_period_s", "must be > 0", "> 0", std::to_string(orbital_period_s));
  if (sc.aerodynamic && density == nullptr) bad("aerodynamic", "needs a density function", "non-null", "null");

  const attitude::RigidBody body(sc.inertia_B);
  const Magnetorquers mtq(sc.magnetorquers);
  const double m_max = sc.magnetorquers.max_dipole_Am2;
  attitude::RigidBodyState st;
  st.q_BN = sc.q0_BN.normalized();
  st.omega_BN_B = sc.omega0_BN_B;

  AdcsResult res;
  AdcsSummary& sum = res.summary;
  res.samples.reserve(env.size());
  const double ke0 = body.kineticEnergy(st);
  bool pointing = sc.start_in_pointing;
  Eigen::Vector3d m_hat = sc.dipole_compensation_B;  // residual-dipole estimate [A m^2]
  Eigen::Vector3d B_prev_B = st.q_BN * env[0].B_N;
  double energy = 0.0, energy_after = 0.0, peak = 0.0;
  std::size_t n_after = 0, in20 = 0, in10 = 0, in5 = 0;
  double t_after = 0.0;
  const double h = T / sc.substeps;
  const bool ls_on = sc.control && sc.dipole_estimator == DipoleEstimatorKind::kLeastSquares;
  ResidualDipoleLsEstimator ls(sc.inertia_B, std::max(1, sc.dipole_ls_window_periods), sc.dipole_ls_torque_bias,
                               sc.dipole_ls_forgetting);
  Eigen::Vector3d w_prev = Eigen::Vector3d::Zero(), gg_prev = Eigen::Vector3d::Zero(), m_c_prev = Eigen::Vector3d::Zero();

  // Sensors and the MEKF (estimator kMekf).
  const bool mekf_on = sc.estimator == AttitudeEstimatorKind::kMekf;
  std::optional<attitude::MekfSequential> mekf;
  const AdcsSensors& sen = sc.sensors;
  NormalStream rng_gyro(sen.seed, 1), rng_bias(sen.seed, 2), rng_mag(sen.seed, 3);
  std::vector<NormalStream> rng_css;
  const attitude::GyroDiscreteNoise gyro_noise = attitude::gyroDiscreteNoise(sen.gyro, T);
  Eigen::Vector3d beta = sen.gyro.bias0_B;
  if (mekf_on) {
    mekf.emplace(sc.mekf ? *sc.mekf : attitude::MekfConfig::fromSensorModels(sen.css, sen.magnetometer, sen.gyro));
    for (std::size_t j = 0; j < sen.css.size(); ++j) rng_css.emplace_back(sen.seed, 100 + j);
    sum.estimator = "MEKF in the loop (core/attitude/mekf.h, sequential) on simulated magnetometer, gyro and " +
                    std::to_string(sen.css.size()) + " coarse sun sensors";
    sum.estimator_valid_from_s = -1.0;
  }
  auto normal3 = [](NormalStream& g) {
    const double a = g(), b = g(), c = g();
    return Eigen::Vector3d(a, b, c);
  };
  double est_err2 = 0.0, est_err_max = 0.0;

  for (std::size_t k = 0; k < env.size(); ++k) {
    const double t = static_cast<double>(k) * T;
    const attitude::ReferenceVectors& e = env[k];
    const attitude::Quaternion q_ON = lvlhAttitude(e.r_N, e.v_N);
    const Eigen::Vector3d w_ON_N = lvlhRateN(e.r_N, e.v_N);
    const Eigen::Vector3d w_BO_B = st.omega_BN_B - st.q_BN * w_ON_N;
    const attitude::Quaternion q_BO = st.q_BN * q_ON.conjugate();
    const Eigen::Vector3d B_B = st.q_BN * e.B_N;  // truth field in B

    // --- sensors and estimator: what the flight code sees ---------------------
    Eigen::Vector3d B_c = B_B, w_hat = st.omega_BN_B;  // field [T], rate omega_BN_B [rad/s]
    Eigen::Vector3d w_gyro = st.omega_BN_B;             // the rate the dipole regression differences [rad/s]
    attitude::Quaternion q_hat = st.q_BN;
    bool att_ok = true;
    if (mekf_on) {
      attitude::TelemetrySample ts;
      ts.t = e.t;
      const Eigen::Vector3d beta1 = beta + gyro_noise.bias_step_sigma * normal3(rng_bias);
      ts.omega_meas_B = Eigen::Vector3d(sen.gyro.G * st.omega_BN_B + 0.5 * (beta + beta1) +
                                        gyro_noise.rate_sigma * normal3(rng_gyro));
      beta = beta1;
      ts.B_meas_B = Eigen::Vector3d(sen.magnetometer.G * B_B + sen.magnetometer.bias_B +
                                    sen.magnetometer.noise_sigma_T * normal3(rng_mag));
      const Eigen::Vector3d s_B = st.q_BN * e.s_sun_N;
      for (std::size_t j = 0; j < sen.css.size(); ++j)
        ts.css.emplace_back(attitude::cssReading(sen.css[j], s_B, e.sunlit_fraction, 0.0, rng_css[j]()));
      const attitude::AttitudeEstimate& a = mekf->step(ts, e);
      B_c = *ts.B_meas_B;
      att_ok = a.valid;
      q_hat = a.q_BN;
      w_hat = (a.valid && a.omega_B) ? *a.omega_B : *ts.omega_meas_B;
      // The regression takes the raw gyro: its bias drifts by ~1e-6 rad/s
      // over a window, while the filter's bias estimate moves by far more
      // while it converges, which would enter J dOmega directly.
      w_gyro = *ts.omega_meas_B;
      if (att_ok && sum.estimator_valid_from_s < 0.0) sum.estimator_valid_from_s = t;
    }
    const double est_err = att_ok ? attitude::errorAngle(st.q_BN, q_hat) : 0.0;
    const Eigen::Vector3d w_BO_hat = att_ok ? Eigen::Vector3d(w_hat - q_hat * w_ON_N) : w_hat;
    const attitude::Quaternion q_BO_hat = q_hat * q_ON.conjugate();

    // Least-squares dipole regression over the period that just ended.
    const Eigen::Vector3d gg_now = (ls_on && sc.gravity_gradient && att_ok)
                                       ? attitude::gravityGradientTorque(sc.inertia_B, q_hat, e.r_N, kMu)
                                       : Eigen::Vector3d::Zero();
    if (ls_on && k > 0) ls.addPeriod(T, w_prev, w_gyro, B_prev_B, B_c, m_c_prev, gg_prev, gg_now);
    w_prev = w_gyro;
    gg_prev = gg_now;
    const bool ls_use = ls_on && t >= sc.dipole_ls_warmup_s;

    if (sum.detumble_time_s < 0.0 && w_BO_B.norm() < sc.detumbled_rate_radps) {
      sum.detumble_time_s = t;
      sum.detumble_energy_J = energy;
    }
    if (!pointing && sc.pointing && w_BO_hat.norm() < sc.pointing_switch_rate_radps) pointing = true;
    if (pointing && sum.switch_time_s < 0.0) sum.switch_time_s = t;

    Eigen::Vector3d m_req = Eigen::Vector3d::Zero();
    Eigen::Vector3d tau_ideal = Eigen::Vector3d::Zero();
    if (sc.control) {
      const Eigen::Vector3d w_fb = sc.pd_damp_inertial_rate ? w_hat : w_BO_hat;
      Eigen::Vector3d tau_d = Eigen::Vector3d::Zero();
      if (pointing && !att_ok) {
        tau_d = -sc.pd_gains.k_w * w_hat;  // no attitude yet: damp the measured rate
      } else if (pointing && sc.pd_nadir_only) {
        const Eigen::Vector3d n_B = q_hat * (-e.r_N.normalized());
        Eigen::Vector3d w = w_fb;
        w.z() *= sc.pd_nadir_yaw_damping;
        Eigen::Vector3d err = 0.5 * Eigen::Vector3d::UnitZ().cross(n_B);
        const double sn = 2.0 * err.norm();
        if (sc.pd_nadir_angle_error && sn > 1e-12) err *= std::atan2(sn, n_B.z()) / sn;
        tau_d = sc.pd_gains.k_e * err - sc.pd_gains.k_w * w;
      } else if (pointing) {
        tau_d = quaternionPdTorque(q_BO_hat, w_fb, sc.pd_gains);
      }
      if (pointing && ls_use) tau_d -= ls.torqueBias();
      if (pointing && sc.ideal_torque_pointing) {
        tau_ideal = tau_d;
      } else if (pointing) {
        const double b2 = B_c.squaredNorm();
        m_req = b2 > 0.0 ? Eigen::Vector3d(B_c.cross(tau_d) / b2) : Eigen::Vector3d::Zero();
      } else {
        const Eigen::Vector3d dB = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d((B_c - B_prev_B) / T);
        switch (sc.detumble_law) {
          case DetumbleLaw::kBdot: m_req = bdotDipole(dB, sc.detumble_gains.bdot_gain, m_max); break;
          case DetumbleLaw::kBangBangBdot:
            m_req = sc.detumble_gains.bangbang_normalized
                        ? bangBangBdotDipoleNormalized(dB, sc.detumble_gains.bangbang_duty, m_max)
                        : bangBangBdotDipole(dB, sc.detumble_gains.bangbang_duty, m_max);
            break;
          case DetumbleLaw::kGyroFeedback: m_req = gyroFeedbackDipole(w_hat, B_c, sc.detumble_gains.gyro_gain, m_max); break;
        }
      }
    }
    B_prev_B = B_c;
    if (sc.control && !(pointing && sc.ideal_torque_pointing)) {
      if (ls_on) {
        if (ls_use) m_hat = ls.dipole();
        m_req -= m_hat;
      } else {
        if (pointing && sc.dipole_estimator_time_s > 0.0) m_hat -= (T / sc.dipole_estimator_time_s) * m_req;
        m_req -= (pointing && sc.dipole_estimator_time_s > 0.0) ? m_hat : sc.dipole_compensation_B;
      }
    }
    const MagnetorquerCommand cmd = mtq.command(m_req);
    m_c_prev = cmd.dipole_Am2;

    AdcsSample s;
    s.t_s = t;
    s.q_BN = attitude::canonical(st.q_BN);
    s.omega_BN_B = st.omega_BN_B;
    s.omega_BO_B = w_BO_B;
    s.nadir_error_rad = nadirError(st.q_BN, e.r_N);
    s.attitude_error_rad = attitude::errorAngle(q_BO, attitude::Quaternion::Identity());
    s.duty = cmd.duty;
    s.power_W = cmd.power_W;
    s.pointing_mode = pointing;
    s.estimate_valid = att_ok;
    s.estimate_error_rad = est_err;
    res.samples.push_back(s);

    if (k + 1 == env.size()) break;
    energy += cmd.power_W * T;
    peak = std::max(peak, cmd.power_W);
    if (t >= orbital_period_s) {
      energy_after += cmd.power_W * T;
      t_after += T;
      ++n_after;
      const double deg = s.nadir_error_rad * 180.0 / kPi;
      in20 += deg < 20.0;
      in10 += deg < 10.0;
      in5 += deg < 5.0;
      est_err2 += est_err * est_err;
      est_err_max = std::max(est_err_max, est_err);
    }

    // --- dynamics over the period -------------------------------------------
    const attitude::ReferenceVectors& e1 = env[k + 1];
    const Eigen::Vector3d m_c = cmd.dipole_Am2;
    const attitude::TorqueFunction torques = [&](double ts, const attitude::RigidBodyState& x) {
      const double f = (ts - t) / T;
      const Eigen::Vector3d r = (1.0 - f) * e.r_N + f * e1.r_N;
      const Eigen::Vector3d v = (1.0 - f) * e.v_N + f * e1.v_N;
      const Eigen::Vector3d Bb = x.q_BN * ((1.0 - f) * e.B_N + f * e1.B_N);
      attitude::BodyTorques tq;
      tq.tau_ext_B = m_c.cross(Bb) + tau_ideal;
      if (sc.gravity_gradient) tq.tau_ext_B += attitude::gravityGradientTorque(sc.inertia_B, x.q_BN, r, kMu);
      if (!sc.residual_dipole_B.isZero()) tq.tau_ext_B += residualDipoleTorque(sc.residual_dipole_B, Bb);
      if (sc.aerodynamic) {
        const double rho = density(r.norm() - kEarthRadius);
        tq.tau_ext_B += sc.aero.moving_cp_eq312a
                            ? aerodynamicTorqueAt(rho, sc.aero.drag_area_m2, movingCentreOfPressure(sc.aero, x.omega_BN_B, ts),
                                                  x.q_BN * v)
                            : aerodynamicTorque(rho, sc.aero, x.q_BN * v);
      }
      if (sc.solar_pressure)
        tq.tau_ext_B += solarRadiationTorque(sc.srp, x.q_BN * e.s_sun_N, e.sunlit_fraction, e.sun_distance_m / 1.495978707e11);
      return tq;
    };
    auto control_power = [&](double ts, const attitude::RigidBodyState& x) {
      const double f = (ts - t) / T;
      const Eigen::Vector3d Bb = x.q_BN * ((1.0 - f) * e.B_N + f * e1.B_N);
      return m_c.cross(Bb).dot(x.omega_BN_B);
    };
    double p0 = control_power(t, st);
    for (int j = 0; j < sc.substeps; ++j) {
      const double tj = t + j * h;
      st = body.step(st, tj, h, torques);
      const double p1 = control_power(tj + h, st);
      sum.control_work_J += 0.5 * (p0 + p1) * h;
      p0 = p1;
    }
  }
  const double span = static_cast<double>(env.size() - 1) * T;
  sum.total_energy_J = energy;
  sum.mean_power_W = energy / span;
  sum.peak_power_W = peak;
  if (n_after > 0) {
    const double n = static_cast<double>(n_after);
    sum.mean_power_after_first_orbit_W = energy_after / t_after;
    sum.within20_after_first_orbit = static_cast<double>(in20) / n;
    sum.within10_after_first_orbit = static_cast<double>(in10) / n;
    sum.within5_after_first_orbit = static_cast<double>(in5) / n;
    sum.estimate_error_rms_after_first_orbit_rad = std::sqrt(est_err2 / n);
    sum.estimate_error_max_after_first_orbit_rad = est_err_max;
  }
  sum.kinetic_energy_change_J = body.kineticEnergy(st) - ke0;
  sum.dipole_estimate_B = ls_on ? ls.dipole() : m_hat;
  if (ls_on) sum.torque_bias_estimate_B = ls.torqueBias();
  if (mekf) sum.estimator_counts = mekf->totals();
  return res;
}

}  // namespace ogns::adcs
