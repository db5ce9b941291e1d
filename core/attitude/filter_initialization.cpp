#include "core/attitude/filter_initialization.h"

#include <Eigen/LU>

#include "core/attitude/wahba.h"
#include "core/error.h"

namespace ogns::attitude {

std::optional<Quaternion> wahbaSvd(const std::vector<Eigen::Vector3d>& b_B,
                                   const std::vector<Eigen::Vector3d>& r_N,
                                   const std::vector<double>& weights) {
  std::vector<VectorObservation> obs;
  for (std::size_t i = 0; i < b_B.size() && i < r_N.size() && i < weights.size(); ++i) {
    if (!(b_B[i].norm() > 0.0) || !(r_N[i].norm() > 0.0) || !(weights[i] > 0.0)) continue;
    obs.push_back({b_B[i], r_N[i], weights[i]});
  }
  if (obs.size() < 2) return std::nullopt;
  try {
    const WahbaSolution w = solveSvd(obs);
    if (w.ref_max_angle_rad < kWahbaStartMinLineAngleRad || w.body_max_angle_rad < kWahbaStartMinLineAngleRad) {
      return std::nullopt;
    }
    return w.q_BN;
  } catch (const Error&) {
    return std::nullopt;  // collinear to 1e-10 rad
  }
}

std::optional<LsmnSunVector> lsmnSunVector(const std::vector<CoarseSunSensor>& sensors,
                                           const std::vector<std::optional<double>>& outputs,
                                           double threshold) {
  const std::size_t n = std::min(sensors.size(), outputs.size());
  Eigen::Matrix<double, Eigen::Dynamic, 3> H(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(n));
  Eigen::Index k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!outputs[i] || !(*outputs[i] > threshold)) continue;
    H.row(k) = sensors[i].scale * sensors[i].n_B.transpose();
    Y(k) = *outputs[i];
    ++k;
  }
  if (k == 0) return std::nullopt;
  H.conservativeResize(k, 3);
  Y.conservativeResize(k);
  LsmnSunVector out;
  out.lit = static_cast<int>(k);
  if (k >= 3) {
    const Eigen::Matrix3d HtH = H.transpose() * H;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(HtH);
    if (!lu.isInvertible()) return std::nullopt;
    out.d_B = lu.solve(H.transpose() * Y);                      // Eq. 9
    out.projector = Eigen::Matrix3d::Identity();
    out.d_cov_per_output_var = lu.inverse();                    // (H^T H)^-1
  } else {
    const Eigen::MatrixXd HHt = H * H.transpose();
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(HHt);
    if (!lu.isInvertible()) return std::nullopt;
    out.d_B = H.transpose() * lu.solve(Y);                      // Eq. 10
    out.projector = H.transpose() * lu.solve(H);
    const Eigen::MatrixXd pinv = H.transpose() * lu.inverse();  // H+ = H^T (H H^T)^-1
    out.d_cov_per_output_var = pinv * pinv.transpose();
  }
  const double norm = out.d_B.norm();
  if (!(norm > 0.0)) return std::nullopt;
  out.s_B = out.d_B / norm;
  return out;
}

}  // namespace ogns::attitude
