#include "core/gnss/raim.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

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
