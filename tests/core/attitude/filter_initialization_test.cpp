#include "core/attitude/filter_initialization.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ogns::attitude {
namespace {

TEST(AttitudeFilterInitialization, WahbaSvdRecoversTheAttitudeFromTwoExactVectors) {
  const Quaternion q = Quaternion(Eigen::AngleAxisd(2.1, Eigen::Vector3d(-1, 0.5, 2).normalized()));
  const Eigen::Vector3d r1(0.3, -0.8, 0.5), r2(0.9, 0.1, -0.2);
  const auto est = wahbaSvd({q * r1.normalized(), q * r2.normalized()}, {r1, r2}, {1.0, 0.1});
  ASSERT_TRUE(est.has_value());
  EXPECT_LT(errorAngle(q, *est), 1e-12);
  EXPECT_FALSE(wahbaSvd({q * r1, q * r1}, {r1, r1}, {1.0, 1.0}).has_value());  // collinear
  // Very unequal weights (a 0.01 deg field against a 15 deg Sun: ratio 2e6)
  // with good geometry still solve: the collinearity test is geometric.
  const auto uneq = wahbaSvd({q * r1, q * r2}, {r1, r2}, {3e7, 15.0});
  ASSERT_TRUE(uneq.has_value());
  EXPECT_LT(errorAngle(q, *uneq), 1e-9);
  // Within 1e-4 rad of one line: no start.
  const Eigen::Vector3d r3 = (r1.normalized() + 5e-5 * r1.normalized().cross(r2).normalized()).normalized();
  EXPECT_FALSE(wahbaSvd({q * r1, q * r3}, {r1, r3}, {1.0, 1.0}).has_value());
}

// Seed 002: three lit sensors give the exact Sun vector (LS, Eq. 9); one lit
// sensor gives its own normal (minimum norm, Eq. 10).
TEST(AttitudeFilterInitialization, LsmnIsExactWithThreeLitFacesAndTheNormalWithOne) {
  auto css = gt1CoarseSunSensors();
  for (auto& c : css) c.fov_half_angle_rad = 1.5707963267948966;  // 90 deg: three faces lit
  const Eigen::Vector3d s = Eigen::Vector3d(0.5, -0.4, 0.7).normalized();
  std::vector<std::optional<double>> y;
  for (const auto& c : css) y.push_back(cssOutput(c, s, 1.0));
  const auto three = lsmnSunVector(css, y, 0.0);
  ASSERT_TRUE(three.has_value());
  EXPECT_EQ(three->lit, 3);
  EXPECT_LT((three->s_B - s).norm(), 1e-14);

  const Eigen::Vector3d s1 = Eigen::Vector3d(0.2, 0.1, 0.97).normalized();
  auto css60 = gt1CoarseSunSensors();
  std::vector<std::optional<double>> y1;
  for (const auto& c : css60) y1.push_back(cssOutput(c, s1, 1.0));
  const auto one = lsmnSunVector(css60, y1, 0.0);
  ASSERT_TRUE(one.has_value());
  EXPECT_EQ(one->lit, 1);
  EXPECT_LT((one->s_B - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(one->d_B.z(), s1.z(), 1e-15);  // the lit component is exact
  EXPECT_FALSE(lsmnSunVector(css60, std::vector<std::optional<double>>(6, 0.0), 0.0).has_value());
}

}  // namespace
}  // namespace ogns::attitude
