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
#include <algorithm>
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
  // Protection levels and separability (raimProtection, SPS): the missed-
  // detection probability that sizes the minimal detectable bias, the
  // fault-free integrity risk of the noise term, and the identification
  // margin: the largest studentized residual must exceed every other by
  // `separability_sigmas` standard deviations of their difference,
  // sqrt(2 (1 - |rho|)), or the hypotheses are not separable.
  double p_missed_detection = 1e-3;
  double p_fault_free = 1e-7;
  bool separability = true;
  // 1: GRACE-A day 2.141 m, OGNS 0 deg / 30 s buffer 107/107 and worst flyby 7.48 m;
  // 2: 2.129 m but 106/107 and 45.4 m; 3: 2.246 m; off: 2.148 m and 38.2 m (bench/RESULTS.md).
  double separability_sigmas = 1.0;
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

// CDF of the noncentral chi-square distribution with `dof` degrees of
// freedom and noncentrality `lambda` >= 0 at x: the Poisson mixture
//   F(x; k, lambda) = sum_j e^{-lambda/2} (lambda/2)^j / j!  P(k/2 + j, x/2)
// (Johnson, Kotz & Balakrishnan 1995, Continuous Univariate Distributions
// vol. 2, Eq. 29.2), with P(a+1, y) = P(a, y) - y^a e^{-y} / Gamma(a+1).
double noncentralChiSquareCdf(double x, int dof, double lambda);

// The detection noncentralities of the residual test: lambda_det(dof) such
// that a fault with noncentrality lambda_det goes undetected (T below
// chi^2_dof(1 - P_fa)) with probability P_md; sqrt(lambda_det) is Brown &
// Chin's "pbias" (Brown & Chin 1997, "GPS RAIM: calculation of threshold
// and protection radius using chi-square methods - a geometric approach",
// RTCA DO-208 Red Book vol. V). Also the fault-free multipliers
// k_d = sqrt(chi^2_d(1 - P_ff)) for a d-dimensional Gaussian error
// (d = 1: 5.33 at P_ff = 1e-7, RTCA DO-229 K_V; d = 2: 5.68, DO-229's K_H 6.0
// rounds it up).
class RaimDetectionTable {
 public:
  explicit RaimDetectionTable(double p_false_alarm = 1e-3, double p_missed = 1e-3, double p_fault_free = 1e-7);
  double threshold(int dof) const { return chi2_(dof); }
  // lambda_det for dof >= 1 (dof above kMaxDof: the dof-kMaxDof value, conservative).
  double lambda(int dof) const;
  double faultFreeK(int dims) const { return k_ff_[static_cast<std::size_t>(std::clamp(dims, 1, 3))]; }
  double pMissed() const { return p_md_; }

 private:
  ChiSquareThresholds chi2_;
  double p_md_;
  std::array<double, ChiSquareThresholds::kMaxDof + 1> lambda_{};
  std::array<double, 4> k_ff_{};
};

// Protection levels of a weighted least-squares position fix (unknowns:
// position and clock; design rows g_i = [-e_i^T 1] with e_i the unit line of
// sight, a priori sigma_i), all in metres:
//  - slope-based fault term (Brown & Chin 1997; Walter & Enge 1995,
//    "Weighted RAIM for precision approach", ION GPS-95): with
//    K = (G^T W G)^-1 G^T W and leverage h_ii, a bias b on satellite i moves
//    the position by K_i b and the test statistic's noncentrality by
//    b^2 (1 - h_ii) / sigma_i^2, so the minimal detectable bias is
//    MDB_i = sigma_i sqrt(lambda_det / (1 - h_ii)) and
//    PL_fault,q = max_i |K_q,i| MDB_i = max_i slope_q,i sqrt(lambda_det),
//    slope_q,i = |K_q,i| sigma_i / sqrt(1 - h_ii);
//  - fault-free term: k_d sqrt(largest eigenvalue of the position
//    covariance block) for d = 2 (horizontal, DO-229's d_major), 1
//    (vertical), 3 (3-D);
//  - PL_q = max(PL_fault,q, PL_ff,q). q = horizontal / vertical in the local
//    axes `enu` (rows east, north, up), and 3-D (a space receiver).
// With no redundancy (n = 4) no fault can be detected: the fault terms and
// the protection levels are NaN (unbounded); the fault-free terms stay.
struct RaimProtection {
  bool valid = false;           // regular geometry
  int dof = 0;                  // n - 4
  double hpl_m = 0.0, vpl_m = 0.0, pl3d_m = 0.0;   // protection levels [m] (NaN without redundancy)
  double hpl_ff_m = 0.0, vpl_ff_m = 0.0, pl3d_ff_m = 0.0;  // fault-free terms [m]
  double mdb_max_m = 0.0;       // largest minimal detectable bias among the observations [m] (NaN: dof 0)
  double slope3d_max = 0.0;     // largest 3-D slope [m position / unit noncentrality^(1/2)]
  int worst = -1;               // index of the observation with the largest 3-D slope
};
RaimProtection raimProtection(std::span<const Eigen::Vector4d> g, std::span<const double> sigma,
                              const Eigen::Matrix3d& enu, const RaimDetectionTable& table);

// Separability of the single-fault hypotheses of a failed test (Teunissen
// 2018, "Distributional theory for the DIA method", J. Geodesy 92; the
// identifiability of Zaminpardaz & Teunissen 2019, J. Geodesy 93): the
// w-test statistics w_i = v_i / sqrt(Qv_ii), Qv = Sigma - G Q G^T, of two
// hypotheses i and j are correlated with rho_ij = Qv_ij / sqrt(Qv_ii Qv_jj).
// Under a fault on k, |w_k| - |w_j| has a standard deviation of about
// sqrt(2 (1 - |rho_kj|)); when the observed margin of the largest |w_k| over
// |w_j| is below `sigmas` times it, the data cannot tell k from j. Writes, for
// the observation k with the largest |w| (returned; -1 on a singular
// geometry), `inseparable[j] = 1` for every such j (and for k itself), and
// the largest |rho_kj| into `max_rho`.
int separabilityGroup(std::span<const Eigen::Vector4d> g, std::span<const double> sigma,
                      std::span<const double> residual, double sigmas, std::span<std::uint8_t> inseparable,
                      double& max_rho);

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
