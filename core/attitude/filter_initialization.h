#pragma once
// Small single-frame helpers the sequential estimators need to start and to
// form Sun vectors from coarse sun sensors. (Issue 14's full single-frame
// solvers live elsewhere; these are the minimal ones the filters use.)

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/attitude/quaternion.h"
#include "core/attitude/sensor_models.h"

namespace ogns::attitude {

// Weighted Wahba solution by the SVD method (wahba.h solveSvd: Markley 1988;
// Markley & Crassidis 2014 Sec. 5.4.3) for a filter's start. b_i: body
// vectors, r_i: inertial vectors (any length > 0), a_i > 0; pairs with a zero
// vector or weight are left out. Returns nullopt with fewer than two pairs or
// when the reference or body vectors lie within kWahbaStartMinLineAngleRad of
// one line. The test is on the geometry, not on the weighted singular values:
// those also shrink with the weight ratio (a 1 deg field against a 15 deg Sun
// is a ratio of 225, and a 1e-6 ratio test then calls good geometry collinear).
inline constexpr double kWahbaStartMinLineAngleRad = 1e-4;
std::optional<Quaternion> wahbaSvd(const std::vector<Eigen::Vector3d>& b_B,
                                   const std::vector<Eigen::Vector3d>& r_N,
                                   const std::vector<double>& weights);

// Seed 002 LS-MN Sun vector (Eqs. 6, 9, 10): the rows of H are the lit
// sensors' scaled normals scale_i n_i^T; d = (H^T H)^-1 H^T Y for three or
// more lit sensors (least squares), d = H^T (H H^T)^-1 Y for one or two
// (minimum norm); s = d / |d|. A sensor is lit when its output exceeds
// `threshold` [sensor unit]. nullopt when none is lit or H is singular.
struct LsmnSunVector {
  Eigen::Vector3d s_B = Eigen::Vector3d::UnitX();  // unit Sun vector, body axes
  Eigen::Vector3d d_B = Eigen::Vector3d::Zero();   // unnormalised solution [sensor unit]
  Eigen::Matrix3d projector = Eigen::Matrix3d::Zero();  // onto the span of the lit normals
  Eigen::Matrix3d d_cov_per_output_var = Eigen::Matrix3d::Zero();  // Cov(d) / sigma_output^2 = H+ H+^T
  int lit = 0;
};
std::optional<LsmnSunVector> lsmnSunVector(const std::vector<CoarseSunSensor>& sensors,
                                           const std::vector<std::optional<double>>& outputs,
                                           double threshold);

}  // namespace ogns::attitude
