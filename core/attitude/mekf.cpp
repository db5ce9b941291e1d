#include "core/attitude/mekf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/LU>

#include "core/attitude/filter_initialization.h"
#include "core/attitude/gyro_error_propagation.h"
#include "core/attitude/mekf_covariance_step.h"
#include "core/attitude/sequential_estimate.h"
#include "core/attitude/sun_vector_estimate.h"
#include "core/error.h"

namespace ogns::attitude {

MekfConfig MekfConfig::fromSensorModels(const std::vector<CoarseSunSensor>& css, const MagnetometerModel& mag,
                                        const GyroModel& gyro) {
  MekfConfig c;
  c.css = css;
  c.mag_sigma_T = mag.noise_sigma_T;
  c.sigma_arw = gyro.sigma_arw;
  c.sigma_rrw = gyro.sigma_rrw;
  return c;
}

MekfConfig MekfConfig::seed001Preset(const std::vector<CoarseSunSensor>& css) {
  MekfConfig c;
  c.css = css;
  c.mag_use = MagnetometerUse::kDirection;
  c.mag_direction_sigma = std::sqrt(5.5e-3);  // R1 = 5.5e-3 I (Table 7.8)
  c.css_use = CssUse::kSeed001SunVector;
  c.css_vector_R = Eigen::Vector3d(0.16, 0.16, 0.45).asDiagonal();  // R2 (Table 7.8)
  c.sigma_arw = 0.003;
  c.sigma_rrw = 3.17e-5;
  c.gating = false;       // the thesis gates nothing
  c.max_iterations = 1;   // plain EKF update (Eqs. 5.69-5.70)
  return c;
}

namespace {

// A CSS counts as lit (for the single-frame start and the seed vector) above
// half its field-of-view-edge output or three noise sigmas, whichever is larger.
double cssLitThreshold(const CoarseSunSensor& c) {
  return std::max(3.0 * c.noise_sigma, 0.5 * c.scale * std::max(0.0, std::cos(c.fov_half_angle_rad)));
}

// Seed 001 Eq. 4.14 (sun_vector_estimate.h sunVectorFaceSum) over the faces
// above the lit threshold.
std::optional<Eigen::Vector3d> seed001SunVector(const std::vector<CoarseSunSensor>& css,
                                                const std::vector<std::optional<double>>& y) {
  std::vector<std::optional<double>> lit(css.size());
  for (std::size_t j = 0; j < css.size() && j < y.size(); ++j) {
    if (y[j] && *y[j] > cssLitThreshold(css[j])) lit[j] = y[j];
  }
  const SunVectorEstimate s = sunVectorFaceSum(css, lit);
  if (!s.valid) return std::nullopt;
  return s.s_B;
}

template <int N>
class Filter {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  explicit Filter(const MekfConfig& cfg) : cfg_(cfg) {
    scale_.fill(1.0);
    for (std::size_t j = 0; j < cfg.css.size() && j < scale_.size(); ++j) scale_[j] = cfg.css[j].scale;
    for (const CoarseSunSensor& c : cfg.css) {
      cos_inside_.push_back(std::cos(std::max(0.0, c.fov_half_angle_rad - cfg.css_fov_margin_rad)));
    }
  }

  bool initialised() const { return init_; }

  // Start from q0 (given or single-frame); returns false when not possible yet.
  bool tryInitialise(const TelemetrySample& s, const ReferenceVectors& r) {
    Quaternion q0;
    if (cfg_.q0_BN) {
      q0 = cfg_.q0_BN->normalized();
    } else {
      if (!s.B_meas_B || !(r.B_N.norm() > 0.0)) return false;
      std::vector<Eigen::Vector3d> b{*s.B_meas_B}, rr{r.B_N};
      const double sig_mag = std::sqrt(cfg_.mag_sigma_T * cfg_.mag_sigma_T +
                                       cfg_.mag_model_sigma_T * cfg_.mag_model_sigma_T) /
                             r.B_N.norm();
      std::vector<double> w{1.0 / std::max(sig_mag * sig_mag, 1e-12)};
      if (s.s_fss_B) {
        b.push_back(*s.s_fss_B);
        w.push_back(1.0 / std::max(cfg_.fss_sigma_rad * cfg_.fss_sigma_rad, 1e-12));
      } else {
        const auto sun = lsmnSunVector(cfg_.css, s.css, minThreshold());
        if (!sun || sun->lit < 2 || r.sunlit_fraction < 0.5) return false;
        b.push_back(sun->s_B);
        // Noise-free LS-MN error with two lit faces is up to ~45 deg (seed 002 Fig. 8).
        const double sig = sun->lit >= 3 ? 0.05 : 0.5;
        w.push_back(1.0 / (sig * sig));
      }
      rr.push_back(r.s_sun_N);
      const auto q = wahbaSvd(b, rr, w);
      if (!q) return false;
      q0 = *q;
    }
    q_ = q0;
    P_.setZero();
    P_.template topLeftCorner<3, 3>() = sq(cfg_.P0_att_sigma_rad) * Eigen::Matrix3d::Identity();
    if (cfg_.rate_source == RateSource::kGyro) {
      e_ = cfg_.bias0_B;
      P_.template block<3, 3>(3, 3) = sq(cfg_.P0_bias_sigma) * Eigen::Matrix3d::Identity();
    } else {
      e_ = cfg_.omega0_B;
      P_.template block<3, 3>(3, 3) = sq(cfg_.P0_rate_sigma) * Eigen::Matrix3d::Identity();
    }
    for (int j = 6; j < N; ++j) {
      const bool used = static_cast<std::size_t>(j - 6) < cfg_.css.size();
      P_(j, j) = used ? sq(cfg_.css_scale_sigma0) : 1.0;  // unused slots: decoupled, never touched
    }
    init_ = true;
    return true;
  }

  // Propagate over dt with the gyro of the previous sample (held).
  const Eigen::Vector3d& propagate(double dt) {
    Eigen::Vector3d w_hat;
    double sv, su, sign;
    if (cfg_.rate_source == RateSource::kGyro) {
      w_hat = last_gyro_ - e_;
      sv = cfg_.sigma_arw;
      su = cfg_.sigma_rrw;
      sign = 1.0;
    } else {
      w_hat = e_;
      sv = cfg_.sigma_att_rw;
      su = cfg_.sigma_rate_rw;
      sign = -1.0;
    }
    q_ = attitude::propagate(q_, w_hat, dt);
    const ErrorStepMatrices m = errorStepMatrices(w_hat, dt, sv, su, sign);
    propagateCovariance<N>(P_, m, cfg_.css_scale_rw, dt);
    w_hat_ = w_hat;
    return w_hat_;
  }

  void setGyro(const std::optional<Eigen::Vector3d>& g) {
    if (g) last_gyro_ = *g;
  }

  void updateAll(const TelemetrySample& s, const ReferenceVectors& r, MeasurementCounters& c) {
    if (s.B_meas_B && r.B_N.norm() > 0.0) updateMag(*s.B_meas_B, r.B_N, c);
    if (cfg_.css_use == CssUse::kScalarCurrents) {
      const Eigen::Vector3d s_N = r.s_sun_N.normalized();
      for (std::size_t j = 0; j < s.css.size() && j < cfg_.css.size(); ++j) {
        if (s.css[j]) updateCss(j, *s.css[j], s_N, r.sunlit_fraction, c);
      }
    } else if (cfg_.css_use == CssUse::kSeed001SunVector && !s.css.empty()) {
      const auto v = seed001SunVector(cfg_.css, s.css);
      if (v) {
        vectorUpdate(*v, r.s_sun_N.normalized(), cfg_.css_vector_R) ? ++c.css_used : ++c.css_rejected;
      }
    }
    if (s.s_fss_B && s.s_fss_B->norm() > 0.0) {
      const Eigen::Matrix3d R = sq(cfg_.fss_sigma_rad) * Eigen::Matrix3d::Identity();
      vectorUpdate(s.s_fss_B->normalized(), r.s_sun_N.normalized(), R) ? ++c.fss_used : ++c.fss_rejected;
    }
  }

  void estimate(const TelemetrySample& s, AttitudeEstimate& a) const {
    a.t = s.t;
    a.valid = init_;
    a.q_BN = canonical(q_);
    a.P_att = P_.template topLeftCorner<3, 3>();
    a.P_bias = P_.template block<3, 3>(3, 3);
    if (cfg_.rate_source == RateSource::kGyro) {
      a.bias_B = e_;
      if (s.omega_meas_B) a.omega_B = *s.omega_meas_B - e_;
    } else {
      a.omega_B = e_;
    }
  }

  const Quaternion& q() const { return q_; }
  const Eigen::Vector3d& e() const { return e_; }
  const Mat& P() const { return P_; }
  double scale(std::size_t j) const { return scale_[j]; }

 private:
  static double sq(double v) { return v * v; }

 public:
  // P := (P + P^T) / 2 in place (the same numbers as the expression: + commutes).
  static void symmetrise(Mat& P) {
    for (int j = 1; j < N; ++j) {
      for (int i = 0; i < j; ++i) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
    }
  }

 private:

  double minThreshold() const {
    double t = 0.0;
    for (const auto& c : cfg_.css) t = std::max(t, cssLitThreshold(c));
    return t;
  }

  void updateMag(const Eigen::Vector3d& B_meas_B, const Eigen::Vector3d& B_N, MeasurementCounters& c) {
    const double var = sq(cfg_.mag_sigma_T) + sq(cfg_.mag_model_sigma_T);
    bool ok;
    if (cfg_.mag_use == MagnetometerUse::kField) {
      // The magnitude is attitude-free: a 1-dof test on |B_meas| - |B_N|
      // catches saturated or corrupted samples and a wrong field model.
      const double dm = B_meas_B.norm() - B_N.norm();
      if (gateOn() && dm * dm > cfg_.gate_chi2_1 * var) {
        ++c.mag_rejected;
        return;
      }
      ok = vectorUpdate(B_meas_B, B_N, var * Eigen::Matrix3d::Identity());
    } else {
      const double sig = cfg_.mag_direction_sigma > 0.0 ? cfg_.mag_direction_sigma : std::sqrt(var) / B_N.norm();
      ok = vectorUpdate(B_meas_B.normalized(), B_N.normalized(), sq(sig) * Eigen::Matrix3d::Identity());
    }
    ok ? ++c.mag_used : ++c.mag_rejected;
  }

  // s_N: unit Sun vector (GCRS), f: sunlit fraction.
  void updateCss(std::size_t j, double y, const Eigen::Vector3d& s_N, double f, MeasurementCounters& c) {
    const CoarseSunSensor& css = cfg_.css[j];
    const double cos_in = cos_inside_[j];  // cos(field-of-view half angle - margin)
    const double sc0 = cfg_.estimate_css_scale ? scale_[j] : css.scale;
    // Use only well inside the field of view (predicted and measured) and in full Sun.
    if (f < cfg_.css_min_sunlit_fraction || y <= sc0 * f * cos_in) {
      ++c.css_skipped;
      return;
    }
    const Eigen::Vector3d s_B0 = dcm(q_) * s_N;
    if (css.n_B.dot(s_B0) <= cos_in) {
      ++c.css_skipped;
      return;
    }
    const bool est = cfg_.estimate_css_scale && N > 6;
    auto measure = [&](const Quaternion& q, const std::array<double, 6>& scale, bool at_estimate,
                       Eigen::Matrix<double, 1, 1>& nu, Jacobian<1>& H) {
      const Eigen::Vector3d s_B = at_estimate ? s_B0 : Eigen::Vector3d(dcm(q) * s_N);
      const double cosang = css.n_B.dot(s_B);
      const double sc = est ? scale[j] : css.scale;
      H.att = (sc * f) * s_B.cross(css.n_B).transpose();
      if (est) {
        H.extra_col = 6 + static_cast<int>(j);
        H.extra(0) = cosang * f;
      }
      nu(0) = y - sc * cosang * f;
    };
    const double sigma = std::max(css.noise_sigma, cfg_.css_sigma_floor);
    Eigen::Matrix<double, 1, 1> R;
    R(0, 0) = sq(sigma) + sq(cfg_.css_model_sigma);
    update<1>(measure, R, cfg_.gate_chi2_1) ? ++c.css_used : ++c.css_rejected;
  }

  // A body-vector measurement y of the reference r_N (predicted h = dcm r_N).
  // Only the innovation across h carries attitude: along h, H = -[h x] is
  // blind and the innovation is the second-order (1 - cos angle) |h| (and, for
  // a full field, the magnitude error), which would make a chi-square gate
  // reject good updates after a large initial error. So the innovation is
  // projected across h and gated with 2 dof.
  bool vectorUpdate(const Eigen::Vector3d& y, const Eigen::Vector3d& r_N, const Eigen::Matrix3d& R) {
    auto measure = [&](const Quaternion& q, const std::array<double, 6>&, bool, Eigen::Matrix<double, 3, 1>& nu,
                       Jacobian<3>& H) {
      const Eigen::Vector3d h = dcm(q) * r_N;
      H.att = -skew(h);
      const Eigen::Vector3d u = h.normalized();
      nu = (y - h) - u * u.dot(y - h);
    };
    return update<3>(measure, R, cfg_.gate_chi2_2);
  }

  bool gateOn() const {
    return cfg_.gating && P_.template topLeftCorner<3, 3>().trace() < sq(cfg_.gate_engage_sigma_rad);
  }

  // H = [att, 0] with at most one more nonzero column (a CSS scale state):
  // the products below skip the zero columns (the same sums, without the
  // exact zero terms).
  template <int M>
  struct Jacobian {
    Eigen::Matrix<double, M, 3> att;         // d h / d delta_theta
    int extra_col = -1;                      // index of the other nonzero column, -1: none
    Eigen::Matrix<double, M, 1> extra = Eigen::Matrix<double, M, 1>::Zero();
  };

  // X H^T for an N x N X.
  template <int M>
  static Eigen::Matrix<double, N, M> timesHt(const Mat& X, const Jacobian<M>& H) {
    Eigen::Matrix<double, N, M> out = X.template leftCols<3>() * H.att.transpose();
    if (H.extra_col >= 0) out += X.col(H.extra_col) * H.extra.transpose();
    return out;
  }

  // H Y for an N x K Y.
  template <int M, int K>
  static Eigen::Matrix<double, M, K> hTimes(const Jacobian<M>& H, const Eigen::Matrix<double, N, K>& Y) {
    Eigen::Matrix<double, M, K> out = H.att * Y.template topRows<3>();
    if (H.extra_col >= 0) out += H.extra * Y.row(H.extra_col);
    return out;
  }

  template <int M>
  static Eigen::Matrix<double, M, M> inverseOf(const Eigen::Matrix<double, M, M>& S) {
    if constexpr (M == 1) {
      return Eigen::Matrix<double, 1, 1>(1.0 / S(0, 0));
    } else {
      return S.inverse();
    }
  }

  // Kalman update with the Joseph form, P+ = (I - K H) P (I - K H)^T + K R K^T,
  // computed as A = P - K (P H^T)^T, P+ = A + (K R - A H^T) K^T (O(N^2 M)).
  // When the attitude correction exceeds iterate_above_rad the update is
  // iterated (iterated EKF, Bell & Cathey 1993): relinearise at the new
  // estimate, dx_i+1 = K_i (y - h(x_i) + H_i dx_i), until it settles.
  template <int M, class Measure>
  bool update(const Measure& measure, const Eigen::Matrix<double, M, M>& R, double gate) {
    Eigen::Matrix<double, M, 1> nu;
    Jacobian<M> H;
    measure(q_, scale_, true, nu, H);
    Eigen::Matrix<double, N, M> PHt = timesHt<M>(P_, H);
    Eigen::Matrix<double, M, M> Sinv = inverseOf<M>(hTimes<M, M>(H, PHt) + R);
    const double d2 = nu.dot(Sinv * nu);
    if (!std::isfinite(d2) || (gateOn() && d2 > gate)) return false;
    Eigen::Matrix<double, N, M> K = PHt * Sinv;
    Vec dx = K * nu;
    if (cfg_.max_iterations > 1 && dx.template head<3>().norm() > cfg_.iterate_above_rad) {
      for (int it = 1; it < cfg_.max_iterations; ++it) {
        const Quaternion qi = applyError(q_, dx.template head<3>());
        std::array<double, 6> si = scale_;
        for (int j = 6; j < N; ++j) si[static_cast<std::size_t>(j - 6)] += dx(j);
        measure(qi, si, false, nu, H);
        PHt = timesHt<M>(P_, H);
        Sinv = inverseOf<M>(hTimes<M, M>(H, PHt) + R);
        K = PHt * Sinv;
        const Vec dn = K * (nu + hTimes<M, 1>(H, dx));
        const double step = (dn - dx).template head<3>().norm();
        dx = dn;
        if (!(step > 1e-7)) break;
      }
      if (!dx.allFinite()) return false;
    }
    P_.noalias() -= K * PHt.transpose();  // A
    const Eigen::Matrix<double, N, M> KRmAHt = K * R - timesHt<M>(P_, H);
    P_.noalias() += KRmAHt * K.transpose();
    symmetrise(P_);
    q_ = applyError(q_, dx.template head<3>());
    e_ += dx.template segment<3>(3);
    for (int j = 6; j < N; ++j) scale_[static_cast<std::size_t>(j - 6)] += dx(j);
    return true;
  }

  const MekfConfig& cfg_;
  bool init_ = false;
  Quaternion q_ = Quaternion::Identity();
  Eigen::Vector3d e_ = Eigen::Vector3d::Zero();
  std::array<double, 6> scale_{};
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();
  Mat P_ = Mat::Identity();
  Eigen::Vector3d w_hat_ = Eigen::Vector3d::Zero();
  std::vector<double> cos_inside_;  // per CSS
};

template <int N>
void appendStore(MekfForwardStore& st, const Filter<N>& f, const Eigen::Vector3d& w_hat) {
  static constexpr auto kRest = mekfCovarianceRestPairs<N>();
  std::array<double, kRest.size()> rest;
  for (std::size_t k = 0; k < kRest.size(); ++k) rest[k] = f.P()(kRest[k].first, kRest[k].second);
  st.P_rest.insert(st.P_rest.end(), rest.begin(), rest.end());
  for (int j = 6; j < N; ++j) st.scale.push_back(f.scale(static_cast<std::size_t>(j - 6)));
  st.omega_hat.insert(st.omega_hat.end(), w_hat.data(), w_hat.data() + 3);
}

template <int N>
MekfResult run(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
               const MekfConfig& cfg) {
  MekfResult out;
  out.rate_source = cfg.rate_source;
  out.estimates.reserve(samples.size());
  out.first_valid = samples.size();
  Filter<N> f(cfg);
  MekfForwardStore& st = out.store;
  st.n = N;
  if (cfg.store_for_smoother) {
    const std::size_t m = samples.size();
    st.P_rest.reserve(m * kMekfCovarianceRest<N>);
    st.scale.reserve(m * (N - 6));
    st.omega_hat.reserve(m * 3);
    const bool gyro = cfg.rate_source == RateSource::kGyro;
    st.sigma_v = gyro ? cfg.sigma_arw : cfg.sigma_att_rw;
    st.sigma_u = gyro ? cfg.sigma_rrw : cfg.sigma_rate_rw;
    st.sign = gyro ? 1.0 : -1.0;
    st.scale_rw = cfg.css_scale_rw;
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TelemetrySample& s = samples[k];
    const ReferenceVectors& r = refs[k];
    MeasurementCounters c;
    if (!f.initialised()) {
      if (f.tryInitialise(s, r)) {
        out.first_valid = k;
        // A given q0 is independent of this sample: use its measurements.
        if (cfg.q0_BN) f.updateAll(s, r, c);
        if (cfg.store_for_smoother) appendStore(st, f, Eigen::Vector3d::Zero());
      }
    } else {
      const double dt = (s.t - samples[k - 1].t).toSeconds();
      const Eigen::Vector3d w_hat = f.propagate(dt);
      f.updateAll(s, r, c);
      if (cfg.store_for_smoother) appendStore(st, f, w_hat);
    }
    f.setGyro(s.omega_meas_B);
    AttitudeEstimate& a = out.estimates.emplace_back();
    f.estimate(s, a);
    a.counts = c;
    out.totals += c;
  }
  if (cfg.estimate_css_scale) {
    for (std::size_t j = 0; j < cfg.css.size(); ++j) out.css_scale.push_back(f.scale(j));
  }
  return out;
}

void checkInputs(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                 const MekfConfig& cfg) {
  checkSequentialInputs(samples, refs,
                        cfg.css_use == CssUse::kNone ? std::nullopt : std::optional<std::size_t>(cfg.css.size()), "MEKF");
  if (cfg.estimate_css_scale && cfg.css.size() > 6) {
    throw Error(ErrorCode::kInvalidArgument, "CSS scale estimation supports at most 6 sensors",
                {.field = "estimate_css_scale", .expected = "<= 6", .got = std::to_string(cfg.css.size())});
  }
}

}  // namespace

MekfResult runMekf(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                   const MekfConfig& config) {
  checkInputs(samples, refs, config);
  if (config.estimate_css_scale && config.css_use == CssUse::kScalarCurrents && !config.css.empty()) {
    return run<12>(samples, refs, config);
  }
  MekfConfig c = config;
  c.estimate_css_scale = false;
  return run<6>(samples, refs, c);
}

struct MekfSequential::Impl {
  explicit Impl(const MekfConfig& c) : cfg(c), f(cfg) {}
  MekfConfig cfg;
  Filter<6> f;
  bool any = false;
  Instant last_t;
  AttitudeEstimate est;
  MeasurementCounters totals;
};

MekfSequential::MekfSequential(const MekfConfig& config) {
  if (config.estimate_css_scale || config.store_for_smoother) {
    throw Error(ErrorCode::kInvalidArgument, "the sequential MEKF has no CSS scale states and no smoother record",
                {.field = config.estimate_css_scale ? "estimate_css_scale" : "store_for_smoother", .expected = "false",
                 .got = "true"});
  }
  impl_ = std::make_unique<Impl>(config);
}
MekfSequential::~MekfSequential() = default;
MekfSequential::MekfSequential(MekfSequential&&) noexcept = default;
MekfSequential& MekfSequential::operator=(MekfSequential&&) noexcept = default;

const AttitudeEstimate& MekfSequential::step(const TelemetrySample& s, const ReferenceVectors& r) {
  Impl& m = *impl_;
  if (m.any && !(s.t > m.last_t)) {
    throw Error(ErrorCode::kInvalidArgument, "sequential MEKF: samples must be in increasing time order",
                {.field = "t", .expected = "> the previous sample's time"});
  }
  MeasurementCounters c;
  if (!m.f.initialised()) {
    if (m.f.tryInitialise(s, r) && m.cfg.q0_BN) m.f.updateAll(s, r, c);
  } else {
    m.f.propagate((s.t - m.last_t).toSeconds());
    m.f.updateAll(s, r, c);
  }
  m.f.setGyro(s.omega_meas_B);
  m.est = AttitudeEstimate{};
  m.f.estimate(s, m.est);
  m.est.counts = c;
  m.totals += c;
  m.last_t = s.t;
  m.any = true;
  return m.est;
}

const MeasurementCounters& MekfSequential::totals() const { return impl_->totals; }

}  // namespace ogns::attitude
