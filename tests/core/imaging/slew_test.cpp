// Slew limits from the wheels (seed 000 Eq. 5.17-5.18) and the minimum-time
// rest-to-rest eigenaxis slew (bang-coast-bang; seed 000 Eq. 5.16).

#include "core/imaging/slew.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace ogns::imaging {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Seed 000 Sec. 5.2.7 / 5.3.2: L_RW = 1.906e-3 N m s (1800 rpm), tau_max =
// 1.157e-3 N m, I_RSS = 2.605e-2 kg m^2 (one axis: a scalar inertia here).
AgilityConfig seed000() {
  AgilityConfig a;
  a.inertia_kgm2 = 2.605e-2 * Eigen::Matrix3d::Identity();
  a.wheel_momentum_nms = 1.906e-3;
  a.wheel_torque_nm = 1.157e-3;
  return a;
}

// Source: seed 000 Eq. 5.17 (4.19 deg/s) and Eq. 5.18 (2.54 deg/s^2), given
// to two decimals: tolerance 0.005 (half the last digit).
TEST(SlewLimitsRef, Seed000WheelLimits) {
  const SlewLimits l = slewLimitsAnyAxis(seed000());
  EXPECT_NEAR(l.max_rate_radps / kDeg, 4.19, 0.005);
  EXPECT_NEAR(l.max_accel_radps2 / kDeg, 2.54, 0.005);
  const SlewLimits lx = slewLimitsAboutAxis(seed000(), Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(lx.max_rate_radps, l.max_rate_radps, 1e-15);
}

// Source: seed 000 Sec. 5.3.2 and 5.3.5: 20 and 30 deg slews at a set-point
// acceleration of 0.100 deg/s^2 (bang-bang, Eq. 5.16) peak at 1.41 and
// 1.732 deg/s (given to 3 and 4 digits: tolerance half the last digit).
TEST(SlewLimitsRef, Seed000TwentyAndThirtyDegreeTrajectories) {
  AgilityConfig a = seed000();
  a.accel_cap_radps2 = 0.100 * kDeg;
  const SlewLimits l = slewLimitsAnyAxis(a);
  EXPECT_NEAR(minimumTimeProfile(20 * kDeg, l).peak_rate_radps / kDeg, 1.41, 0.005);
  EXPECT_NEAR(minimumTimeProfile(30 * kDeg, l).peak_rate_radps / kDeg, 1.732, 0.0005);
  EXPECT_DOUBLE_EQ(minimumTimeProfile(20 * kDeg, l).coast_time_s, 0.0);  // never reaches 4.19 deg/s
}

TEST(SlewLimits, EigenaxisInertiaIsTheNormOfJe) {
  AgilityConfig a = seed000();
  a.inertia_kgm2 = Eigen::Vector3d(0.01, 0.02, 0.04).asDiagonal();
  EXPECT_NEAR(slewLimitsAboutAxis(a, Eigen::Vector3d::UnitX()).max_rate_radps, 1.906e-3 / 0.01, 1e-15);
  EXPECT_NEAR(slewLimitsAboutAxis(a, Eigen::Vector3d::UnitZ()).max_accel_radps2, 1.157e-3 / 0.04, 1e-15);
  EXPECT_NEAR(slewLimitsAnyAxis(a).max_rate_radps, 1.906e-3 / 0.04, 1e-15);
  const Eigen::Vector3d e = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_NEAR(slewLimitsAboutAxis(a, e).max_rate_radps, 1.906e-3 / (a.inertia_kgm2 * e).norm(), 1e-15);
  a.rate_cap_radps = 0.01;
  EXPECT_DOUBLE_EQ(slewLimitsAboutAxis(a, e).max_rate_radps, 0.01);
}

TEST(SlewLimits, BadAgilityNamesTheField) {
  auto field = [](const AgilityConfig& a) {
    try {
      validateAgility(a);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      return e.context().field;
    }
    return std::string("none");
  };
  EXPECT_EQ(field(seed000()), "none");
  AgilityConfig a = seed000();
  a.inertia_kgm2(2, 2) = -1.0;
  EXPECT_EQ(field(a), "inertia_kgm2");
  a = seed000();
  a.inertia_kgm2(0, 1) = 0.5;  // not symmetric
  EXPECT_EQ(field(a), "inertia_kgm2");
  a.inertia_kgm2(1, 0) = 0.5;  // symmetric, indefinite (0.026 - 0.5 < 0)
  EXPECT_EQ(field(a), "inertia_kgm2");
  a = seed000();
  a.wheel_momentum_nms = -1e-3;
  EXPECT_EQ(field(a), "wheel_momentum_nms");
  a = seed000();
  a.wheel_torque_nm = 0.0;
  EXPECT_EQ(field(a), "wheel_torque_nm");
  a = seed000();
  a.rate_cap_radps = -0.1;
  EXPECT_EQ(field(a), "max_rate_deg_s");
}

TEST(BangCoastBang, TriangleAndTrapezoidAreMinimumTimeAndWithinLimits) {
  const SlewLimits l{0.05, 0.01};  // w^2/a = 0.25 rad
  for (double angle : {0.0, 0.01, 0.2, 0.25, 0.3, 1.0, 3.1}) {
    const BangCoastBang p = minimumTimeProfile(angle, l);
    const double expected = angle <= 0.25 ? 2.0 * std::sqrt(angle / 0.01) : 0.05 / 0.01 + angle / 0.05;
    EXPECT_NEAR(p.duration(), expected, 1e-12) << angle;
    EXPECT_LE(p.peak_rate_radps, l.max_rate_radps * (1 + 1e-12));
    // the profile integrates: Simpson on the rate, Euler-free check of the angle
    const int n = 2000;
    const double h = p.duration() / n;
    double integral = 0.0, max_rate = 0.0, max_acc = 0.0;
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) * h;
      integral += p.rateAt(t) * h;  // midpoint: exact for the linear and constant pieces except at the knots
      max_rate = std::max(max_rate, std::abs(p.rateAt(t)));
      max_acc = std::max(max_acc, std::abs(p.accelAt(t)));
      EXPECT_LE(p.angleAt(t), p.angleAt(t + h) + 1e-15);  // monotone
    }
    EXPECT_NEAR(integral, angle, 1e-3 * std::max(angle, 1e-3));
    EXPECT_NEAR(p.angleAt(p.duration()), angle, 1e-15);
    EXPECT_NEAR(p.angleAt(0.5 * p.duration()), 0.5 * angle, 1e-12);
    EXPECT_LE(max_rate, l.max_rate_radps * (1 + 1e-12));
    EXPECT_LE(max_acc, l.max_accel_radps2);
  }
  EXPECT_THROW(minimumTimeProfile(-0.1, l), Error);
  EXPECT_THROW(minimumTimeProfile(0.1, SlewLimits{0.0, 0.01}), Error);
}

TEST(EigenaxisSlew, EndsOnTargetAndItsRateIntegratesToTheAttitude) {
  AgilityConfig a = seed000();
  a.inertia_kgm2 = Eigen::Vector3d(0.02, 0.03, 0.05).asDiagonal();
  const attitude::Quaternion q0 = attitude::quaternionFromRotationVector(Eigen::Vector3d(0.3, -0.2, 1.0));
  const attitude::Quaternion q1 = attitude::quaternionFromRotationVector(Eigen::Vector3d(-1.2, 0.4, 0.1));
  const EigenaxisSlew s(q0, q1, a);
  EXPECT_LT(attitude::errorAngle(s.attitudeAt(0.0), q0), 1e-12);
  EXPECT_LT(attitude::errorAngle(s.attitudeAt(s.duration()), q1), 1e-12);
  EXPECT_NEAR(s.angle(), attitude::errorAngle(q1, q0), 1e-12);
  const SlewLimits l = slewLimitsAboutAxis(a, s.axis());
  // Integrate the body rate with quaternion.h's exact constant-rate step.
  attitude::Quaternion q = q0;
  const int n = 20000;
  const double h = s.duration() / n;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d w = s.rateAt((k + 0.5) * h);
    EXPECT_LE(w.norm(), l.max_rate_radps * (1 + 1e-12));
    EXPECT_LE(s.accelAt((k + 0.5) * h).norm(), l.max_accel_radps2 * (1 + 1e-12));
    q = attitude::propagate(q, w, h);
  }
  EXPECT_LT(attitude::errorAngle(q, q1), 1e-6);
  EXPECT_NEAR(slewDuration(q0, q1, a), s.duration(), 1e-12);
  EXPECT_DOUBLE_EQ(EigenaxisSlew(q0, q0, a).duration(), 0.0);
}

}  // namespace
}  // namespace ogns::imaging
