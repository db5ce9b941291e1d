#include "core/attitude/css_sun_field_calibration.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Geometry>

#include "core/error.h"

namespace ogns::attitude {

namespace {

double scaleOf(const std::vector<CoarseSunSensor>& s, const CssFaceCalibration& c, std::size_t j) {
  return c.scale.empty() ? s[j].scale : c.scale[j];
}
double offsetOf(const CssFaceCalibration& c, std::size_t j) { return c.offset.empty() ? 0.0 : c.offset[j]; }

void checkCalibration(const std::vector<CoarseSunSensor>& sensors, const CssFaceCalibration& c) {
  if ((!c.scale.empty() && c.scale.size() != sensors.size()) ||
      (!c.offset.empty() && c.offset.size() != sensors.size())) {
    throw Error(ErrorCode::kInvalidArgument, "CSS calibration: " + std::to_string(c.scale.size()) + " scales, " +
                                                 std::to_string(c.offset.size()) + " offsets for " +
                                                 std::to_string(sensors.size()) + " sensors");
  }
  for (double k : c.scale) {
    if (!(k > 0.0)) throw Error(ErrorCode::kInvalidArgument, "CSS calibration: scales must be > 0");
  }
}

// The face-less directions among the six body half-axes: +-e_i with no
// sensor normal within 1 deg of it, while -(+-e_i) has one (index of that
// sensor). Only such "one-sided" axes can be completed.
struct BlindAxis {
  Eigen::Vector3d d;
  std::size_t opposite_sensor;
};

std::vector<BlindAxis> blindAxes(const std::vector<CoarseSunSensor>& sensors) {
  std::vector<BlindAxis> out;
  const double c1 = std::cos(3.14159265358979323846 / 180.0);
  for (int i = 0; i < 3; ++i) {
    for (double sgn : {1.0, -1.0}) {
      const Eigen::Vector3d d = sgn * Eigen::Vector3d::Unit(i);
      bool has = false;
      std::optional<std::size_t> opp;
      for (std::size_t j = 0; j < sensors.size(); ++j) {
        const double c = sensors[j].n_B.normalized().dot(d);
        if (c > c1) has = true;
        if (c < -c1) opp = j;
      }
      if (!has && opp) out.push_back({d, *opp});
    }
  }
  return out;
}

}  // namespace

SunVectorEstimate sunVectorCalibrated(const std::vector<CoarseSunSensor>& sensors,
                                      const std::vector<std::optional<double>>& outputs,
                                      const CssFaceCalibration& calibration, const CssCalibrationOptions& options) {
  if (outputs.size() != sensors.size()) {
    throw Error(ErrorCode::kInvalidArgument, "calibrated Sun vector: " + std::to_string(outputs.size()) +
                                                 " CSS outputs for " + std::to_string(sensors.size()) + " sensors");
  }
  checkCalibration(sensors, calibration);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::vector<bool> lit(sensors.size(), false);
  SunVectorEstimate e;
  for (std::size_t j = 0; j < sensors.size(); ++j) {
    if (!outputs[j] || !std::isfinite(*outputs[j])) continue;
    const double u = (*outputs[j] - offsetOf(calibration, j)) / scaleOf(sensors, calibration, j);
    if (!(u > options.lit_threshold)) continue;
    lit[j] = true;
    ++e.lit;
    x += u * sensors[j].n_B.normalized();
  }
  if (options.complete_blind_axis && e.lit > 0) {
    for (const BlindAxis& b : blindAxes(sensors)) {
      if (lit[b.opposite_sensor]) continue;
      const double rest = 1.0 - x.squaredNorm();
      if (rest > 0.0) x += std::sqrt(rest) * b.d;
      break;  // one completion: the unit norm is used once
    }
  }
  e.intensity = x.norm();
  if (e.lit > 0 && e.intensity > 0.0 && std::isfinite(e.intensity)) {
    e.s_B = x / e.intensity;
    e.valid = true;
  }
  return e;
}

SunFieldResiduals sunFieldResiduals(const std::vector<SunFieldSample>& samples,
                                    const std::vector<SunVectorEstimate>& sun) {
  if (sun.size() != samples.size()) {
    throw Error(ErrorCode::kInvalidArgument, "Sun-field residuals: " + std::to_string(sun.size()) +
                                                 " Sun vectors for " + std::to_string(samples.size()) + " samples");
  }
  SunFieldResiduals r;
  r.residual_rad.resize(samples.size());
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!sun[k].valid || !(samples[k].b_B.norm() > 0.0)) continue;
    const Eigen::Vector3d b = samples[k].b_B.normalized();
    const double ang = std::atan2(sun[k].s_B.cross(b).norm(), sun[k].s_B.dot(b));
    const double res = ang - samples[k].model_angle_rad;
    r.residual_rad[k] = res;
    s1 += res;
    s2 += res * res;
    r.max_abs_rad = std::max(r.max_abs_rad, std::abs(res));
    ++r.valid;
  }
  if (r.valid > 0) {
    const double n = static_cast<double>(r.valid);
    r.bias_rad = s1 / n;
    r.rms_rad = std::sqrt(s2 / n);
    r.std_rad = std::sqrt(std::max(0.0, s2 / n - r.bias_rad * r.bias_rad));
  }
  return r;
}

SunFieldResiduals sunFieldResiduals(const std::vector<CoarseSunSensor>& sensors,
                                    const std::vector<SunFieldSample>& samples, const CssFaceCalibration& calibration,
                                    const CssCalibrationOptions& options) {
  std::vector<SunVectorEstimate> sun;
  sun.reserve(samples.size());
  for (const SunFieldSample& s : samples) sun.push_back(sunVectorCalibrated(sensors, s.css, calibration, options));
  return sunFieldResiduals(samples, sun);
}

CssCalibrationFit fitCssSunFieldAngle(const std::vector<CoarseSunSensor>& sensors,
                                      const std::vector<SunFieldSample>& samples, const CssFaceCalibration& initial,
                                      const CssCalibrationOptions& options) {
  checkCalibration(sensors, initial);
  const std::size_t m = sensors.size();
  CssFaceCalibration c0;
  for (std::size_t j = 0; j < m; ++j) {
    c0.scale.push_back(scaleOf(sensors, initial, j));
    c0.offset.push_back(offsetOf(initial, j));
  }
  // Parameter vector: log k_j (fit_scales), then c_j (fit_offsets).
  const std::size_t nk = options.fit_scales ? m : 0, nc = options.fit_offsets ? m : 0, n = nk + nc;
  auto unpack = [&](const Eigen::VectorXd& p) {
    CssFaceCalibration c = c0;
    for (std::size_t j = 0; j < nk; ++j) c.scale[j] = std::exp(p(static_cast<Eigen::Index>(j)));
    for (std::size_t j = 0; j < nc; ++j) c.offset[j] = p(static_cast<Eigen::Index>(nk + j));
    return c;
  };
  auto cost = [&](const Eigen::VectorXd& p) {
    const SunFieldResiduals r = sunFieldResiduals(sensors, samples, unpack(p), options);
    double s = 0.0;
    for (const auto& x : r.residual_rad) {
      s += x ? (*x) * (*x) : options.invalid_penalty_rad * options.invalid_penalty_rad;
    }
    const double nn = static_cast<double>(std::max<std::size_t>(1, samples.size()));
    double prior = 0.0;
    for (std::size_t j = 0; j < nk && options.prior_sigma_log_scale > 0.0; ++j) {
      prior += std::pow(p(static_cast<Eigen::Index>(j)) / options.prior_sigma_log_scale, 2);
    }
    for (std::size_t j = 0; j < nc && options.prior_sigma_offset > 0.0; ++j) {
      prior += std::pow(p(static_cast<Eigen::Index>(nk + j)) / options.prior_sigma_offset, 2);
    }
    return s / nn + options.prior_residual_sigma_rad * options.prior_residual_sigma_rad / nn * prior;
  };
  CssCalibrationFit fit;
  if (n == 0) {
    fit.calibration = c0;
    fit.residuals = sunFieldResiduals(sensors, samples, c0, options);
    return fit;
  }
  Eigen::VectorXd p0(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < nk; ++j) p0(static_cast<Eigen::Index>(j)) = std::log(c0.scale[j]);
  for (std::size_t j = 0; j < nc; ++j) p0(static_cast<Eigen::Index>(nk + j)) = c0.offset[j];

  // Nelder-Mead (Lagarias et al. 1998 coefficients: 1, 2, 0.5, 0.5), initial
  // steps 0.2 in log scale (20 %) and 0.05 in offset, restarted once from
  // the best vertex to escape a collapsed simplex.
  std::vector<Eigen::VectorXd> x(n + 1, p0);
  std::vector<double> f(n + 1);
  int evals = 0;
  auto eval = [&](const Eigen::VectorXd& p) {
    ++evals;
    return cost(p);
  };
  for (int restart = 0; restart < 2; ++restart) {
    const Eigen::VectorXd start = x[0];
    for (std::size_t i = 0; i <= n; ++i) {
      x[i] = start;
      if (i > 0) x[i](static_cast<Eigen::Index>(i - 1)) += (i - 1 < nk ? 0.2 : 0.05);
      f[i] = eval(x[i]);
    }
    while (evals < options.max_evaluations) {
      std::vector<std::size_t> order(n + 1);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
      std::vector<Eigen::VectorXd> xs;
      std::vector<double> fs;
      for (std::size_t i : order) {
        xs.push_back(x[i]);
        fs.push_back(f[i]);
      }
      x = xs;
      f = fs;
      if (f[n] - f[0] < options.tolerance) break;
      Eigen::VectorXd centroid = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
      for (std::size_t i = 0; i < n; ++i) centroid += x[i];
      centroid /= static_cast<double>(n);
      const Eigen::VectorXd xr = centroid + (centroid - x[n]);
      const double fr = eval(xr);
      if (fr < f[0]) {
        const Eigen::VectorXd xe = centroid + 2.0 * (centroid - x[n]);
        const double fe = eval(xe);
        if (fe < fr) {
          x[n] = xe;
          f[n] = fe;
        } else {
          x[n] = xr;
          f[n] = fr;
        }
      } else if (fr < f[n - 1]) {
        x[n] = xr;
        f[n] = fr;
      } else {
        const bool outside = fr < f[n];
        const Eigen::VectorXd xc = outside ? Eigen::VectorXd(centroid + 0.5 * (xr - centroid))
                                           : Eigen::VectorXd(centroid + 0.5 * (x[n] - centroid));
        const double fc = eval(xc);
        if (fc < (outside ? fr : f[n])) {
          x[n] = xc;
          f[n] = fc;
        } else {
          for (std::size_t i = 1; i <= n; ++i) {
            x[i] = x[0] + 0.5 * (x[i] - x[0]);
            f[i] = eval(x[i]);
          }
        }
      }
    }
    const std::size_t best = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
    x[0] = x[best];
  }
  fit.calibration = unpack(x[0]);
  fit.residuals = sunFieldResiduals(sensors, samples, fit.calibration, options);
  fit.evaluations = evals;
  return fit;
}

}  // namespace ogns::attitude
