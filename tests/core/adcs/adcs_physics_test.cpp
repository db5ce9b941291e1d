// Physics checks of the ADCS dynamics (issue 15 "Done when"): momentum
// conservation with wheels, the gravity-gradient pitch libration period, and
// the B-dot energy balance.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/adcs/adcs_simulator.h"
#include "core/attitude/rigid_body.h"
#include "tests/core/adcs/adcs_test_env.h"

namespace ogns::adcs {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// No torques: H_N = q^-1 (J w + h_wheels) constant. Tolerance 1e-9 relative
// over a day (issue 15) at a 0.1 s RK4 step and 3 deg/s with 1e-4 N m s of
// wheel momentum (a quarter of the seed-000 wheel's storage).
TEST(AdcsPhysics, AngularMomentumWithWheelsConservedOverADay) {
  const attitude::RigidBody body(attitude::istsat1InertiaStowed());
  attitude::RigidBodyState s;
  s.omega_BN_B = Eigen::Vector3d(2.0, -1.5, 1.0).normalized() * 3.0 * kDeg;
  s.h_wheels_B = Eigen::Vector3d(1e-4, 0.0, 0.0);
  const Eigen::Vector3d H0 = body.angularMomentumN(s);
  const attitude::RigidBodyState s1 = body.propagate(s, 0.0, 86400.0, 0.1);
  const double rel = (body.angularMomentumN(s1) - H0).norm() / H0.norm();
  std::printf("momentum drift over a day: %.3e relative\n", rel);
  EXPECT_LT(rel, 1e-9);
}

// Small pitch libration about the orbit normal in LVLH under gravity
// gradient: theta'' + 3 n^2 (J_x - J_z) / J_y theta = 0 (Markley & Crassidis
// 2014 Sec. 3.3.6.1; Hughes 2004 ch. 9), period 2 pi / (n sqrt(3 (Jx - Jz)/Jy)).
// Tolerance 1 % (issue 15).
TEST(AdcsPhysics, GravityGradientPitchLibrationPeriod) {
  double P = 0.0;
  const double dt = 1.0;
  auto env = testenv::circular(400e3, 51.6 * kDeg, dt, 4 * 5600, &P);
  AdcsScenario sc;
  sc.inertia_B = Eigen::Vector3d(2.5e-3, 3.0e-3, 1.0e-3).asDiagonal();
  sc.control = false;
  sc.aerodynamic = sc.solar_pressure = false;
  sc.control_period_s = dt;
  sc.substeps = 4;
  // Start in LVLH pitched by 2 deg about y_O, with the orbital rate.
  const attitude::Quaternion q_ON = lvlhAttitude(env[0].r_N, env[0].v_N);
  const attitude::Quaternion dq = attitude::quaternionFromRotationVector(Eigen::Vector3d(0, -2.0 * kDeg, 0));
  sc.q0_BN = dq * q_ON;
  sc.omega0_BN_B = sc.q0_BN * lvlhRateN(env[0].r_N, env[0].v_N);
  const AdcsResult r = simulateAdcs(sc, env, P, nullptr);
  std::vector<double> crossings;
  double prev = 0.0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const attitude::Quaternion q_BO = r.samples[k].q_BN * lvlhAttitude(env[k].r_N, env[k].v_N).conjugate();
    const double pitch = attitude::rotationVector(attitude::canonical(q_BO)).y();
    if (k > 0 && (pitch > 0.0) != (prev > 0.0)) {
      crossings.push_back(static_cast<double>(k - 1) * dt + dt * prev / (prev - pitch));
    }
    prev = pitch;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double n = 2.0 * 3.14159265358979323846 / P;
  const double analytic = 2.0 * 3.14159265358979323846 / (n * std::sqrt(3.0 * (2.5 - 1.0) / 3.0));
  std::printf("pitch libration period: measured %.1f s, analytic %.1f s\n", measured, analytic);
  EXPECT_NEAR(measured, analytic, 0.01 * analytic);
}

// With only the magnetorquer torque, its mechanical work int tau.w dt equals
// the change of the kinetic energy (both computed independently: the work on
// the substeps by the trapezoid rule, the energy from the states), and B-dot
// and gyro feedback both dissipate. Tolerance 1e-3 relative (trapezoid error).
TEST(AdcsPhysics, DetumbleWorkEqualsKineticEnergyChange) {
  double P = 0.0;
  auto env = testenv::circular(400e3, 51.6 * kDeg, 0.5, 2400, &P);
  for (DetumbleLaw law : {DetumbleLaw::kBdot, DetumbleLaw::kBangBangBdot, DetumbleLaw::kGyroFeedback}) {
    AdcsScenario sc;
    sc.inertia_B = attitude::istsat1InertiaStowed();
    sc.omega0_BN_B = Eigen::Vector3d(1.0, -2.0, 1.5).normalized() * 10.0 * kDeg;
    sc.detumble_law = law;
    sc.pointing = false;
    sc.gravity_gradient = sc.aerodynamic = sc.solar_pressure = false;
    sc.substeps = 10;
    const AdcsResult r = simulateAdcs(sc, env, P, nullptr);
    const auto& s = r.summary;
    std::printf("law %d: dKE %.4e J  work %.4e J  rate %.2f -> %.2f deg/s\n", static_cast<int>(law),
                s.kinetic_energy_change_J, s.control_work_J, r.samples.front().omega_BN_B.norm() / kDeg,
                r.samples.back().omega_BN_B.norm() / kDeg);
    EXPECT_LT(s.kinetic_energy_change_J, 0.0);
    EXPECT_NEAR(s.control_work_J, s.kinetic_energy_change_J, 1e-3 * std::abs(s.kinetic_energy_change_J));
  }
}

// Residual-dipole compensation: with zero PD gains the actuators deliver
// exactly -m_r (duty 0.038, above the Eq. 4.21 limit), so the net magnetic
// torque vanishes and the kinetic energy stays put; without it the dipole
// torque changes it.
TEST(AdcsPhysics, ResidualDipoleCompensationCancelsTheTorque) {
  double P = 0.0;
  auto env = testenv::circular(400e3, 0.9, 0.5, 4000, &P);
  AdcsScenario sc;
  sc.inertia_B = attitude::istsat1InertiaStowed();
  sc.start_in_pointing = true;
  sc.pd_gains = {0.0, 0.0};
  sc.gravity_gradient = sc.aerodynamic = sc.solar_pressure = false;
  sc.omega0_BN_B = Eigen::Vector3d(0.3, -0.2, 0.5) * kDeg;
  sc.residual_dipole_B = Eigen::Vector3d(0.005, 0.0, 0.0);
  sc.dipole_compensation_B = sc.residual_dipole_B;
  const double ke0 = 0.5 * sc.omega0_BN_B.dot(sc.inertia_B * sc.omega0_BN_B);
  EXPECT_LT(std::abs(simulateAdcs(sc, env, P, nullptr).summary.kinetic_energy_change_J), 1e-9 * ke0);
  sc.dipole_compensation_B.setZero();
  EXPECT_GT(std::abs(simulateAdcs(sc, env, P, nullptr).summary.kinetic_energy_change_J), 1e-3 * ke0);
}

// Quaternion-feedback PD with magnetorquers (seed 001 Eq. 6.19/6.20), default
// gains, no disturbances, dipole field at 51.6 deg: from a 31 deg error the
// nadir error falls below 12 deg within 11000 s (about two orbits).
TEST(AdcsPhysics, PdPointingConvergesWithoutDisturbances) {
  double P = 0.0;
  auto env = testenv::circular(400e3, 0.9, 0.5, 24000, &P);
  AdcsScenario sc;
  sc.inertia_B = attitude::istsat1InertiaStowed();
  sc.start_in_pointing = true;
  sc.gravity_gradient = sc.aerodynamic = sc.solar_pressure = false;
  sc.q0_BN = attitude::quaternionFromRotationVector(Eigen::Vector3d(0.2, -0.3, 0.4)) * lvlhAttitude(env[0].r_N, env[0].v_N);
  sc.omega0_BN_B = sc.q0_BN * lvlhRateN(env[0].r_N, env[0].v_N);
  const AdcsResult r = simulateAdcs(sc, env, P, nullptr);
  EXPECT_GT(r.samples.front().nadir_error_rad, 20.0 * kDeg);
  EXPECT_LT(r.samples[22000].nadir_error_rad, 12.0 * kDeg);
}

}  // namespace
}  // namespace ogns::adcs

namespace ogns::adcs {
namespace {

// interpolateEnvironment: a 5 s table of the circular test orbit refined x10
// against the table computed directly at 0.5 s. Tolerance 3e-5 relative in
// r and B (the header's bound: chord of a 0.33 deg arc).
TEST(AdcsEnvironmentInterpolation, FiveSecondTableToHalfSecond) {
  const auto coarse = testenv::circular(400e3, 0.9, 5.0, 200);
  const auto fine = testenv::circular(400e3, 0.9, 0.5, 1991);
  const auto got = interpolateEnvironment(coarse, 10);
  ASSERT_EQ(got.size(), fine.size());
  double er = 0.0, eb = 0.0;
  for (std::size_t k = 0; k < fine.size(); ++k) {
    er = std::max(er, (got[k].r_N - fine[k].r_N).norm() / fine[k].r_N.norm());
    eb = std::max(eb, (got[k].B_N - fine[k].B_N).norm() / fine[k].B_N.norm());
  }
  std::printf("interpolated 5 s -> 0.5 s: max rel error r %.2e, B %.2e\n", er, eb);
  EXPECT_LT(er, 3e-5);
  EXPECT_LT(eb, 3e-5);
  EXPECT_THROW(interpolateEnvironment(coarse, 0), std::exception);
}

}  // namespace
}  // namespace ogns::adcs
