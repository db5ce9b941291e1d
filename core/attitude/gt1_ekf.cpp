#include "core/attitude/gt1_ekf.h"

#include <cmath>

#include <Eigen/LU>

#include "core/attitude/filter_initialization.h"
#include "core/attitude/gyro_error_propagation.h"
#include "core/attitude/sequential_estimate.h"

namespace ogns::attitude {

Gt1EkfConfig Gt1EkfConfig::seed002Table4(const std::vector<CoarseSunSensor>& css) {
  Gt1EkfConfig c;
  c.css = css;
  c.sun_model = Gt1SunModel::kSeedUnitVector;
  c.joseph = false;
  c.gating = false;
  c.init_min_lit = 1;  // "the first quaternion estimate available from the Q-Method"
  c.max_iterations = 1;
  return c;
}

namespace {

double sq(double v) { return v * v; }

AttitudeEstimate notStarted(const Instant& t) {
  AttitudeEstimate a;
  a.t = t;
  return a;
}

double litThreshold(const std::vector<CoarseSunSensor>& css) {
  double t = 0.0;
  for (const auto& c : css) {
    t = std::max(t, std::max(3.0 * c.noise_sigma, 0.5 * c.scale * std::max(0.0, std::cos(c.fov_half_angle_rad))));
  }
  return t;
}

// dP/dt = F P + P F^T + M Q M^T with F = [-[w x], I; 0, 0], M Q M^T =
// diag(sigma_v^2 I, sigma_u^2 I) (seed 002 Table 4, our sign of F12).
Matrix6d riccatiRate(const Matrix6d& P, const Eigen::Matrix3d& W, double qv, double qu) {
  Matrix6d F = Matrix6d::Zero();
  F.topLeftCorner<3, 3>() = -W;
  F.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity();
  Matrix6d D = F * P;
  D += D.transpose().eval();
  D.topLeftCorner<3, 3>().diagonal().array() += qv;
  D.bottomRightCorner<3, 3>().diagonal().array() += qu;
  return D;
}

struct Ekf {
  const Gt1EkfConfig& cfg;
  Quaternion q = Quaternion::Identity();
  Eigen::Vector3d beta = Eigen::Vector3d::Zero();
  Matrix6d P = Matrix6d::Identity();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();

  void propagate(double dt) {
    const Eigen::Vector3d w = gyro - beta;  // omega_hat = omega_meas - beta_hat
    q = attitude::propagate(q, w, dt);
    const Eigen::Matrix3d W = skew(w);
    const double qv = sq(cfg.sigma_v), qu = sq(cfg.sigma_u);
    const int n = std::max(1, cfg.riccati_steps);
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {  // classical RK4
      const Matrix6d k1 = riccatiRate(P, W, qv, qu);
      const Matrix6d k2 = riccatiRate(P + 0.5 * h * k1, W, qv, qu);
      const Matrix6d k3 = riccatiRate(P + 0.5 * h * k2, W, qv, qu);
      const Matrix6d k4 = riccatiRate(P + h * k3, W, qv, qu);
      P += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    P = 0.5 * (P + P.transpose()).eval();
  }

  // q+ = q- + 1/2 (0, dtheta) (x) q-, renormalised (Table 4's additive form).
  static Quaternion additive(const Quaternion& q, const Eigen::Vector3d& da) {
    const Quaternion dq = Quaternion(0.0, 0.5 * da.x(), 0.5 * da.y(), 0.5 * da.z()) * q;
    return Quaternion(q.w() + dq.w(), q.x() + dq.x(), q.y() + dq.y(), q.z() + dq.z()).normalized();
  }

  // Batch update; iterated (as in mekf.cpp) when the correction exceeds
  // iterate_above_rad and max_iterations > 1.
  template <int M, class Measure>
  bool update(const Measure& measure, const Eigen::Matrix<double, M, M>& R, double gate) {
    Eigen::Matrix<double, M, 1> nu;
    Eigen::Matrix<double, M, 6> H;
    measure(q, nu, H);
    Eigen::Matrix<double, 6, M> PHt = P * H.transpose();
    Eigen::Matrix<double, M, M> Sinv = (H * PHt + R).inverse();
    const double d2 = nu.dot(Sinv * nu);
    const bool gate_on = cfg.gating && P.topLeftCorner<3, 3>().trace() < sq(cfg.gate_engage_sigma_rad);
    if (!std::isfinite(d2) || (gate_on && d2 > gate)) return false;
    Eigen::Matrix<double, 6, M> K = PHt * Sinv;
    Eigen::Matrix<double, 6, 1> dx = K * nu;
    if (cfg.max_iterations > 1 && dx.head<3>().norm() > cfg.iterate_above_rad) {
      for (int it = 1; it < cfg.max_iterations; ++it) {
        measure(additive(q, dx.head<3>()), nu, H);
        PHt = P * H.transpose();
        Sinv = (H * PHt + R).inverse();
        K = PHt * Sinv;
        const Eigen::Matrix<double, 6, 1> dn = K * (nu + H * dx);
        const double step = (dn - dx).head<3>().norm();
        dx = dn;
        if (!(step > 1e-7)) break;
      }
      if (!dx.allFinite()) return false;
    }
    const Matrix6d IKH = Matrix6d::Identity() - K * H;
    if (cfg.joseph) {
      P = IKH * P * IKH.transpose() + K * R * K.transpose();
    } else {
      P = IKH * P;  // seed 002 Table 4
    }
    P = 0.5 * (P + P.transpose()).eval();
    q = additive(q, dx.head<3>());
    beta += dx.tail<3>();
    return true;
  }
};

}  // namespace

Gt1EkfResult runGt1Ekf(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                       const Gt1EkfConfig& cfg) {
  checkSequentialInputs(samples, refs, cfg.css.size(), "GT-1 EKF");
  Gt1EkfResult out;
  out.estimates.reserve(samples.size());
  out.first_valid = samples.size();
  Ekf f{cfg};
  bool init = false;
  const double thr = litThreshold(cfg.css);
  double css_sigma = cfg.css_sigma_floor;
  for (const auto& c : cfg.css) css_sigma = std::max(css_sigma, c.noise_sigma);

  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TelemetrySample& s = samples[k];
    const ReferenceVectors& r = refs[k];
    MeasurementCounters c;
    const bool have_mag = s.B_meas_B && r.B_N.norm() > 0.0 && s.B_meas_B->norm() > 0.0;
    const auto sun = (r.sunlit_fraction >= cfg.css_min_sunlit_fraction && !s.css.empty())
                         ? lsmnSunVector(cfg.css, s.css, thr)
                         : std::nullopt;
    bool skip_updates = false;
    if (!init) {
      if (cfg.q0_BN) {
        f.q = cfg.q0_BN->normalized();
      } else if (have_mag && sun && sun->lit >= cfg.init_min_lit) {
        const auto q0 = wahbaSvd({*s.B_meas_B, sun->s_B}, {r.B_N, r.s_sun_N}, {1.0, 0.01});
        if (!q0) {
          out.estimates.push_back(notStarted(s.t));
          if (s.omega_meas_B) f.gyro = *s.omega_meas_B;
          continue;
        }
        f.q = *q0;
        skip_updates = true;  // this sample made the start
      } else {
        out.estimates.push_back(notStarted(s.t));
        if (s.omega_meas_B) f.gyro = *s.omega_meas_B;
        continue;
      }
      f.beta = cfg.bias0_B;
      f.P.setZero();
      f.P.topLeftCorner<3, 3>().diagonal().setConstant(sq(cfg.P0_att_sigma_rad));
      f.P.bottomRightCorner<3, 3>().diagonal().setConstant(sq(cfg.P0_bias_sigma));
      init = true;
      out.first_valid = k;
    } else {
      f.propagate((s.t - samples[k - 1].t).toSeconds());
    }

    if (!skip_updates) {
      using V3 = Eigen::Matrix<double, 3, 1>;
      using H3 = Eigen::Matrix<double, 3, 6>;
      // Magnetometer unit vector at attitude q: innovation across b_hat only (mekf.h).
      auto magAt = [&](const Quaternion& q, V3& nu, H3& H) {
        const Eigen::Vector3d b_hat = dcm(q) * r.B_N.normalized();
        nu = s.B_meas_B->normalized() - b_hat;
        nu -= b_hat * b_hat.dot(nu);
        H.setZero();
        H.leftCols<3>() = -skew(b_hat);
      };
      const Eigen::Matrix3d R_m =
          (sq(cfg.mag_sigma_T) + sq(cfg.mag_model_sigma_T)) / r.B_N.squaredNorm() * Eigen::Matrix3d::Identity();
      bool have_sun = false;
      int sun_dof = 2;
      Eigen::Matrix3d R_s = Eigen::Matrix3d::Identity();
      const bool seed_sun = cfg.sun_model == Gt1SunModel::kSeedUnitVector;
      const double fs = r.sunlit_fraction;
      auto sunAt = [&](const Quaternion& q, V3& nu, H3& H) {
        const Eigen::Vector3d s_hat = dcm(q) * r.s_sun_N.normalized();
        H.setZero();
        if (seed_sun) {
          nu = sun->s_B - s_hat;
          nu -= s_hat * s_hat.dot(nu);
          H.leftCols<3>() = -skew(s_hat);
        } else {
          nu = sun->d_B - fs * sun->projector * s_hat;
          // With three or more lit sensors (P = I) the component along s_hat is
          // second order, as for the magnetometer; with one or two it is the
          // information itself and stays.
          if (sun->lit >= 3) nu -= s_hat * s_hat.dot(nu);
          H.leftCols<3>() = -fs * sun->projector * skew(s_hat);
        }
      };
      if (sun) {
        if (seed_sun) {
          const double sig = sun->lit >= 3 ? cfg.sun_sigma_3 : (sun->lit == 2 ? cfg.sun_sigma_2 : cfg.sun_sigma_1);
          R_s = sq(sig) * Eigen::Matrix3d::Identity();
          have_sun = true;
        } else {
          // Every lit sensor must be predicted well inside its field of view
          // (else the linear model d = f P s_B does not hold).
          const Eigen::Vector3d s_hat = dcm(f.q) * r.s_sun_N.normalized();
          bool inside = true;
          for (std::size_t j = 0; j < cfg.css.size() && j < s.css.size(); ++j) {
            if (!s.css[j] || !(*s.css[j] > thr)) continue;
            const double cmin = std::cos(std::max(0.0, cfg.css[j].fov_half_angle_rad - cfg.css_edge_margin));
            if (!(cfg.css[j].n_B.dot(s_hat) > cmin)) inside = false;
          }
          if (inside) {
            sun_dof = std::min(sun->lit, 2);
            R_s = sq(css_sigma) * sun->d_cov_per_output_var + (Eigen::Matrix3d::Identity() - sun->projector);
            have_sun = true;
          } else {
            ++c.css_skipped;
          }
        }
      }
      bool mag_done = false;
      if (have_mag && have_sun) {
        auto both = [&](const Quaternion& q, Eigen::Matrix<double, 6, 1>& nu, Eigen::Matrix<double, 6, 6>& H) {
          V3 nm, ns;
          H3 hm, hs;
          magAt(q, nm, hm);
          sunAt(q, ns, hs);
          nu << nm, ns;
          H << hm, hs;
        };
        Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
        R.topLeftCorner<3, 3>() = R_m;
        R.bottomRightCorner<3, 3>() = R_s;
        if (f.update<6>(both, R, cfg.gate_chi2[static_cast<std::size_t>(1 + sun_dof)])) {
          ++c.mag_used;
          ++c.css_used;
          mag_done = true;
        } else {
          ++c.css_rejected;  // retry the magnetometer alone below
        }
      } else if (have_sun) {
        f.update<3>(sunAt, R_s, cfg.gate_chi2[static_cast<std::size_t>(sun_dof - 1)]) ? ++c.css_used
                                                                                      : ++c.css_rejected;
      }
      if (have_mag && !mag_done) f.update<3>(magAt, R_m, cfg.gate_chi2[1]) ? ++c.mag_used : ++c.mag_rejected;
    }
    if (s.omega_meas_B) f.gyro = *s.omega_meas_B;
    AttitudeEstimate a;
    a.t = s.t;
    a.valid = true;
    a.q_BN = canonical(f.q);
    a.bias_B = f.beta;
    a.P_att = f.P.topLeftCorner<3, 3>();
    a.P_bias = f.P.bottomRightCorner<3, 3>();
    if (s.omega_meas_B) a.omega_B = *s.omega_meas_B - f.beta;
    a.counts = c;
    out.totals += c;
    out.estimates.push_back(a);
  }
  return out;
}

}  // namespace ogns::attitude
