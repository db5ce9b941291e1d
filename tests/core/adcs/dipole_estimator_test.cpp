// ResidualDipoleLsEstimator (core/adcs/dipole_estimator.h): recovers a
// body-fixed residual dipole (and a constant body torque) from the rate
// change of a rigid body tumbling in a field that turns in inertial space,
// with a known commanded dipole on top.
#include <cmath>

#include <gtest/gtest.h>

#include "core/adcs/dipole_estimator.h"
#include "core/attitude/rigid_body.h"
#include "core/error.h"

namespace ogns::adcs {
namespace {

struct EstimateRun {
  Eigen::Vector3d m, tau;
  double info;
};

// Field of 40 uT turning about an inclined axis at twice the orbit rate
// (what a LEO dipole field does), body at 0.5 deg/s, commanded dipole a slow
// sinusoid; RK4 at 0.1 s, control period 0.5 s, windows of 40 periods.
EstimateRun simulate(const Eigen::Vector3d& m_r, const Eigen::Vector3d& tau_b, bool estimate_bias, double gyro_noise) {
  const Eigen::Matrix3d J = attitude::istsat1InertiaStowed();
  const attitude::RigidBody body(J);
  attitude::RigidBodyState st;
  st.omega_BN_B = Eigen::Vector3d(1.0, -0.5, 0.7).normalized() * 0.5 * 3.14159265358979323846 / 180.0;
  auto B_N = [](double t) {
    const double a = 2.0 * 1.13e-3 * t;
    return Eigen::Vector3d(40e-6 * std::cos(a), 40e-6 * std::sin(a) * 0.8, 40e-6 * std::sin(a) * 0.6 + 10e-6);
  };
  ResidualDipoleLsEstimator est(J, 40, estimate_bias);
  const double T = 0.5;
  unsigned seed = 12345u;
  auto noise = [&]() {  // deterministic uniform deviate in [-1, 1] times sqrt(3) (unit variance)
    seed = seed * 1664525u + 1013904223u;
    return (static_cast<double>(seed >> 8) / 8388608.0 - 1.0) * std::sqrt(3.0);
  };
  auto meas = [&](const Eigen::Vector3d& w) { return Eigen::Vector3d(w + gyro_noise * Eigen::Vector3d(noise(), noise(), noise())); };
  Eigen::Vector3d w_prev = meas(st.omega_BN_B);
  for (int k = 0; k < 4000; ++k) {
    const double t = k * T;
    const Eigen::Vector3d m_c = 2e-3 * Eigen::Vector3d(std::sin(t / 300.0), std::cos(t / 170.0), 0.5);
    const Eigen::Vector3d B0 = st.q_BN * B_N(t);
    const attitude::TorqueFunction f = [&](double ts, const attitude::RigidBodyState& x) {
      attitude::BodyTorques q;
      const Eigen::Vector3d B = x.q_BN * B_N(ts);
      q.tau_ext_B = (m_c + m_r).cross(B) + tau_b;
      return q;
    };
    for (int j = 0; j < 5; ++j) st = body.step(st, t + j * 0.1, 0.1, f);
    const Eigen::Vector3d B1 = st.q_BN * B_N(t + T);
    const Eigen::Vector3d w1 = meas(st.omega_BN_B);
    est.addPeriod(T, w_prev, w1, B0, B1, m_c, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    w_prev = w1;
  }
  return {est.dipole(), est.torqueBias(), est.minInformation()};
}

// Noise-free: the only error is the trapezoid rule over a period. Tolerance
// 1e-3 relative (measured ~1e-5).
TEST(AdcsDipoleEstimator, RecoversDipoleNoiseFree) {
  const Eigen::Vector3d m_r(5e-3, -2e-3, 1e-3);
  const EstimateRun r = simulate(m_r, Eigen::Vector3d::Zero(), false, 0.0);
  EXPECT_GT(r.info, 0.0);
  EXPECT_LT((r.m - m_r).norm(), 1e-3 * m_r.norm()) << r.m.transpose();
}

// A constant body torque of 2e-8 N m biases the dipole-only estimate; with the
// bias states both are recovered (tolerances 1 % of m_r, 5 % of tau_b).
TEST(AdcsDipoleEstimator, TorqueBiasStatesRemoveTheBias) {
  const Eigen::Vector3d m_r(5e-3, 0.0, 0.0), tau_b(1e-8, -2e-8, 0.5e-8);
  const EstimateRun no_bias = simulate(m_r, tau_b, false, 0.0);
  const EstimateRun with_bias = simulate(m_r, tau_b, true, 0.0);
  EXPECT_GT((no_bias.m - m_r).norm(), 0.02 * m_r.norm());
  EXPECT_LT((with_bias.m - m_r).norm(), 0.01 * m_r.norm()) << with_bias.m.transpose();
  EXPECT_LT((with_bias.tau - tau_b).norm(), 0.05 * tau_b.norm()) << with_bias.tau.transpose();
}

// Gyro white noise of 2.5e-4 rad/s per sample (the MPU-9250 figure at 2 Hz):
// still within 3 % after 2000 s.
TEST(AdcsDipoleEstimator, RecoversDipoleWithGyroNoise) {
  const Eigen::Vector3d m_r(5e-3, 0.0, 0.0);
  const EstimateRun r = simulate(m_r, Eigen::Vector3d::Zero(), false, 2.5e-4);
  EXPECT_LT((r.m - m_r).norm(), 0.03 * m_r.norm()) << r.m.transpose();
}

TEST(AdcsDipoleEstimator, RejectsBadWindow) {
  EXPECT_THROW(ResidualDipoleLsEstimator(Eigen::Matrix3d::Identity(), 0, false), Error);
  EXPECT_THROW(ResidualDipoleLsEstimator(Eigen::Matrix3d::Identity(), 10, false, 1.5), Error);
}

}  // namespace
}  // namespace ogns::adcs
