#include "core/orbit/tle_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "core/frames/teme.h"
#include "core/gnss/gnss_time_system.h"
#include "core/gnss/lagrange.h"
#include "core/sgp4/sgp4.h"

namespace ogns::orbit {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr int kNp = 7;  // n, ex, ey, hx, hy, lambda, B*
using Params = Eigen::Matrix<double, kNp, 1>;

double wrap360(double x) {
  x = std::fmod(x, 360.0);
  if (x < 0.0) x += 360.0;
  return x >= 360.0 ? 0.0 : x;
}
double wrap180(double x) {
  x = wrap360(x);
  return x > 180.0 ? x - 360.0 : x;
}

// Equinoctial parameters <-> SGP4 mean elements (see the header).
sgp4::MeanElements toElements(const Params& p, const sgp4::MeanElements& tmpl) {
  sgp4::MeanElements e = tmpl;
  const double ecc = std::hypot(p[1], p[2]);
  const double varpi = std::atan2(p[2], p[1]);  // w + O [rad]
  const double raan = std::atan2(p[4], p[3]);
  const double inc = 2.0 * std::atan(std::hypot(p[3], p[4]));
  e.mean_motion_rev_per_day = p[0];
  e.eccentricity = ecc;
  e.inclination_deg = inc / kDeg;
  e.raan_deg = wrap360(raan / kDeg);
  e.arg_perigee_deg = wrap360((varpi - raan) / kDeg);
  e.mean_anomaly_deg = wrap360(p[5] - varpi / kDeg);
  e.bstar_per_earth_radius = p[6];
  e.mean_motion_dot = 0.0;  // not used by SGP4; not estimated
  e.mean_motion_ddot = 0.0;
  return e;
}

Params fromClassical(double n_revpd, double ecc, double inc_rad, double raan_rad, double argp_rad, double m_rad,
                     double bstar) {
  Params p;
  const double varpi = argp_rad + raan_rad;
  const double t = std::tan(inc_rad / 2.0);
  p << n_revpd, ecc * std::cos(varpi), ecc * std::sin(varpi), t * std::cos(raan_rad), t * std::sin(raan_rad),
      wrap360((m_rad + varpi) / kDeg), bstar;
  return p;
}

Params fromOsculating(const StateTeme& s, double mu, double bstar) {
  const OsculatingElements o = osculatingElements(s.r_m, s.v_mps, mu);
  if (!(o.a_m > 0.0) || !(o.e < 1.0)) {
    throw Error(ErrorCode::kNumerical, "TLE fit: the starting state is not an elliptic orbit",
                {.field = "samples", .got = "a = " + std::to_string(o.a_m) + " m, e = " + std::to_string(o.e)});
  }
  const double n = std::sqrt(mu / (o.a_m * o.a_m * o.a_m)) * 86400.0 / (2.0 * kPi);
  return fromClassical(n, o.e, o.i_rad, o.raan_rad, o.argp_rad, o.mean_anomaly_rad, bstar);
}

struct TemeSample {
  double tsince_min = 0.0;
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  bool has_v = false;
};

// Sets the template's epoch to t rounded to 1e-8 day (the TLE's resolution).
void setRoundedEpoch(sgp4::MeanElements& e, const Instant& t) {
  int yy = 0;
  double doy = 0.0;
  t.tleEpoch(yy, doy);
  double day = std::floor(doy);
  double frac = std::round((doy - day) * 1e8) / 1e8;
  if (frac >= 1.0) {
    const Instant next = t + Duration::hours(12);  // the rounding carried into the next day
    next.tleEpoch(yy, doy);
    day = std::floor(doy);
    frac = 0.0;
  }
  e.setTleEpoch(yy, static_cast<int>(day), frac);
}

class Problem {
 public:
  Problem(std::vector<TemeSample> s, const TleFitOptions& o, const sgp4::MeanElements& tmpl)
      : s_(std::move(s)), o_(o), tmpl_(tmpl), use_(s_.size(), true) {
    tsince_.resize(s_.size());
    for (std::size_t i = 0; i < s_.size(); ++i) tsince_[i] = s_[i].tsince_min;
    states_.resize(s_.size());
    err_.resize(s_.size());
  }
  std::vector<bool>& use() { return use_; }
  // Propagates all samples; false when SGP4 refuses the elements anywhere.
  bool propagate(const Params& p) {
    const sgp4::Sgp4 sat(toElements(p, tmpl_));
    if (sat.initError() != 0) return false;
    sat.propagateMany(tsince_, states_, err_);
    for (int e : err_)
      if (e != 0) return false;
    return true;
  }
  const std::vector<StateTeme>& states() const { return states_; }
  std::size_t rows() const {
    std::size_t m = 0;
    for (std::size_t i = 0; i < s_.size(); ++i)
      if (use_[i]) m += (s_[i].has_v && o_.use_velocity) ? 6 : 3;
    return m + (o_.fit_bstar && o_.bstar_prior_sigma > 0.0 ? 1 : 0);
  }
  // Weighted residuals (observed - model); empty when SGP4 fails.
  bool residuals(const Params& p, Eigen::VectorXd& r) {
    if (!propagate(p)) return false;
    r.resize(static_cast<Eigen::Index>(rows()));
    Eigen::Index k = 0;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (!use_[i]) continue;
      r.segment<3>(k) = (s_[i].r - states_[i].r_m) / o_.sigma_position_m;
      k += 3;
      if (s_[i].has_v && o_.use_velocity) {
        r.segment<3>(k) = (s_[i].v - states_[i].v_mps) / o_.sigma_velocity_mps;
        k += 3;
      }
    }
    if (o_.fit_bstar && o_.bstar_prior_sigma > 0.0) r[k] = (o_.bstar_initial - p[6]) / o_.bstar_prior_sigma;
    return true;
  }
  const std::vector<TemeSample>& samples() const { return s_; }

 private:
  std::vector<TemeSample> s_;
  TleFitOptions o_;
  sgp4::MeanElements tmpl_;
  std::vector<bool> use_;
  std::vector<double> tsince_;
  std::vector<StateTeme> states_;
  std::vector<int> err_;
};

// Inverts an osculating TEME state at the template's epoch into SGP4 mean elements.
Params invertState(const StateTeme& target, const sgp4::MeanElements& tmpl, double bstar, double mu) {
  const Params pt = fromOsculating(target, mu, bstar);
  Params p = pt;
  for (int it = 0; it < 60; ++it) {
    const sgp4::Sgp4 sat(toElements(p, tmpl));
    const sgp4::Sgp4Result res = sat.initError() == 0 ? sat.propagate(0.0) : sgp4::Sgp4Result{{}, sat.initError()};
    if (res.error != 0) {
      throw Error(ErrorCode::kNumerical,
                  std::string("TLE fit: SGP4 refuses the starting elements: ") + sgp4::sgp4ErrorMessage(res.error),
                  {.field = "start"});
    }
    if ((res.state.r_m - target.r_m).norm() < 1e-3 && (res.state.v_mps - target.v_mps).norm() < 1e-6) return p;
    Params d = pt - fromOsculating(res.state, mu, bstar);
    d[5] = wrap180(d[5]);
    p += d;
  }
  return p;  // close enough to start the differential correction
}

}  // namespace

OsculatingElements osculatingElements(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu) {
  OsculatingElements o;
  const double rn = r.norm(), v2 = v.squaredNorm();
  const Eigen::Vector3d h = r.cross(v);
  const Eigen::Vector3d ev = ((v2 - mu / rn) * r - r.dot(v) * v) / mu;
  o.a_m = 1.0 / (2.0 / rn - v2 / mu);
  o.e = ev.norm();
  o.i_rad = std::acos(std::clamp(h.z() / h.norm(), -1.0, 1.0));
  const Eigen::Vector3d node(-h.y(), h.x(), 0.0);
  const double nn = node.norm();
  o.raan_rad = nn > 0.0 ? std::atan2(node.y(), node.x()) : 0.0;
  if (o.raan_rad < 0.0) o.raan_rad += 2.0 * kPi;
  // Argument of latitude u and true anomaly nu; w = u - nu (well defined even for e -> 0).
  const Eigen::Vector3d nhat = nn > 0.0 ? Eigen::Vector3d(node / nn) : Eigen::Vector3d(1.0, 0.0, 0.0);
  const Eigen::Vector3d what = h.normalized().cross(nhat);
  const double u = std::atan2(r.dot(what), r.dot(nhat));
  double nu = 0.0;
  if (o.e > 1e-12) {
    const Eigen::Vector3d phat = h.normalized().cross(ev / o.e);
    nu = std::atan2(r.dot(phat), r.dot(ev / o.e));
  } else {
    nu = u;
  }
  o.argp_rad = std::fmod(u - nu + 4.0 * kPi, 2.0 * kPi);
  if (o.e < 1.0) {
    const double ea = 2.0 * std::atan(std::sqrt((1.0 - o.e) / (1.0 + o.e)) * std::tan(nu / 2.0));
    o.mean_anomaly_rad = std::fmod(ea - o.e * std::sin(ea) + 4.0 * kPi, 2.0 * kPi);
  }
  return o;
}

TleFitResiduals tleResiduals(const sgp4::MeanElements& elements, const std::vector<TleFitSample>& samples,
                             const EarthOrientation& eop, const std::vector<bool>* exclude) {
  const sgp4::Sgp4 sat(elements);
  if (sat.initError() != 0) {
    throw Error(ErrorCode::kUnprocessable,
                std::string("element set cannot be used by SGP4: ") + sgp4::sgp4ErrorMessage(sat.initError()),
                {.field = "elements"});
  }
  TleFitResiduals out;
  double sr = 0, sa = 0, sc = 0, sv = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (exclude && (*exclude)[i]) continue;
    const TleFitSample& s = samples[i];
    const TemeRotation rot = temeRotation(s.t, eop);
    const sgp4::Sgp4Result res = sat.propagate(s.t);
    if (res.error != 0) {
      throw Error(ErrorCode::kNumerical, std::string("SGP4 failed at a sample: ") + sgp4::sgp4ErrorMessage(res.error),
                  {.field = "t", .got = s.t.toIso8601()});
    }
    const StateTeme obs = itrfToTeme({s.r_itrf_m, s.v_itrf_mps.value_or(Eigen::Vector3d::Zero())}, rot);
    const Eigen::Vector3d d = obs.r_m - res.state.r_m;
    const Eigen::Vector3d rh = res.state.r_m.normalized();
    const Eigen::Vector3d nh = res.state.r_m.cross(res.state.v_mps).normalized();
    const Eigen::Vector3d th = nh.cross(rh);
    const double dn = d.norm();
    out.rms_position_m += dn * dn;
    out.max_position_m = std::max(out.max_position_m, dn);
    sr += std::pow(d.dot(rh), 2);
    sa += std::pow(d.dot(th), 2);
    sc += std::pow(d.dot(nh), 2);
    if (s.v_itrf_mps) {
      sv += (obs.v_mps - res.state.v_mps).squaredNorm();
      ++out.with_velocity;
    }
    ++out.used;
  }
  if (out.used) {
    const double n = static_cast<double>(out.used);
    out.rms_position_m = std::sqrt(out.rms_position_m / n);
    out.rms_radial_m = std::sqrt(sr / n);
    out.rms_along_m = std::sqrt(sa / n);
    out.rms_cross_m = std::sqrt(sc / n);
  }
  if (out.with_velocity) out.rms_velocity_mps = std::sqrt(sv / static_cast<double>(out.with_velocity));
  return out;
}

TleFitResult fitTle(const std::vector<TleFitSample>& samples, const TleFitOptions& o) {
  if (samples.size() < 4) {
    throw Error(ErrorCode::kInvalidArgument, "TLE fit needs at least 4 samples",
                {.field = "samples", .expected = ">= 4", .got = std::to_string(samples.size())});
  }
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (!(samples[i - 1].t < samples[i].t)) {
      throw Error(ErrorCode::kInvalidArgument, "TLE fit samples must be in strictly increasing time order",
                  {.field = "samples", .got = samples[i].t.toIso8601()});
    }
  }
  if (!(o.sigma_position_m > 0.0) || !(o.sigma_velocity_mps > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "TLE fit sigmas must be positive", {.field = "sigma"});
  }
  sgp4::MeanElements tmpl = o.identity;
  setRoundedEpoch(tmpl, o.epoch.value_or(samples.back().t));
  const Instant epoch = tmpl.epoch();
  // A probe to get the time convention (UTC JD difference) and the constants.
  sgp4::MeanElements probe_el = tmpl;
  probe_el.mean_motion_rev_per_day = 15.0;
  const sgp4::Sgp4 probe(probe_el);
  const double mu = probe.gravity().mu_km3ps2 * 1e9;

  // Samples in TEME.
  std::vector<TemeSample> teme(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const TemeRotation rot = temeRotation(samples[i].t, o.eop);
    const StateTeme st =
        itrfToTeme({samples[i].r_itrf_m, samples[i].v_itrf_mps.value_or(Eigen::Vector3d::Zero())}, rot);
    teme[i] = {probe.minutesSinceEpoch(samples[i].t), st.r_m, st.v_mps, samples[i].v_itrf_mps.has_value()};
  }

  // --- start ---------------------------------------------------------------
  std::size_t k = 0;
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (std::abs((samples[i].t - epoch).toSeconds()) < std::abs((samples[k].t - epoch).toSeconds())) k = i;
  StateTeme start{teme[k].r, teme[k].v};
  if (!teme[k].has_v) {
    // Velocity from the cubic through the 4 samples around k (times in minutes).
    const std::size_t lo = k >= 2 ? std::min(k - 1, samples.size() - 4) : 0;
    double x[4];
    Eigen::Vector3d y[4];
    for (int j = 0; j < 4; ++j) {
      x[j] = teme[lo + static_cast<std::size_t>(j)].tsince_min * 60.0;
      y[j] = teme[lo + static_cast<std::size_t>(j)].r;
    }
    Eigen::Vector3d r, dr;
    nevilleWithDerivative(x, y, 4, teme[k].tsince_min * 60.0, r, dr);
    start.v_mps = dr;
  }
  sgp4::MeanElements at_k = tmpl;
  setRoundedEpoch(at_k, samples[k].t);
  Params p = invertState(start, at_k, o.bstar_initial, mu);
  {
    // Move to the fitted epoch and invert there.
    const sgp4::Sgp4 sk(toElements(p, at_k));
    const sgp4::Sgp4Result res = sk.propagate(epoch);
    if (res.error != 0) {
      throw Error(ErrorCode::kNumerical, "TLE fit: cannot move the start to the epoch",
                  {.field = "epoch", .got = epoch.toIso8601()});
    }
    p = invertState(res.state, tmpl, o.bstar_initial, mu);
  }

  // --- differential correction with outlier rounds ----------------------------
  Problem prob(std::move(teme), o, tmpl);
  std::vector<int> active = {0, 1, 2, 3, 4, 5};
  if (o.fit_bstar) active.push_back(6);
  const auto np = static_cast<Eigen::Index>(active.size());
  const double steps[kNp] = {1e-7, 1e-7, 1e-7, 1e-7, 1e-7, 1e-6, 1e-6};
  TleFitResult out;
  out.first = samples.front().t;
  out.last = samples.back().t;
  Eigen::MatrixXd normal;
  double cost = 0.0;
  std::size_t m_rows = 0;
  for (int round = 0;; ++round) {
    Eigen::VectorXd r;
    if (!prob.residuals(p, r)) {
      throw Error(ErrorCode::kNumerical, "TLE fit: SGP4 fails on the starting elements over the sample span",
                  {.field = "samples"});
    }
    cost = r.squaredNorm();
    double lambda = 1e-3;
    bool converged = false;
    for (int it = 0; it < o.max_iterations; ++it) {
      ++out.iterations;
      Eigen::MatrixXd jac(r.size(), np);
      Eigen::VectorXd rp, rm;
      for (Eigen::Index j = 0; j < np; ++j) {
        const int q = active[static_cast<std::size_t>(j)];
        Params pp = p, pm = p;
        pp[q] += steps[q];
        pm[q] -= steps[q];
        if (!prob.residuals(pp, rp) || !prob.residuals(pm, rm)) {
          throw Error(ErrorCode::kNumerical, "TLE fit: SGP4 fails next to the current elements (partials)",
                      {.field = "elements"});
        }
        jac.col(j) = -(rp - rm) / (2.0 * steps[q]);  // d(model)/dp = -d(residual)/dp
      }
      normal = jac.transpose() * jac;
      const Eigen::VectorXd g = jac.transpose() * r;
      bool accepted = false;
      for (int tries = 0; tries < 12 && !accepted; ++tries) {
        Eigen::MatrixXd a = normal;
        for (Eigen::Index j = 0; j < np; ++j) a(j, j) *= 1.0 + lambda;
        const Eigen::VectorXd delta = a.ldlt().solve(g);
        Params pn = p;
        for (Eigen::Index j = 0; j < np; ++j) pn[active[static_cast<std::size_t>(j)]] += delta[j];
        pn[5] = wrap360(pn[5]);
        Eigen::VectorXd rn;
        if (prob.residuals(pn, rn) && rn.squaredNorm() <= cost) {
          const double rel = (cost - rn.squaredNorm()) / std::max(cost, 1e-300);
          p = pn;
          r = rn;
          cost = rn.squaredNorm();
          lambda = std::max(lambda / 10.0, 1e-9);
          accepted = true;
          if (rel < 1e-10) converged = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!accepted) converged = true;  // no step lowers the cost: at the minimum to numerical precision
      if (converged) break;
    }
    out.converged = converged;
    m_rows = static_cast<std::size_t>(r.size());
    // Outliers.
    prob.propagate(p);
    std::vector<double> d(samples.size());
    double ss = 0.0;
    std::size_t nu = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      d[i] = (prob.samples()[i].r - prob.states()[i].r_m).norm();
      if (prob.use()[i]) {
        ss += d[i] * d[i];
        ++nu;
      }
    }
    out.position_residual_m = d;
    if (o.outlier_k <= 0.0 || round >= o.max_outlier_rounds) break;
    const double thr = std::max(o.outlier_k * std::sqrt(ss / static_cast<double>(nu)), o.outlier_floor_m);
    std::vector<bool> use(samples.size());
    std::size_t kept = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      use[i] = d[i] <= thr;
      kept += use[i];
    }
    if (use == prob.use() || kept < 4) break;
    prob.use() = use;
    ++out.outlier_rounds;
  }
  out.elements = toElements(p, tmpl);
  out.rejected.resize(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out.rejected[i] = !prob.use()[i];
    out.rejected_count += out.rejected[i];
  }
  out.residuals = tleResiduals(out.elements, samples, o.eop, &out.rejected);
  // Scaled covariance of the estimate.
  const double dof = static_cast<double>(m_rows) - static_cast<double>(np);
  if (dof > 0.0) {
    const Eigen::MatrixXd cov = normal.ldlt().solve(Eigen::MatrixXd::Identity(np, np)) * (cost / dof);
    out.sigma_mean_motion_rev_per_day = std::sqrt(std::max(cov(0, 0), 0.0));
    if (o.fit_bstar) out.sigma_bstar = std::sqrt(std::max(cov(np - 1, np - 1), 0.0));
  }
  return out;
}

std::string TleFitResult::describe() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "SGP4 elements fitted to %zu samples %s .. %s (%zu rejected as outliers): position RMS %.1f m "
                "(R %.1f, T %.1f, N %.1f), max %.1f m; B* %.4e +/- %.1e 1/ER; %s after %d iterations",
                residuals.used + rejected_count, formatGpsTime(first).c_str(), formatGpsTime(last).c_str(),
                rejected_count, residuals.rms_position_m, residuals.rms_radial_m, residuals.rms_along_m,
                residuals.rms_cross_m, residuals.max_position_m, elements.bstar_per_earth_radius, sigma_bstar,
                converged ? "converged" : "NOT converged", iterations);
  return buf;
}

}  // namespace ogns::orbit
