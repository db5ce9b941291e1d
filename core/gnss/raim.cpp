#include "core/gnss/raim.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace ogns {
namespace {

// Regularised lower incomplete gamma P(a, x) (A&S 6.5.29 series for x < a+1,
// 6.5.31 continued fraction, evaluated by the modified Lentz method, otherwise).
double gammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(log_prefix);
  }
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double chiSquareCdf(double x, int dof) {
  if (dof < 1) throw Error(ErrorCode::kInvalidArgument, "chi-square degrees of freedom must be >= 1");
  return gammaP(0.5 * dof, 0.5 * x);
}

double chiSquareQuantile(double p, int dof) {
  if (!(p > 0.0 && p < 1.0)) throw Error(ErrorCode::kInvalidArgument, "chi-square quantile needs 0 < p < 1");
  if (dof < 1) throw Error(ErrorCode::kInvalidArgument, "chi-square degrees of freedom must be >= 1");
  double lo = 0.0, hi = dof + 10.0 * std::sqrt(2.0 * dof) + 50.0;
  while (chiSquareCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquareThresholds::ChiSquareThresholds(double p_false_alarm) : p_(p_false_alarm) {
  if (!(p_false_alarm > 0.0 && p_false_alarm < 1.0)) {
    throw Error(ErrorCode::kInvalidArgument, "RAIM false-alarm probability must be in (0, 1)",
                {.field = "p_false_alarm", .expected = "0 < p < 1", .got = std::to_string(p_false_alarm)});
  }
  for (int k = 1; k <= kMaxDof; ++k) table_[static_cast<std::size_t>(k)] = chiSquareQuantile(1.0 - p_, k);
}

double ChiSquareThresholds::operator()(int dof) const {
  if (dof < 1) return 0.0;
  if (dof <= kMaxDof) return table_[static_cast<std::size_t>(dof)];
  // Wilson-Hilferty: chi2_k(q) ~ k (1 - 2/(9k) + z sqrt(2/(9k)))^3, z from the dof-40 table value.
  const double k40 = kMaxDof;
  const double z = (std::cbrt(table_[kMaxDof] / k40) - 1.0 + 2.0 / (9.0 * k40)) / std::sqrt(2.0 / (9.0 * k40));
  const double k = dof;
  return k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3);
}

bool leverages(std::span<const Eigen::Vector4d> g, std::span<const double> sigma, int unknowns, std::span<double> h) {
  Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < g.size(); ++i) n.noalias() += g[i] * g[i].transpose() / (sigma[i] * sigma[i]);
  if (unknowns < 4) {
    for (int k = unknowns; k < 4; ++k) n(k, k) = 1.0;  // unused columns: identity block, zero leverage
  }
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(n);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  for (std::size_t i = 0; i < g.size(); ++i) {
    h[i] = g[i].dot(ldlt.solve(g[i])) / (sigma[i] * sigma[i]);
  }
  return true;
}

double noncentralChiSquareCdf(double x, int dof, double lambda) {
  if (dof < 1) throw Error(ErrorCode::kInvalidArgument, "chi-square degrees of freedom must be >= 1");
  if (!(lambda >= 0.0) || lambda > 1400.0) {
    throw Error(ErrorCode::kInvalidArgument, "noncentral chi-square: noncentrality must be in [0, 1400]");
  }
  if (x <= 0.0) return 0.0;
  if (lambda == 0.0) return chiSquareCdf(x, dof);
  const double a = 0.5 * dof, y = 0.5 * x, mu = 0.5 * lambda;
  // Poisson weights p_j = e^-mu mu^j / j!, central CDFs P(a + j, y) by the
  // downward recurrence P(a+j+1, y) = P(a+j, y) - y^(a+j) e^-y / Gamma(a+j+1).
  double pj = std::exp(-mu);
  double pa = gammaP(a, y);
  double tj = std::exp(a * std::log(y) - y - std::lgamma(a + 1.0));
  const int jmax = static_cast<int>(mu + 12.0 * std::sqrt(mu + 1.0) + 40.0);
  double sum = 0.0;
  for (int j = 0; j <= jmax; ++j) {
    sum += pj * std::max(pa, 0.0);
    pa -= tj;
    tj *= y / (a + j + 1.0);
    pj *= mu / (j + 1.0);
  }
  return std::clamp(sum, 0.0, 1.0);
}

RaimDetectionTable::RaimDetectionTable(double p_false_alarm, double p_missed, double p_fault_free)
    : chi2_(p_false_alarm), p_md_(p_missed) {
  if (!(p_missed > 0.0 && p_missed < 1.0)) {
    throw Error(ErrorCode::kInvalidArgument, "RAIM missed-detection probability must be in (0, 1)",
                {.field = "p_missed_detection", .expected = "0 < p < 1", .got = std::to_string(p_missed)});
  }
  if (!(p_fault_free > 0.0 && p_fault_free < 1.0)) {
    throw Error(ErrorCode::kInvalidArgument, "RAIM fault-free integrity risk must be in (0, 1)",
                {.field = "p_fault_free", .expected = "0 < p < 1", .got = std::to_string(p_fault_free)});
  }
  for (int k = 1; k <= ChiSquareThresholds::kMaxDof; ++k) {
    const double thr = chi2_(k);
    // F(thr; k, lambda) falls with lambda: bracket, then bisect.
    double lo = 0.0, hi = 16.0;
    while (hi < 1400.0 && noncentralChiSquareCdf(thr, k, hi) > p_missed) hi = std::min(2.0 * hi, 1400.0);
    for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (noncentralChiSquareCdf(thr, k, mid) > p_missed ? lo : hi) = mid;
    }
    lambda_[static_cast<std::size_t>(k)] = 0.5 * (lo + hi);
  }
  for (int d = 1; d <= 3; ++d) k_ff_[static_cast<std::size_t>(d)] = std::sqrt(chiSquareQuantile(1.0 - p_fault_free, d));
}

double RaimDetectionTable::lambda(int dof) const {
  if (dof < 1) return std::numeric_limits<double>::quiet_NaN();
  return lambda_[static_cast<std::size_t>(std::min(dof, ChiSquareThresholds::kMaxDof))];
}

namespace {

// (G^T W G)^-1 of position-and-clock design rows; false when singular.
bool normalInverse(std::span<const Eigen::Vector4d> g, std::span<const double> sigma, Eigen::Matrix4d& q) {
  Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < g.size(); ++i) n.noalias() += g[i] * g[i].transpose() / (sigma[i] * sigma[i]);
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(n);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  q = ldlt.solve(Eigen::Matrix4d::Identity());
  return q.allFinite();
}

}  // namespace

RaimProtection raimProtection(std::span<const Eigen::Vector4d> g, std::span<const double> sigma,
                              const Eigen::Matrix3d& enu, const RaimDetectionTable& table) {
  RaimProtection p;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = g.size();
  Eigen::Matrix4d q;
  if (n < 4 || !normalInverse(g, sigma, q)) return p;
  p.valid = true;
  p.dof = static_cast<int>(n) - 4;
  // Fault-free terms: the position covariance in the local axes.
  const Eigen::Matrix3d qp = enu * q.topLeftCorner<3, 3>() * enu.transpose();
  const double a = qp(0, 0), b = qp(1, 1), c = qp(0, 1);
  const double d_major = std::sqrt(std::max(0.5 * (a + b) + std::sqrt(0.25 * (a - b) * (a - b) + c * c), 0.0));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(qp, Eigen::EigenvaluesOnly);
  p.hpl_ff_m = table.faultFreeK(2) * d_major;
  p.vpl_ff_m = table.faultFreeK(1) * std::sqrt(std::max(qp(2, 2), 0.0));
  p.pl3d_ff_m = table.faultFreeK(3) * std::sqrt(std::max(es.eigenvalues()(2), 0.0));
  if (p.dof < 1) {
    p.hpl_m = p.vpl_m = p.pl3d_m = p.mdb_max_m = kNaN;
    return p;
  }
  const double lambda = table.lambda(p.dof);
  double fh = 0.0, fv = 0.0, f3 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 1.0 / (sigma[i] * sigma[i]);
    const Eigen::Vector4d k = q * g[i] * w;  // column i of K = Q G^T W
    const double h = g[i].dot(k);            // leverage h_ii
    const double red = std::max(1.0 - h, 1e-9);
    const double mdb = sigma[i] * std::sqrt(lambda / red);
    const Eigen::Vector3d dp = enu * k.head<3>();  // position change per metre of bias, local axes
    fh = std::max(fh, dp.head<2>().norm() * mdb);
    fv = std::max(fv, std::abs(dp.z()) * mdb);
    const double s3 = k.head<3>().norm() * sigma[i] / std::sqrt(red);
    if (s3 > p.slope3d_max) {
      p.slope3d_max = s3;
      p.worst = static_cast<int>(i);
    }
    f3 = std::max(f3, k.head<3>().norm() * mdb);
    p.mdb_max_m = std::max(p.mdb_max_m, mdb);
  }
  p.hpl_m = std::max(fh, p.hpl_ff_m);
  p.vpl_m = std::max(fv, p.vpl_ff_m);
  p.pl3d_m = std::max(f3, p.pl3d_ff_m);
  return p;
}

int separabilityGroup(std::span<const Eigen::Vector4d> g, std::span<const double> sigma,
                      std::span<const double> residual, double sigmas, std::span<std::uint8_t> inseparable,
                      double& max_rho) {
  // Hypotheses whose w-tests correlate this closely are one hypothesis.
  constexpr double kRhoSame = 0.98;
  max_rho = 0.0;
  const std::size_t n = g.size();
  Eigen::Matrix4d q;
  if (n < 5 || !normalInverse(g, sigma, q)) return -1;
  constexpr std::size_t kMax = 64;
  if (n > kMax) throw Error(ErrorCode::kInvalidArgument, "separabilityGroup: more than 64 observations");
  std::array<double, kMax> qvd, w;
  std::array<Eigen::Vector4d, kMax> qg;
  int k = -1;
  double wk = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    qg[i] = q * g[i];
    qvd[i] = std::max(sigma[i] * sigma[i] - g[i].dot(qg[i]), 1e-12 * sigma[i] * sigma[i]);
    w[i] = residual[i] / std::sqrt(qvd[i]);
    inseparable[i] = 0;
    if (std::abs(w[i]) > wk) {
      wk = std::abs(w[i]);
      k = static_cast<int>(i);
    }
  }
  const std::size_t ku = static_cast<std::size_t>(k);
  inseparable[ku] = 1;
  for (std::size_t j = 0; j < n; ++j) {
    if (j == ku) continue;
    const double rho = std::abs(-g[ku].dot(qg[j]) / std::sqrt(qvd[ku] * qvd[j]));
    max_rho = std::max(max_rho, rho);
    const double margin = wk - std::abs(w[j]);
    if (rho >= kRhoSame || margin < sigmas * std::sqrt(2.0 * std::max(1.0 - rho, 0.0))) inseparable[j] = 1;
  }
  return k;
}

}  // namespace ogns

namespace ogns {

FdeOutcome solveLinearWithFde(std::span<const Eigen::Vector4d> g, std::span<const double> y,
                              std::span<const double> sigma, int unknowns, const RaimOptions& options,
                              const ChiSquareThresholds& thresholds, std::span<std::uint8_t> active,
                              Eigen::Vector4d& x, std::span<double> residuals, std::span<int> excluded_order) {
  FdeOutcome out;
  const std::size_t n = g.size();
  constexpr std::size_t kMax = 64;
  if (n > kMax) throw Error(ErrorCode::kInvalidArgument, "solveLinearWithFde: more than 64 observations");
  std::array<Eigen::Vector4d, kMax> ga;
  std::array<double, kMax> sa, ha;
  std::array<std::size_t, kMax> idx;
  for (int round = 0;; ++round) {
    Eigen::Matrix4d nmat = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    int m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const double w = 1.0 / (sigma[i] * sigma[i]);
      nmat.noalias() += w * g[i] * g[i].transpose();
      b.noalias() += w * y[i] * g[i];
      ++m;
    }
    out.used = m;
    if (m < unknowns) return out;
    for (int k = unknowns; k < 4; ++k) nmat(k, k) = 1.0;
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(nmat);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return out;
    x = ldlt.solve(b);
    if (!x.allFinite()) return out;
    out.solved = true;
    double t = 0.0, ss = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      residuals[i] = y[i] - g[i].dot(x);
      if (!active[i]) continue;
      t += (residuals[i] / sigma[i]) * (residuals[i] / sigma[i]);
      ss += residuals[i] * residuals[i];
    }
    out.statistic = t;
    out.rms_m = std::sqrt(ss / m);
    out.dof = m - unknowns;
    out.testable = out.dof >= 1;
    if (!options.enabled || !out.testable) return out;
    out.threshold = thresholds(out.dof);
    out.passed = t <= out.threshold;
    if (out.passed) return out;
    if (m - 1 < options.min_remaining || out.excluded >= options.max_exclusions) return out;
    // Exclude the largest studentized residual.
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      ga[k] = g[i];
      sa[k] = sigma[i];
      idx[k] = i;
      ++k;
    }
    if (!leverages(std::span(ga.data(), k), std::span(sa.data(), k), unknowns, std::span(ha.data(), k))) return out;
    double worst = -1.0;
    std::size_t worst_i = idx[0];
    for (std::size_t j = 0; j < k; ++j) {
      const double red = std::max(1.0 - ha[j], 1e-6);
      const double w = std::abs(residuals[idx[j]]) / (sa[j] * std::sqrt(red));
      if (w > worst) {
        worst = w;
        worst_i = idx[j];
      }
    }
    active[worst_i] = 0;
    if (static_cast<std::size_t>(out.excluded) < excluded_order.size()) {
      excluded_order[static_cast<std::size_t>(out.excluded)] = static_cast<int>(worst_i);
    }
    ++out.excluded;
    (void)round;
  }
}

}  // namespace ogns
