#pragma once
// The MEKF's covariance propagation over one step, shared by the forward
// filter (mekf.cpp) and the RTS smoother (mekf_smoother.cpp), which recomputes
// the priors and transitions from the stored rate and step instead of storing
// them (less memory to write and read; bitwise the same numbers).
//   P- = Phi P+ Phi^T + Q,  Phi = blockdiag(Phi6, I),  Q = blockdiag(Q6, q_scale dt I)
// with Phi6, Q6 from gyro_error_propagation.h.

#include <array>
#include <utility>

#include <Eigen/Core>

#include "core/attitude/gyro_error_propagation.h"

namespace ogns::attitude {

// The entries (row, column) of an N x N covariance's upper triangle outside
// the attitude and bias/rate diagonal blocks (rows and columns 0-2 and 3-5),
// column by column: what the smoother's record keeps besides an
// AttitudeEstimate's P_att and P_bias.
template <int N>
constexpr int kMekfCovarianceRest = N * (N + 1) / 2 - 12;

template <int N>
constexpr std::array<std::pair<int, int>, kMekfCovarianceRest<N>> mekfCovarianceRestPairs() {
  std::array<std::pair<int, int>, kMekfCovarianceRest<N>> out{};
  std::size_t k = 0;
  for (int c = 0; c < N; ++c) {
    for (int r = 0; r <= c; ++r) {
      if ((r < 3 && c < 3) || (r >= 3 && r < 6 && c >= 3 && c < 6)) continue;
      out[k++] = {r, c};
    }
  }
  return out;
}

template <int N>
void propagateCovariance(Eigen::Matrix<double, N, N>& P, const ErrorStepMatrices& m, double scale_rw, double dt) {
  if constexpr (N == 6) {
    // Phi = [A, B; 0, I]: by blocks, 162 multiply-adds instead of 432.
    const Eigen::Matrix3d A = m.Phi.topLeftCorner<3, 3>(), B = m.Phi.topRightCorner<3, 3>();
    const Eigen::Matrix3d T1 = A * P.template topLeftCorner<3, 3>() + B * P.template bottomLeftCorner<3, 3>();
    const Eigen::Matrix3d T2 = A * P.template topRightCorner<3, 3>() + B * P.template bottomRightCorner<3, 3>();
    P.template topLeftCorner<3, 3>() = T1 * A.transpose() + T2 * B.transpose();
    P.template topRightCorner<3, 3>() = T2;
    P.template bottomLeftCorner<3, 3>() = T2.transpose();
    P += m.Q;
  } else {
    const Eigen::Matrix<double, 6, N> top = m.Phi * P.template topRows<6>();
    P.template topRows<6>() = top;
    P.template leftCols<6>() = P.template leftCols<6>() * m.Phi.transpose();
    P.template topLeftCorner<6, 6>() += m.Q;
    for (int j = 6; j < N; ++j) P(j, j) += scale_rw * scale_rw * dt;
  }
}

}  // namespace ogns::attitude
