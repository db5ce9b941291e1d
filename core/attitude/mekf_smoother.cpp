#include "core/attitude/mekf_smoother.h"

#include <array>
#include <cmath>
#include <string>

#include "core/attitude/gyro_error_propagation.h"
#include "core/attitude/mekf_covariance_step.h"
#include "core/error.h"

namespace ogns::attitude {

namespace {

// X := X P^-1 for a symmetric positive definite N x N P, by Cholesky
// P = L L^T: X L L^T = X0 is solved as Y L^T = X0 (forward over the columns),
// then X L = Y (backward). Every step is a whole-column update, which the
// compiler vectorises; Eigen's LLT::solve would route even a 6 x 6
// right-hand side through its blocked triangular-solve kernels (two thirds
// of the smoother's instructions before this). Returns false when P is not
// positive definite.
template <int N>
bool solveRightInPlace(const Eigen::Matrix<double, N, N>& P, Eigen::Matrix<double, N, N>& X) {
  Eigen::Matrix<double, N, N> L;
  std::array<double, N> inv_diag{};
  for (int j = 0; j < N; ++j) {
    double d = P(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0)) return false;
    inv_diag[static_cast<std::size_t>(j)] = 1.0 / std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      double v = P(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v * inv_diag[static_cast<std::size_t>(j)];
    }
  }
  for (int j = 0; j < N; ++j) {  // Y L^T = X0
    for (int k = 0; k < j; ++k) X.col(j) -= L(j, k) * X.col(k);
    X.col(j) *= inv_diag[static_cast<std::size_t>(j)];
  }
  for (int j = N - 1; j >= 0; --j) {  // X L = Y
    for (int k = j + 1; k < N; ++k) X.col(j) -= L(k, j) * X.col(k);
    X.col(j) *= inv_diag[static_cast<std::size_t>(j)];
  }
  return true;
}

// fwd: the forward estimates; out: where the smoothed ones go (may be the
// same storage: step i is read before it is written, and later steps are
// no longer read).
template <int N>
void smooth(const MekfResult& fw, const std::vector<AttitudeEstimate>& fwd, std::vector<AttitudeEstimate>& out) {
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;
  constexpr int NX = N - 3;
  using XVec = Eigen::Matrix<double, NX, 1>;
  static constexpr auto kRest = mekfCovarianceRestPairs<N>();
  const MekfForwardStore& st = fw.store;
  const std::size_t m = st.omega_hat.size() / 3;
  if (m == 0) return;
  const std::size_t f0 = fw.first_valid;
  const bool gyro = fw.rate_source == RateSource::kGyro;
  // The forward posterior of step i: the estimate's blocks and the record's rest.
  struct Posterior {
    Quaternion q;
    XVec x;
    Mat P;
  };
  auto posterior = [&](std::size_t i) {
    const AttitudeEstimate& a = fwd[f0 + i];
    Posterior p;
    p.q = a.q_BN;
    p.x.template head<3>() = gyro ? a.bias_B : *a.omega_B;
    for (int j = 6; j < N; ++j) p.x(j - 3) = st.scale[i * (N - 6) + static_cast<std::size_t>(j - 6)];
    p.P.template topLeftCorner<3, 3>() = a.P_att;
    p.P.template block<3, 3>(3, 3) = a.P_bias;
    const double* rest = st.P_rest.data() + i * kRest.size();
    for (std::size_t k = 0; k < kRest.size(); ++k) {
      p.P(kRest[k].first, kRest[k].second) = rest[k];
      p.P(kRest[k].second, kRest[k].first) = rest[k];
    }
    return p;
  };

  // Smoothed state of the later step (starts at the last posterior).
  Posterior s = posterior(m - 1);
  auto write = [&](std::size_t i, const Posterior& p) {
    AttitudeEstimate& a = out[f0 + i];
    const Eigen::Vector3d e = p.x.template head<3>();
    if (gyro) {
      if (a.omega_B) *a.omega_B += a.bias_B - e;
      a.bias_B = e;
    } else {
      a.omega_B = e;
    }
    a.q_BN = canonical(p.q);
    a.P_att = p.P.template topLeftCorner<3, 3>();
    a.P_bias = p.P.template block<3, 3>(3, 3);
  };
  write(m - 1, s);
  for (std::size_t i = m - 1; i-- > 0;) {
    const Posterior f = posterior(i);
    // The forward pass's prior of step i+1 and transition i -> i+1, recomputed
    // exactly as it computed them (the propagation leaves x unchanged).
    const Eigen::Vector3d w(st.omega_hat[3 * (i + 1)], st.omega_hat[3 * (i + 1) + 1], st.omega_hat[3 * (i + 1) + 2]);
    const double dt = (fwd[f0 + i + 1].t - fwd[f0 + i].t).toSeconds();
    const ErrorStepMatrices sm = errorStepMatrices(w, dt, st.sigma_v, st.sigma_u, st.sign);
    Mat Pp = f.P;
    propagateCovariance<N>(Pp, sm, st.scale_rw, dt);
    const Quaternion q_prior = propagate(f.q, w, dt);
    // Pf Phi^T: only the first three columns change (the top six columns
    // times [Phi11 Phi12]^T); then C = Pf Phi^T Pp^-1 (P- = Phi P+ Phi^T + Q
    // is positive definite).
    Mat C = f.P;
    C.template leftCols<3>() = f.P.template leftCols<6>() * sm.Phi.template topRows<3>().transpose();
    if (!solveRightInPlace<N>(Pp, C)) {
      throw Error(ErrorCode::kInternal, "MEKF prior covariance is not positive definite in the smoother",
                  {.field = "P_prior", .got = "step " + std::to_string(i + 1)});
    }
    Vec dx;
    dx.template head<3>() = errorVector(s.q, q_prior);
    dx.template tail<NX>() = s.x - f.x;
    const Vec dk = C * dx;
    s.q = applyError(f.q, dk.template head<3>());
    s.x = f.x + dk.template tail<NX>();
    const Mat CD = C * (s.P - Pp);
    s.P = f.P;
    s.P.noalias() += CD * C.transpose();
    for (int c = 1; c < N; ++c) {  // (P + P^T) / 2 in place
      for (int r = 0; r < c; ++r) s.P(r, c) = s.P(c, r) = 0.5 * (s.P(r, c) + s.P(c, r));
    }
    write(i, s);
  }
}

}  // namespace

namespace {

void checkStore(const MekfResult& forward) {
  const MekfForwardStore& st = forward.store;
  const std::size_t m = st.omega_hat.size() / 3;
  const std::size_t expected = forward.first_valid < forward.estimates.size()
                                   ? forward.estimates.size() - forward.first_valid
                                   : 0;
  const std::size_t rest = st.n == 6 ? kMekfCovarianceRest<6> : kMekfCovarianceRest<12>;
  if (m != expected || st.omega_hat.size() != 3 * m || st.P_rest.size() != m * rest ||
      st.scale.size() != m * static_cast<std::size_t>(st.n - 6)) {
    throw Error(ErrorCode::kInvalidArgument,
                "the MEKF forward pass was not stored for the smoother (set store_for_smoother)",
                {.field = "store_for_smoother", .expected = "true"});
  }
  if (st.n != 6 && st.n != 12) {
    throw Error(ErrorCode::kInternal, "unsupported MEKF state dimension for the smoother",
                {.got = std::to_string(st.n)});
  }
}

}  // namespace

std::vector<AttitudeEstimate> smoothMekf(const MekfResult& forward) {
  checkStore(forward);
  std::vector<AttitudeEstimate> out = forward.estimates;
  forward.store.n == 6 ? smooth<6>(forward, forward.estimates, out) : smooth<12>(forward, forward.estimates, out);
  return out;
}

std::vector<AttitudeEstimate> smoothMekf(MekfResult&& forward) {
  checkStore(forward);
  std::vector<AttitudeEstimate> est = std::move(forward.estimates);
  forward.store.n == 6 ? smooth<6>(forward, est, est) : smooth<12>(forward, est, est);
  return est;
}

}  // namespace ogns::attitude
