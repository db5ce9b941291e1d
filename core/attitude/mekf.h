#pragma once
// Multiplicative extended Kalman filter for attitude (Lefferts, Markley &
// Shuster 1982; Markley & Crassidis 2014 Sec. 6.2.2, Table 6.3), ground
// version for downlinked telemetry.
//
// State: the estimate q_BN plus the error state
//   x = [delta_theta_B (3); e (3); css scale (n_css, optional)]
// with e the gyro bias [rad/s] (gyro mode) or the body rate omega_BN_B
// [rad/s] (gyro-less mode, random-walk rate model). delta_theta follows
// quaternion.h: q_true = dq(delta_theta) (x) q_est; after every measurement
// the error is folded into q_BN (applyError) and reset to zero.
//
// Propagation: gyro-driven, omega_hat = omega_meas - beta_hat held over the
// step, exact quaternion step and the closed-form discrete Phi, Q of
// gyro_error_propagation.h (M&C Eqs. 6.83-6.85).
//
// Measurements, processed one sensor at a time (Murrell's sequential form,
// M&C Sec. 6.2.3) with the Joseph covariance update and a chi-square gate:
//   magnetometer  y = B_meas_B. kField: h = dcm B_N [T], R = (sigma_mag^2 +
//                 sigma_model^2) I; kDirection: unit vectors, R = sigma_dir^2 I
//                 with sigma_dir = sqrt(sigma_mag^2 + sigma_model^2) / |B_N|
//                 unless given. H = [-[h x], 0] (quaternion.h sensitivity).
//                 The innovation is used across h only (along h it is the
//                 attitude-free magnitude error plus second-order terms); the
//                 magnitude gets its own 1-dof test (kField).
//   CSS (scalar)  y_j = current_j, h_j = scale_j max(0, n_j . s_B) f,
//                 H_j = scale_j f n_j^T (-[s_B x]) = scale_j f (s_B x n_j)^T,
//                 f = sunlit fraction. Skipped (counted) when the predicted
//                 incidence is within css_fov_margin of the field-of-view edge
//                 or outside it, when f < css_min_sunlit_fraction, or when the
//                 measured output is within the margin band of the threshold.
//   CSS (vector, seed 001 preset) the Sun vector of seed 001 Eq. 4.14
//                 (opposite faces differenced, normalised), R = css_vector_R.
//   fine sun sensor unit vector, H = [-[s x], 0], R = sigma_fss^2 I.
//
// Initialisation: q0 from the configuration, else at the first sample with a
// magnetometer reading and a Sun direction (fine sun sensor, else the LS-MN
// CSS vector) by the SVD Wahba solution; samples before it are returned with
// valid = false.

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/attitude/attitude_estimate.h"
#include "core/attitude/quaternion.h"
#include "core/attitude/reference_vectors.h"
#include "core/attitude/sensor_models.h"
#include "core/attitude/telemetry.h"

namespace ogns::attitude {

enum class RateSource { kGyro, kRandomWalk };
enum class MagnetometerUse { kField, kDirection };
enum class CssUse { kScalarCurrents, kSeed001SunVector, kNone };

struct MekfConfig {
  // Coarse sun sensors, in the order of TelemetrySample::css.
  std::vector<CoarseSunSensor> css;

  RateSource rate_source = RateSource::kGyro;
  double sigma_arw = 1.745e-3;   // gyro angle random walk sigma_v [rad/s^(1/2)]
  double sigma_rrw = 1e-5;       // gyro bias rate random walk sigma_u [rad/s^(3/2)]
  double sigma_rate_rw = 1e-4;   // gyro-less: random walk of omega_BN_B [rad/s^(3/2)]
  double sigma_att_rw = 0.0;     // gyro-less: extra attitude random walk [rad/s^(1/2)]

  MagnetometerUse mag_use = MagnetometerUse::kField;
  double mag_sigma_T = 200e-9;        // magnetometer white noise per axis [T]
  double mag_model_sigma_T = 0.0;     // reference field (IGRF) error per axis [T]
  double mag_direction_sigma = 0.0;   // kDirection: unit-vector sigma [-]; <= 0: derived per sample

  CssUse css_use = CssUse::kScalarCurrents;
  double css_sigma_floor = 1e-3;         // lower bound of each CSS sigma [sensor unit]
  double css_model_sigma = 0.0;          // unmodelled albedo / temperature error [sensor unit]
  double css_fov_margin_rad = 0.035;     // skip within this of the FOV edge [rad] (2 deg)
  double css_min_sunlit_fraction = 0.999; // skip in penumbra below this fraction [-]
  bool estimate_css_scale = false;       // per-sensor scale factors as extra states (<= 6 sensors)
  double css_scale_sigma0 = 0.05;        // initial scale sigma [-]
  double css_scale_rw = 0.0;             // scale random walk [1/s^(1/2)]
  Eigen::Matrix3d css_vector_R = Eigen::Vector3d(0.16, 0.16, 0.45).asDiagonal();  // kSeed001SunVector

  double fss_sigma_rad = 0.0087;  // fine sun sensor per-axis sigma [rad] (0.5 deg)

  bool gating = true;
  // The gate engages only once sqrt(trace P_att) is below this [rad]: with a
  // larger attitude uncertainty the linearisation error of one update (about
  // angle^2 / 2) exceeds the updated sigma, and a gate would then lock out
  // every later measurement of a still converging filter.
  double gate_engage_sigma_rad = 0.05;
  // Iterated update when one measurement moves the attitude by more than
  // iterate_above_rad (large initial errors); 1 = plain EKF update.
  int max_iterations = 5;
  double iterate_above_rad = 0.0175;  // 1 deg
  double gate_chi2_1 = 10.83;  // 1 dof, 99.9 % (CSS currents, field magnitude)
  double gate_chi2_2 = 13.82;  // 2 dof, 99.9 % (vectors: the innovation across the predicted vector)

  // Start: q0 (else single-frame at the first sample that allows it), bias0,
  // rate0 (gyro-less), and the initial standard deviations.
  std::optional<Quaternion> q0_BN;
  Eigen::Vector3d bias0_B = Eigen::Vector3d::Zero();   // [rad/s]
  Eigen::Vector3d omega0_B = Eigen::Vector3d::Zero();  // gyro-less start rate [rad/s]
  double P0_att_sigma_rad = 0.35;    // [rad] (20 deg: a one-panel LS-MN start is that far off)
  double P0_bias_sigma = 0.0175;     // [rad/s] (1 deg/s)
  double P0_rate_sigma = 0.035;      // gyro-less [rad/s] (2 deg/s)

  // Keep what the RTS smoother needs beyond the estimates (MekfForwardStore).
  bool store_for_smoother = false;

  // The best configuration for a sensor set, derived from its noise models
  // (sensor_models.h): CSS currents as scalars, full-field magnetometer.
  static MekfConfig fromSensorModels(const std::vector<CoarseSunSensor>& css, const MagnetometerModel& mag,
                                     const GyroModel& gyro);
  // Seed 001 Table 7.8 (ISTsat-1 MEKF): R1 = 5.5e-3 I on the normalised field,
  // R2 = diag(0.16, 0.16, 0.45) on the Eq. 4.14 CSS Sun vector, sigma_arw =
  // 0.003, sigma_rrw = 3.17e-5. The thesis gives no units; read here as SI
  // (rad/s^(1/2), rad/s^(3/2)): at 1 Hz sigma_arw is 0.17 deg/s per sample,
  // the order of the MPU-9250's 0.1 deg/s RMS noise (Table 4.1).
  static MekfConfig seed001Preset(const std::vector<CoarseSunSensor>& css);
};

// Forward-pass record for the smoother, from the initialisation sample on:
// only what the smoother needs beyond MekfResult::estimates, which already
// hold every step's t, q_BN, bias (or rate), P_att and P_bias. Per step k
// (sample first_valid + k):
//   P_rest     the rest of the posterior covariance's upper triangle, in the
//              order of mekfCovarianceRestPairs<n>() (mekf_covariance_step.h;
//              n = 6: the 3 x 3 attitude-bias block, 9 values),
//   scale      the CSS scale states (n - 6 values; none for n = 6),
//   omega_hat  the rate that propagated step k-1 to step k (index 0: zero).
// The smoother recomputes each prior and transition from them with the
// forward pass's own code. 96 bytes per step for n = 6 (8.3 MB per day at 1 Hz).
struct MekfForwardStore {
  int n = 6;                            // state dimension
  std::vector<double> P_rest;           // n(n+1)/2 - 12 values per step
  std::vector<double> scale;            // n - 6 values per step
  std::vector<double> omega_hat;        // 3 per step [rad/s]
  double sigma_v = 0.0, sigma_u = 0.0, sign = 1.0, scale_rw = 0.0;  // the propagation's noise model
};

struct MekfResult {
  std::vector<AttitudeEstimate> estimates;  // one per telemetry sample
  std::size_t first_valid = 0;              // index of the initialisation sample (== size: never)
  MeasurementCounters totals;
  std::vector<double> css_scale;            // final scale estimates (estimate_css_scale), else empty
  MekfForwardStore store;                   // filled when store_for_smoother
  RateSource rate_source = RateSource::kGyro;
};

// samples and refs are aligned (refs[i] is the reference at samples[i].t) and
// in increasing time order. Throws ogns::Error (kInvalidArgument) when they
// are not aligned or not increasing, or when estimate_css_scale is asked for
// more than 6 sensors.
MekfResult runMekf(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                   const MekfConfig& config);

// The same filter one sample at a time, for an estimator in a control loop
// (core/adcs/adcs_simulator.h): step() does exactly what runMekf does for
// sample k (initialise when possible, else propagate with the previous
// sample's gyro, then the measurement updates) and returns that sample's
// estimate. No CSS scale states and no smoother record (Error
// kInvalidArgument if the configuration asks for them); samples must come in
// increasing time order (Error kInvalidArgument naming "t" otherwise).
class MekfSequential {
 public:
  explicit MekfSequential(const MekfConfig& config);
  ~MekfSequential();
  MekfSequential(MekfSequential&&) noexcept;
  MekfSequential& operator=(MekfSequential&&) noexcept;
  MekfSequential(const MekfSequential&) = delete;
  MekfSequential& operator=(const MekfSequential&) = delete;

  const AttitudeEstimate& step(const TelemetrySample& sample, const ReferenceVectors& ref);
  const MeasurementCounters& totals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ogns::attitude
