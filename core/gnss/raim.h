#pragma once
// Receiver autonomous integrity monitoring by the residual (chi-square) test
// and fault detection and exclusion (FDE), as used by SPS for the code
// solution and for the carrier-phase velocity.
//
// Test (Brown 1992, "A baseline GPS RAIM scheme and a note on the
// equivalence of three RAIM methods", NAVIGATION 39(3); Parkinson & Axelrad
// 1988): for a weighted least-squares fit of m unknowns to n observations
// with a priori standard deviations sigma_i, the post-fit residuals v give
//   T = sum (v_i / sigma_i)^2 ~ chi^2(n - m)
// when the observations are fault-free and sigma_i is right. The epoch is
// declared faulty when T > chi^2_{n-m}(1 - P_fa): the false-alarm
// probability P_fa is a stated option (default 1e-3 per epoch).
// Exclusion: the observation with the largest studentized residual
//   w_i = v_i / (sigma_i sqrt(1 - h_ii)),  h_ii = g_i^T (G^T W G)^-1 g_i / sigma_i^2
// (the leverage-corrected residual, Baarda's w-test with a diagonal weight
// matrix) is removed and the fit and test repeated, for as long as at least
// `min_remaining` observations stay (5 for a 4-unknown position fix: after
// an exclusion the test must still have a degree of freedom).
//
// The chi-square quantiles come from the regularised incomplete gamma
// function (series and continued fraction: Abramowitz & Stegun 6.5.29 and
// 6.5.31), inverted by bisection; thresholds are tabulated once per option set.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

namespace ogns {

// CDF of the chi-square distribution with `dof` degrees of freedom at x.
double chiSquareCdf(double x, int dof);
// x such that chiSquareCdf(x, dof) = p, for p in (0, 1).
double chiSquareQuantile(double p, int dof);

struct RaimOptions {
  bool enabled = true;
  double p_false_alarm = 1e-3;  // per epoch
  int min_remaining = 5;        // exclusions only while at least this many observations stay
  int max_exclusions = 10;      // hard limit per epoch
};

// Thresholds chi^2_dof(1 - P_fa) for dof = 1..kMaxDof.
class ChiSquareThresholds {
 public:
  static constexpr int kMaxDof = 40;
  explicit ChiSquareThresholds(double p_false_alarm = 1e-3);
  double p() const { return p_; }
  // Threshold for `dof` >= 1 (dof above kMaxDof uses the Wilson-Hilferty approximation).
  double operator()(int dof) const;

 private:
  double p_;
  std::array<double, kMaxDof + 1> table_{};
};

// Leverages h_ii of a weighted linear least-squares fit with design rows
// `g` (n x m, m <= 4 columns used) and standard deviations `sigma`:
// h_ii = g_i^T (G^T W G)^-1 g_i / sigma_i^2, W = diag(1/sigma^2). Writes n
// values into `h`; returns false when G^T W G is singular.
bool leverages(std::span<const Eigen::Vector4d> g, std::span<const double> sigma, int unknowns, std::span<double> h);

}  // namespace ogns

namespace ogns {

// Outcome of one residual test with exclusions.
struct FdeOutcome {
  bool solved = false;     // a solution exists (enough observations, regular geometry)
  bool testable = false;   // redundancy >= 1 at the end
  bool passed = false;     // the final test passed (testable && T <= threshold)
  int used = 0;            // observations in the final fit
  int excluded = 0;        // observations removed by FDE
  int dof = 0;             // final redundancy n - m
  double statistic = 0.0;  // final T
  double threshold = 0.0;  // final chi^2 threshold
  double rms_m = 0.0;      // final post-fit residual RMS (unweighted) [units of y]
};

// Weighted linear least squares y = G x (x with `unknowns` <= 4 entries:
// unused columns of G must be zero) with the residual test and iterative
// exclusion described above. `active` marks the observations to start from
// (1 = use); on return it marks those used (excluded ones are set to 0 and
// listed in `excluded_order`, at most its size). Writes x and the post-fit
// residuals of every observation (also the excluded ones).
FdeOutcome solveLinearWithFde(std::span<const Eigen::Vector4d> g, std::span<const double> y,
                              std::span<const double> sigma, int unknowns, const RaimOptions& options,
                              const ChiSquareThresholds& thresholds, std::span<std::uint8_t> active,
                              Eigen::Vector4d& x, std::span<double> residuals, std::span<int> excluded_order);

}  // namespace ogns
