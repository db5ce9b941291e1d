// Issue 16: the reaction-wheel tracking controller (core/adcs/tracking_controller.h)
// on a torque-free rigid body with three LORIS wheels: regulation, tracking
// of a constant-rate reference (feed-forward removes the lag a PD leaves),
// the wheel array's allocation and friction feed-forward, bad inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "core/adcs/tracking_controller.h"
#include "core/attitude/rigid_body.h"
#include "core/error.h"
#include "core/imaging/plan_flythrough.h"

namespace ogns::adcs {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct LoopRun {
  double final_error_rad = 0.0;
  double max_error_after_rad = 0.0;  // after `settle` seconds
  Eigen::Vector3d final_h = Eigen::Vector3d::Zero();
};

// Closed loop at 10 Hz, 2 RK4 substeps, reference about a fixed axis:
// q_R(t) = exp(-(w_ref t + a_ref t^2 / 2)) (body rate w_ref + a_ref t; w_ref
// and a_ref parallel or zero).
LoopRun fly(const TrackingGains& gains, const attitude::Quaternion& q_start, const Eigen::Vector3d& w_ref, double span_s,
        double settle_s, double friction_scale = 1.0, const Eigen::Vector3d& a_ref = Eigen::Vector3d::Zero()) {
  const Eigen::Matrix3d J = Eigen::Vector3d(0.020, 0.026, 0.030).asDiagonal();
  const attitude::RigidBody body(J);
  TrackingController ctrl(J, gains);
  const ReactionWheelArray wheels(Eigen::Matrix3d::Identity(), imaging::lorisFlightWheel());
  const double T = 0.1;
  attitude::RigidBodyState st;
  st.q_BN = q_start;
  LoopRun r;
  for (int k = 0;; ++k) {
    const double t = k * T;
    AttitudeReference ref;
    ref.q_RN = attitude::quaternionFromRotationVector(-(w_ref * t + 0.5 * a_ref * t * t));
    ref.omega_RN_R = w_ref + a_ref * t;
    ref.alpha_RN_R = a_ref;
    const double e = attitude::errorAngle(st.q_BN, ref.q_RN);
    if (t >= settle_s) r.max_error_after_rad = std::max(r.max_error_after_rad, e);
    r.final_error_rad = e;
    if (t >= span_s) break;
    const Eigen::VectorXd w = wheels.speeds(st.h_wheels_B);
    const TrackingOutput u = ctrl.step(st.q_BN, st.omega_BN_B, st.h_wheels_B, ref, T);
    const Eigen::VectorXd i = wheels.currents(-u.torque_B, w, friction_scale);
    const attitude::TorqueFunction tf = [&](double, const attitude::RigidBodyState& x) {
      attitude::BodyTorques tq;
      tq.tau_wheels_B = wheels.netTorque(i, wheels.speeds(x.h_wheels_B));
      return tq;
    };
    st = body.step(body.step(st, 0.0, T / 2, tf), T / 2, T / 2, tf);
  }
  r.final_h = st.h_wheels_B;
  return r;
}

TEST(TrackingController, RegulatesATenDegreeErrorThroughTheWheels) {
  // wn = 1 rad/s, zeta = 0.9: the error falls by e^-(zeta wn t) ~ 1.2e-4 in
  // 10 s; after 15 s a 10 deg error is < 0.01 deg (wheel friction fully fed
  // forward, no disturbance).
  const attitude::Quaternion q0 = attitude::quaternionFromRotationVector(Eigen::Vector3d(1, -2, 0.5).normalized() * 10 * kDeg);
  const LoopRun r = fly(TrackingGains{}, q0, Eigen::Vector3d::Zero(), 15.0, 15.0);
  EXPECT_LT(r.final_error_rad, 0.01 * kDeg);
}

TEST(TrackingController, FeedForwardRemovesTheLagOfAnAcceleratingReference) {
  // A reference accelerating at a = 0.1 deg/s^2 about z (from 0.2 deg/s):
  // a PD alone lags by a / wn^2 = 0.1 deg in steady state (the loop is
  // type 2 in the rate error, so a constant rate alone leaves no lag);
  // with the J wdot_d feed-forward the error after 10 s is < 0.01 deg
  // (measured 0.0055 deg: the friction of a wheel accelerating at 5 rad/s^2
  // changes within the 0.1 s hold, ~2e-6 N m / (J wn^2)).
  const Eigen::Vector3d w(0.0, 0.0, 0.2 * kDeg), a(0.0, 0.0, 0.1 * kDeg);
  TrackingGains g;
  const LoopRun ff = fly(g, attitude::Quaternion::Identity(), w, 20.0, 10.0, 1.0, a);
  EXPECT_LT(ff.max_error_after_rad, 0.01 * kDeg);
  g.feed_forward = false;
  const LoopRun pd = fly(g, attitude::Quaternion::Identity(), w, 20.0, 10.0, 1.0, a);
  EXPECT_GT(pd.final_error_rad, 0.08 * kDeg);
  EXPECT_LT(pd.final_error_rad, 0.12 * kDeg);
}

TEST(TrackingController, UncompensatedFrictionLeavesAnErrorFeedForwardRemoves) {
  // Without the friction feed-forward the Coulomb friction (~1.4e-3 N m,
  // the size of the wheel torque) acts as a disturbance the PD alone must
  // hold: a visible steady error on a rotating reference.
  const Eigen::Vector3d w(0.0, 0.0, 1.0 * kDeg);
  const LoopRun comp = fly(TrackingGains{}, attitude::Quaternion::Identity(), w, 20.0, 10.0, 1.0);
  const LoopRun none = fly(TrackingGains{}, attitude::Quaternion::Identity(), w, 20.0, 10.0, 0.0);
  EXPECT_LT(comp.max_error_after_rad, 1e-3 * kDeg);
  EXPECT_GT(none.max_error_after_rad, 10.0 * comp.max_error_after_rad + 1e-3 * kDeg);
}

TEST(TrackingController, IntegralActionRemovesTheErrorOfAFrictionModelError) {
  // Friction fed forward at 80 % of the plant's: ~3e-4 N m left to the loop,
  // a steady error tau / (J wn^2) ~ 0.6 deg with PD only; with the integral
  // pole p = 0.3 rad/s the error after 40 s is < 0.05 deg.
  const Eigen::Vector3d w(0.0, 0.0, 1.0 * kDeg);
  TrackingGains g;
  const LoopRun pd = fly(g, attitude::Quaternion::Identity(), w, 40.0, 30.0, 0.8);
  EXPECT_GT(pd.final_error_rad, 0.3 * kDeg);
  g.integral_pole_radps = 0.3;
  const LoopRun pid = fly(g, attitude::Quaternion::Identity(), w, 40.0, 30.0, 0.8);
  EXPECT_LT(pid.final_error_rad, 0.05 * kDeg);
}

TEST(ReactionWheelArray, AllocatesTorqueAndFeedsFrictionForward) {
  const WheelParameters p = imaging::lorisFlightWheel();
  const ReactionWheelArray a(Eigen::Matrix3d::Identity() * 2.0, p);  // axes normalised
  const Eigen::Vector3d tau(2e-4, -5e-4, 1e-4);
  const Eigen::VectorXd w = Eigen::Vector3d(50.0, -20.0, 0.5);
  const Eigen::VectorXd i = a.currents(tau, w);
  EXPECT_LT((a.netTorque(i, w) - tau).norm(), 1e-15);
  // momentum <-> speeds
  EXPECT_LT((a.speeds(a.momentum(w)) - w).norm(), 1e-9);
  // current limit: a demand of 10x the motor's torque is cut at 0.85 A
  const Eigen::VectorXd big = a.currents(Eigen::Vector3d(0.05, 0, 0), w);
  EXPECT_NEAR(a.appliedCurrents(big, w)[0], p.current_limit_A, 1e-15);
  // speed cut: at the speed limit a command that would speed up is zeroed
  const Eigen::VectorXd top = Eigen::Vector3d(p.speed_limit_radps, 0, 0);
  EXPECT_EQ(a.appliedCurrents(Eigen::Vector3d(0.1, 0, 0), top)[0], 0.0);
  // a four-wheel pyramid: the minimum-norm split still delivers the torque
  Eigen::Matrix<double, 3, 4> pyr;
  const double c = std::cos(54.74 * kDeg), s = std::sin(54.74 * kDeg);
  pyr << s, 0, -s, 0, 0, s, 0, -s, c, c, c, c;
  const ReactionWheelArray a4(pyr, p);
  const Eigen::VectorXd w4 = Eigen::Vector4d(10, -10, 30, 0);
  EXPECT_LT((a4.netTorque(a4.currents(tau, w4), w4) - tau).norm(), 1e-15);
}

TEST(TrackingController, BadInputsNameTheField) {
  auto field = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.context().field;
    }
    return std::string("no error");
  };
  TrackingGains g;
  EXPECT_EQ(field([&] { TrackingController(Eigen::Matrix3d::Zero(), g); }), "inertia_kgm2");
  g.natural_frequency_radps = 0.0;
  EXPECT_EQ(field([&] { TrackingController(Eigen::Matrix3d::Identity(), g); }), "natural_frequency_radps");
  g = TrackingGains{};
  g.integral_pole_radps = -0.1;
  EXPECT_EQ(field([&] { TrackingController(Eigen::Matrix3d::Identity(), g); }), "integral_pole_radps");
  g = TrackingGains{};
  g.damping = -1.0;
  EXPECT_EQ(field([&] { TrackingController(Eigen::Matrix3d::Identity(), g); }), "damping");
  Eigen::Matrix3d planar = Eigen::Matrix3d::Identity();
  planar.col(2) = planar.col(0);
  EXPECT_EQ(field([&] { ReactionWheelArray(planar, WheelParameters{}); }), "wheel_axes");
  EXPECT_EQ(field([&] { ReactionWheelArray(Eigen::Matrix<double, 3, 2>::Identity(), WheelParameters{}); }), "wheel_axes");
}

}  // namespace
}  // namespace ogns::adcs
