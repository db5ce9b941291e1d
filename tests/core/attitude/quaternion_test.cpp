#include "core/attitude/quaternion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ogns::attitude {
namespace {

constexpr double kPi = 3.14159265358979323846;

Quaternion randomQuaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quaternion(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// Markley & Crassidis (2014) Eq. 2.125: A(q) = (q4^2 - |q13|^2) I - 2 q4 [q13 x] + 2 q13 q13^T,
// written out here independently of Eigen.
Eigen::Matrix3d markleyAttitudeMatrix(const Eigen::Vector4d& q) {
  const Eigen::Vector3d v = q.head<3>();
  const double q4 = q(3);
  return (q4 * q4 - v.squaredNorm()) * Eigen::Matrix3d::Identity() - 2.0 * q4 * skew(v) +
         2.0 * v * v.transpose();
}

TEST(AttitudeQuaternion, QbnMapsInertialComponentsToBody) {
  // B is N rotated by +90 deg about z: the inertial x axis, seen from B, lies along -y_B.
  const Quaternion q_NB = quaternionFromRotationVector(Eigen::Vector3d(0, 0, kPi / 2));  // B axes in N
  const Quaternion q_BN = q_NB.conjugate();
  const Eigen::Vector3d x_B = q_BN * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_B.x(), 0.0, 1e-15);
  EXPECT_NEAR(x_B.y(), -1.0, 1e-15);
  EXPECT_TRUE(dcm(q_BN).isApprox(q_BN.toRotationMatrix()));
}

TEST(AttitudeQuaternion, MarkleyConversionReproducesTheirAttitudeMatrix) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Quaternion q = randomQuaternion(rng);
    const Eigen::Vector4d m = toMarkley(q);
    EXPECT_LT((markleyAttitudeMatrix(m) - dcm(q)).norm(), 1e-14);
    EXPECT_LT(errorAngle(fromMarkley(m), q), 1e-12);
  }
}

TEST(AttitudeQuaternion, ScalarFirstRoundTripIsCanonical) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100; ++i) {
    const Quaternion q = randomQuaternion(rng);
    const Eigen::Vector4d s = toScalarFirst(q);
    EXPECT_GE(s(0), 0.0);
    const Quaternion back = fromScalarFirst(s(0), s(1), s(2), s(3));
    EXPECT_LT(errorAngle(back, q), 1e-12);
    EXPECT_LT((dcm(back) - dcm(q)).norm(), 1e-14);
  }
}

TEST(AttitudeQuaternion, RotationVectorRoundTripAllAngles) {
  for (double angle : {0.0, 1e-12, 1e-6, 0.3, 1.0, 3.0, kPi - 1e-9}) {
    const Eigen::Vector3d a = angle * Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Vector3d back = rotationVector(quaternionFromRotationVector(a));
    EXPECT_LT((back - a).norm(), 1e-12 + 1e-12 * angle) << angle;
  }
}

// quaternionFromRotationVector takes a Taylor series below 0.1 rad: it must
// equal the closed form (cos, sin) to round-off on both sides of the switch.
TEST(AttitudeQuaternion, SmallAngleSeriesMatchesTheClosedForm) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
  for (double angle : {1e-9, 1e-4, 0.01, 0.05, 0.0999999, 0.1, 0.1000001}) {
    const Quaternion q = quaternionFromRotationVector(angle * axis);
    const double h = 0.5 * angle;
    EXPECT_NEAR(q.w(), std::cos(h), 2e-16) << angle;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(q.vec()(i), std::sin(h) * axis(i), 2e-16) << angle;
    EXPECT_NEAR(q.norm(), 1.0, 3e-16) << angle;
  }
}

TEST(AttitudeQuaternion, ErrorAngleIsAccurateForSmallAndLargeAngles) {
  const Quaternion q = Quaternion(0.3, -0.5, 0.7, 0.1).normalized();
  for (double angle : {1e-10, 1e-7, 0.01, 1.0, 2.5, kPi}) {
    const Quaternion p = applyError(q, angle * Eigen::Vector3d(0.2, 0.9, -0.4).normalized());
    EXPECT_NEAR(errorAngle(p, q), angle, 1e-13 + 1e-12 * angle) << angle;
    EXPECT_NEAR(errorAngle(q, p), angle, 1e-13 + 1e-12 * angle) << angle;
  }
  // q and -q are the same attitude.
  Quaternion minus = q;
  minus.coeffs() = -q.coeffs();
  EXPECT_LT(errorAngle(minus, q), 1e-15);
}

TEST(AttitudeQuaternion, ErrorVectorInvertsApplyErrorAndSmallErrorIsFirstOrderDcm) {
  const Quaternion q = Quaternion(0.9, 0.1, -0.3, 0.2).normalized();
  const Eigen::Vector3d d(1e-4, -2e-4, 3e-4);
  // Rounding only: a few ulp of |d| (1.3e-16 measured; 1e-16 was below that).
  EXPECT_LT((errorVector(applyError(q, d), q) - d).norm(), 1e-15);
  // dcm_true ~ (I + [d x]) dcm_est to second order.
  const Eigen::Matrix3d lin = (Eigen::Matrix3d::Identity() + skew(d)) * dcm(q);
  EXPECT_LT((dcm(applyError(q, d)) - lin).norm(), 2.0 * d.squaredNorm());
}

TEST(AttitudeQuaternion, PropagateMatchesTheDcmKinematics) {
  // d/dt dcm_BN = -[w x] dcm_BN: integrate it with many small Euler steps (RK4)
  // and compare with the exact constant-rate quaternion step.
  const Quaternion q0 = Quaternion(0.4, 0.2, -0.8, 0.3).normalized();
  const Eigen::Vector3d w(0.02, -0.05, 0.035);  // [rad/s]
  const double T = 30.0;
  Eigen::Matrix3d C = dcm(q0);
  const int n = 3000;
  const double h = T / n;
  auto f = [&](const Eigen::Matrix3d& m) -> Eigen::Matrix3d { return -skew(w) * m; };
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d k1 = f(C), k2 = f(C + 0.5 * h * k1), k3 = f(C + 0.5 * h * k2), k4 = f(C + h * k3);
    C += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((dcm(propagate(q0, w, T)) - C).norm(), 1e-11);
  // And the inertial vector seen from B turns opposite to the body rate.
  const Eigen::Vector3d r_N(1, 0, 0);
  // Central difference (truncation h^2 |w|^3 / 6 ~ 1e-11; the forward
  // difference's h |w|^2 / 2 = 1.9e-6 exceeded the 1e-6 tolerance).
  const double h1 = 1e-3;
  const Eigen::Vector3d b0 = q0 * r_N;
  const Eigen::Vector3d bp = propagate(q0, w, h1) * r_N, bm = propagate(q0, w, -h1) * r_N;
  EXPECT_LT(((bp - bm) / (2.0 * h1) - (-w.cross(b0))).norm(), 1e-6);
}

TEST(AttitudeQuaternion, DcmToQuaternionRoundTrip) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Quaternion q = randomQuaternion(rng);
    EXPECT_LT(errorAngle(dcmToQuaternion(dcm(q)), q), 1e-12);
    EXPECT_GE(dcmToQuaternion(dcm(q)).w(), 0.0);
  }
}

}  // namespace
}  // namespace ogns::attitude
