#pragma once
// Closed-loop ADCS simulation with magnetorquers (issue 15; seed 001
// Sec. 6-7): detumbling (B-dot, bang-bang B-dot, gyro feedback), then
// quaternion-feedback PD nadir pointing, with the mode switch at a rate
// threshold.
//
// Inputs: an environment table at the control period (position, velocity,
// geomagnetic field, Sun direction, sunlit fraction in GCRS: what
// core/sim/attitude_scenario.h computes for its reference vectors; the caller
// builds it, so core/adcs does not depend on core/sim), and the scenario below.
//
// Loop per control period T (seed 001 Sec. 7.3: 0.5 s pointing, 2 s detumbling):
//   1. estimator = TRUTH attitude and rate (the MEKF of the
//      attitude-determination issue is not in the loop yet; the summary says
//      so in `estimator`); the field derivative for B-dot is the backward
//      difference of the body field over one period, as a magnetometer-based
//      flight code would compute it (noise-free truth field here);
//   2. controller -> requested dipole -> Magnetorquers (duty limits Eq. 4.21,
//      power) held over the period;
//   3. RigidBody RK4 over the period in `substeps` steps with the torques:
//      m_c x B_B + residual dipole + gravity gradient + aerodynamic (exponential
//      atmosphere density at |r| - R_e, r_cp fixed in B) + SRP, the field and
//      position linearly interpolated inside the period.
// Energy bookkeeping: actuator electrical energy = sum P T; the mechanical work
// of the magnetorquer torque, int tau_c . omega dt (trapezoid on the substeps),
// which with no other torques equals the change of 1/2 omega^T J omega
// (the B-dot energy test).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/adcs/controllers.h"
#include "core/adcs/disturbance_torques.h"
#include "core/adcs/magnetorquer.h"
#include "core/attitude/mekf.h"
#include "core/attitude/quaternion.h"
#include "core/attitude/reference_vectors.h"
#include "core/attitude/sensor_models.h"

namespace ogns::adcs {

enum class DetumbleLaw : std::uint8_t { kBdot, kBangBangBdot, kGyroFeedback };
// On-board residual-dipole estimator: kIntegral = the integral action below
// (dipole_estimator_time_s > 0), kLeastSquares = ResidualDipoleLsEstimator
// (core/adcs/dipole_estimator.h) on the measured rate change.
enum class DipoleEstimatorKind : std::uint8_t { kIntegral, kLeastSquares };
// What the flight code sees: kTruth = the true attitude, rate and field (no
// estimator); kMekf = simulated sensors (AdcsSensors) read every control
// period into core/attitude/mekf.h's filter (MekfSequential), whose attitude
// and bias-corrected rate, with the magnetometer's field, drive the
// controllers and the dipole estimator.
enum class AttitudeEstimatorKind : std::uint8_t { kTruth, kMekf };

// Sensors sampled at every control period (sensor_models.h; seed 001's
// ISTsat-1 set by default: HMC5983 200 nT, MPU-9250 gyro, five photodiodes
// with the 70 deg / 34 % threshold). Not modelled: the magnetorquers' own
// field at the magnetometer (flight code reads it with the coils off), Earth
// albedo on the CSS, an on-board field-model error (the MEKF's reference is
// the same IGRF as the truth).
struct AdcsSensors {
  attitude::MagnetometerModel magnetometer = attitude::istsat1Magnetometer();
  attitude::GyroModel gyro = attitude::istsat1Gyro();
  std::vector<attitude::CoarseSunSensor> css = attitude::istsat1CoarseSunSensors();
  std::uint64_t seed = 1;  // noise streams (gyro, gyro bias, magnetometer, CSS j), adcs_simulator.cpp
};

struct AdcsScenario {
  Eigen::Matrix3d inertia_B = Eigen::Matrix3d::Identity() * 1.7e-3;  // [kg m^2]
  attitude::Quaternion q0_BN = attitude::Quaternion::Identity();
  Eigen::Vector3d omega0_BN_B = Eigen::Vector3d::Zero();  // [rad/s]
  double control_period_s = 0.5;  // T; must equal the environment table's spacing [s]
  int substeps = 5;               // RK4 steps per period [-]

  DetumbleLaw detumble_law = DetumbleLaw::kBdot;
  DetumbleGains detumble_gains;
  PdGains pd_gains;
  bool pointing = true;                  // switch to PD pointing below the threshold
  double pointing_switch_rate_radps = 1.0 * 3.14159265358979323846 / 180.0;  // |omega_BO| to switch (seed 001 Sec. 7.3: 1 deg/s)
  double detumbled_rate_radps = 5.0 * 3.14159265358979323846 / 180.0;       // Delta-t criterion (seed 001 Sec. 6.2: 5 deg/s)
  bool start_in_pointing = false;        // seed 001 Sec. 7.3 run: PD from the start at 1 deg/s

  MagnetorquerConfig magnetorquers;
  bool gravity_gradient = true;
  Eigen::Vector3d residual_dipole_B = Eigen::Vector3d::Zero();  // [A m^2]
  // Dipole the flight code subtracts from every command (an on-ground
  // estimate of residual_dipole_B; zero = no compensation) [A m^2].
  Eigen::Vector3d dipole_compensation_B = Eigen::Vector3d::Zero();
  bool aerodynamic = true;
  AeroParameters aero;
  bool solar_pressure = true;
  SrpParameters srp;
  bool control = true;                   // false: actuators off (disturbance-only runs)
  // Pointing with an ideal 3-axis torquer (the PD torque applied as is, no
  // magnetorquer, no power): the reference the magnetic loop is compared to.
  bool ideal_torque_pointing = false;
  // Damping on omega_BN_B (seed 001 Eq. 6.19 writes omega_B) instead of omega_BO_B.
  bool pd_damp_inertial_rate = false;
  // ogns's variant: point +z_B at nadir with yaw free. The proportional term
  // acts on e = (z_B x n_B) / 2 (n_B the nadir unit vector in B; |e| =
  // sin(angle)/2, the small-angle q_vec of the two tilt axes) instead of the
  // full q_BO vector part, so no torque is asked about the pointing axis:
  // tau_d = k_e e - k_w omega_BO (then the same magnetic projection).
  bool pd_nadir_only = false;
  // On-board residual-dipole estimate (ogns's addition; 0 = off): in pointing
  // the compensation m_hat (starting at dipole_compensation_B) integrates the
  // PD dipole, m_hat <- m_hat - (T / tau) m_pd, and the command is
  // m_pd - m_hat. A constant body-fixed residual dipole makes the PD hold
  // m_pd ~ -(m_r - m_hat) perpendicular to B; as B turns over the orbit every
  // component is seen, so m_hat -> m_r (integral action on the dipole) [s].
  double dipole_estimator_time_s = 0.0;
  // Nadir-only law with e = (z_B x n_B)/|z_B x n_B| * angle / 2 (angle the
  // nadir error [rad]) instead of sin(angle) / 2: the same near nadir, but the
  // restoring torque grows up to the upside-down attitude instead of vanishing
  // there (faster acquisition from large errors).
  bool pd_nadir_angle_error = false;
  // Yaw-rate damping weight in the nadir-only law (1 = damp all of omega_BO).
  double pd_nadir_yaw_damping = 1.0;
  // Least-squares residual-dipole estimate (dipole_estimator = kLeastSquares):
  // runs from t = 0 in every mode on the estimator's rate and the measured
  // field (gravity gradient modelled from the attitude estimate); its m_hat
  // is subtracted from every command once t >= dipole_ls_warmup_s (and, with
  // dipole_ls_torque_bias, the estimated constant body torque is cancelled in
  // the PD demand before the projection).
  DipoleEstimatorKind dipole_estimator = DipoleEstimatorKind::kIntegral;
  int dipole_ls_window_periods = 40;     // W: periods per regression window [-]
  double dipole_ls_warmup_s = 600.0;     // first use of the estimate [s]
  bool dipole_ls_torque_bias = false;    // also estimate a constant body torque
  double dipole_ls_forgetting = 0.995;   // lambda per window (1 = growing memory; 0.995 ~ 4000 s at 20 s) [-]

  AttitudeEstimatorKind estimator = AttitudeEstimatorKind::kTruth;
  AdcsSensors sensors;                   // read when estimator == kMekf
  // Filter settings; absent: MekfConfig::fromSensorModels(sensors) (no q0:
  // single-frame start at the first sample with the field and >= 2 lit faces).
  // Until the filter is initialised the pointing law damps the measured rate only.
  std::optional<attitude::MekfConfig> mekf;
};

struct AdcsSample {
  double t_s = 0.0;
  attitude::Quaternion q_BN;
  Eigen::Vector3d omega_BN_B;
  Eigen::Vector3d omega_BO_B;         // rate relative to LVLH [rad/s]
  double nadir_error_rad = 0.0;       // angle between +z_B and nadir [rad]
  double attitude_error_rad = 0.0;    // full error angle of q_BO vs identity [rad]
  Eigen::Vector3d duty;
  double power_W = 0.0;
  bool pointing_mode = false;
  bool estimate_valid = true;         // the estimator had an attitude (truth: always)
  double estimate_error_rad = 0.0;    // error angle of the attitude estimate vs truth [rad]
};

struct AdcsSummary {
  std::string estimator = "truth attitude and rate (no estimator in the loop)";
  double estimator_valid_from_s = 0.0;       // first time with an attitude estimate (-1: never)
  double estimate_error_rms_after_first_orbit_rad = 0.0;  // RMS of estimate_error_rad [rad]
  double estimate_error_max_after_first_orbit_rad = 0.0;  // [rad]
  attitude::MeasurementCounters estimator_counts;          // MEKF measurement counters (kMekf)
  double detumble_time_s = -1.0;       // first time |omega_BO| < detumbled_rate (-1: never)
  double detumble_energy_J = 0.0;      // electrical energy used until then [J]
  double switch_time_s = -1.0;         // first time in pointing mode
  double total_energy_J = 0.0;
  double mean_power_W = 0.0;
  double peak_power_W = 0.0;
  double mean_power_after_first_orbit_W = 0.0;
  double within20_after_first_orbit = 0.0;   // share of samples with nadir error < 20 deg
  double within10_after_first_orbit = 0.0;
  double within5_after_first_orbit = 0.0;
  double control_work_J = 0.0;         // int tau_c . omega dt [J]
  Eigen::Vector3d dipole_estimate_B = Eigen::Vector3d::Zero();  // final m_hat (estimator on) [A m^2]
  Eigen::Vector3d torque_bias_estimate_B = Eigen::Vector3d::Zero();  // final LS torque bias [N m]
  double kinetic_energy_change_J = 0.0;  // 1/2 w^T J w end - start [J]
};

struct AdcsResult {
  std::vector<AdcsSample> samples;  // one per control period
  AdcsSummary summary;
};

// env: one entry per control period, env[k].t at k * T. orbital_period_s for
// the "after the first orbit" statistics. atmosphere density function
// rho(height_m). Throws Error(kInvalidArgument) naming the field for a bad
// scenario (T <= 0, substeps < 1, env shorter than 2).
using DensityFunction = double (*)(double height_m);
AdcsResult simulateAdcs(const AdcsScenario& sc, const std::vector<attitude::ReferenceVectors>& env,
                        double orbital_period_s, DensityFunction density);

// Environment at a finer spacing from a coarse table: `factor` samples per
// coarse interval, linear interpolation of r, v, B, the Sun direction
// (renormalised), sunlit fraction and distance (the time stamp advanced by the
// fine spacing). Building the IGRF/Sun/shadow table is what dominates a run
// (bench/RESULTS.md); at a 5 s coarse step in LEO the interpolation error is
// < 3e-5 relative in r and B (chord of a 0.33 deg arc, field ~2n). The last
// coarse sample is kept as the last fine one. Throws kInvalidArgument for
// factor < 1 or fewer than 2 coarse samples.
std::vector<attitude::ReferenceVectors> interpolateEnvironment(const std::vector<attitude::ReferenceVectors>& coarse,
                                                               int factor);

// Vallado Table 8-4 exponential atmosphere (core/orbit/exponential_atmosphere.h).
double valladoDensity(double height_m);

}  // namespace ogns::adcs
