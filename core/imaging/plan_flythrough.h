#pragma once
// Flying an imaging plan's attitude profile through the reaction-wheel
// dynamics (issue 16 "done when": the boresight within 0.5 deg of each
// target for >= 95 % of each image window, reported per flyby).
//
// One flight per imageable flyby, from lead_s before its slew starts to the
// end of its image window (momentum management between images is not
// simulated: each flight starts ON the reference, at the reference rate,
// with the wheels holding the opposite momentum, total angular momentum 0).
// Per control period T (zero-order hold):
//   reference  q_RN, omega_RN_R of the plan at t_k (imaging_planner.h
//              attitudeAt: slews analytic, tracking by central difference);
//              feed-forward acceleration (omega_r(t_k+1) - omega_r(t_k)) / T,
//              the mean over the period (exact for a held torque);
//   sensors    attitude = truth (x) a random small rotation of sigma
//              star_tracker_sigma_rad per axis; rate + white noise of
//              gyro_sigma_radps per axis and sample; wheel speeds + white
//              noise wheel_speed_sigma_radps (no estimator: the measurement
//              is what the controller sees);
//   control    adcs::TrackingController (quaternion-error PID + feed-forward
//              of the reference rate and acceleration and of omega x H; the
//              integral reset at the start of each flight),
//              wheel torques -> currents with the friction model's
//              feed-forward (ReactionWheelArray, friction_compensation scale),
//              + white current noise current_noise_sigma_A (actuator), then
//              the driver's current limit and speed cut;
//   plant      attitude::RigidBody gyrostat, RK4 in `substeps` steps, wheel
//              net torques K_tau i - f(w) at every stage (seed 000 Eq. 5.14
//              friction), disturbances at every stage: gravity gradient,
//              aerodynamic (adcs::valladoDensity at |r| - R_e, orbital
//              velocity, seed 001 Eq. 3.9a), solar radiation pressure
//              (flat plate, Sun and shadow evaluated once per flight: the
//              Sun moves 0.001 deg in 100 s), residual dipole m_r x B with
//              B a centred tilted dipole (IGRF 2005 degree 1: g10 = -29556.8,
//              g11 = -1671.8, h11 = 5080.0 nT; |B| within ~30 % of IGRF, which
//              is enough for a disturbance of 1e-7 N m);
//   metric     at each t_k inside [image_start, image_end]: the angle between
//              the TRUE boresight and the line of sight to the target; the
//              share of samples within `tolerance_rad`.
// Units SI; randomness: std::mt19937_64 seeded with `seed`, Box-Muller
// normals (deterministic for a seed).

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/adcs/disturbance_torques.h"
#include "core/adcs/reaction_wheel.h"
#include "core/adcs/tracking_controller.h"
#include "core/flyby/target.h"
#include "core/imaging/imaging_planner.h"

namespace ogns::imaging {

// Seed 000's LORIS wheel for the flight: Table 7 (-500 mA row) friction and
// torque constant, the CAD inertia 1.011e-5 kg m^2 (Sec. 5.2.7: with the
// 1800 rpm limit it stores exactly L_RW = 1.906e-3 N m s, the Eq. 5.17
// momentum the planner's slews use) and the 850 mA short-term current limit
// (Table 12 test 5; the 560 mA steady limit cannot hold 1800 rpm against
// the Table 7 friction).
adcs::WheelParameters lorisFlightWheel();

// The LORIS flight wheel sized to a plan's agility (for platforms other
// than seed 000's): inertia scaled by L_RW / 1.906e-3 N m s (the momentum at
// the same 1800 rpm limit equals the planner's L_RW), torque constant and
// friction by tau_max / 1.157e-3 N m (the same current limit gives the
// planner's torque with the same margin over friction). Identity for the
// seed-000 platform.
adcs::WheelParameters flightWheelFor(const AgilityConfig& agility);

// wn = 1 rad/s, zeta = 0.9, integral pole 0.3 rad/s (removes the steady
// error a friction-model error leaves: tests/server/imaging_grace_test.cpp).
adcs::TrackingGains defaultFlightGains();

struct FlythroughConfig {
  double control_period_s = 0.1;  // T [s]
  int substeps = 2;               // RK4 steps per period [-]
  double lead_s = 20.0;           // flight starts this long before the slew [s]
  adcs::TrackingGains gains = defaultFlightGains();
  adcs::WheelParameters wheel = lorisFlightWheel();
  Eigen::Matrix3Xd wheel_axes_B = Eigen::Matrix3d::Identity();  // 3 orthogonal wheels
  double friction_compensation = 1.0;  // scale of the friction feed-forward (1 = the plant's model) [-]
  // sensors and actuator noise (1 sigma, white per control sample)
  double star_tracker_sigma_rad = 10.0 / 206264.806;  // 10 arcsec per axis [rad]
  double gyro_sigma_radps = 1.0e-5;                   // [rad/s]
  double wheel_speed_sigma_radps = 0.1;               // tachometer [rad/s]
  double current_noise_sigma_A = 1.0e-3;              // driver [A]
  std::uint64_t seed = 1;
  // disturbances
  bool gravity_gradient = true;
  bool aerodynamic = true;
  adcs::AeroParameters aero;
  bool solar_pressure = true;
  adcs::SrpParameters srp;
  Eigen::Vector3d residual_dipole_B = Eigen::Vector3d(5e-3, 0.0, 0.0);  // seed 001 Table 7.3 <m_r> = 5 mA m^2 [A m^2]
  double tolerance_rad = 0.5 * 3.14159265358979323846 / 180.0;  // boresight tolerance [rad]
};

// Error(kInvalidArgument) naming the field.
void validateFlythrough(const FlythroughConfig& c);

struct FlybyFlight {
  std::size_t flyby = 0;                 // index into ImagingPlan::flybys
  Instant start, end;                    // flight span
  Instant image_start, image_end;
  std::size_t window_samples = 0;        // control samples inside the image window
  double within_fraction = 0.0;          // share of them with boresight error <= tolerance [-]
  double max_error_rad = 0.0;            // boresight error, max over the window [rad]
  double rms_error_rad = 0.0;            // over the window [rad]
  double error_at_image_start_rad = 0.0; // [rad]
  double max_attitude_error_rad = 0.0;   // full 3-axis error vs the reference, max over the flight [rad]
  double max_wheel_speed_radps = 0.0;    // over the flight [rad/s]
  double max_current_A = 0.0;            // largest applied |i| [A]
  std::size_t limited_samples = 0;       // control samples with a current limited or cut
};

struct FlythroughResult {
  std::vector<FlybyFlight> flights;      // one per imageable flyby, in plan order
  double worst_within_fraction = 1.0;    // min over the flights (1 with none) [-]
  double worst_max_error_rad = 0.0;
  std::size_t steps = 0;                 // control periods simulated
};

FlythroughResult flyImagingPlan(const PointingGeometry& geometry, const ImagingPlan& plan, std::span<const Target> targets,
                                const FlythroughConfig& config);

}  // namespace ogns::imaging
