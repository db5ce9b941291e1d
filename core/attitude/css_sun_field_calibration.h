#pragma once
// Coarse-sun-sensor calibration without an attitude reference: the angle
// between the measured Sun vector and the measured magnetic field (both body
// axes) must equal the model's Sun-field angle (both inertial), whatever the
// attitude. Over a pass this fixes per-face scale factors and offsets.
//
// Sensor model per face j (normal n_j, body axes):
//   y_j = k_j max(0, n_j . s_B) + c_j + noise,
// k_j the face's scale (degradation, temperature, the normalisation of the
// downlinked value) and c_j a constant offset: the mean Earth albedo and
// dark signal the face sees over a short pass (earth_albedo.h computes the
// albedo for a known attitude; without one, a constant per face over a few
// minutes is what is observable).
//
// Sun vector (sunVectorCalibrated): corrected outputs u_j = (y_j - c_j) / k_j,
// lit when u_j > lit_threshold; x = sum_lit u_j n_j (seed 001 Eq. 4.14 with
// the calibration). A body axis with a sensor on one side only (ISTsat-1,
// GRBAlpha: no +Z face) is "blind" on the other side: when the sensor that
// is there is dark and |x| < 1, the Sun component along the blind direction
// is completed from the unit norm, x += sqrt(1 - |x|^2) d_blind — the
// calibrated scales make |x| an intensity, so what is missing is the rest of
// the unit vector. Without completion the missing face is the bias toward
// the lit normals of seed 001 Table 7.5.
//
// Fit (fitCssSunFieldAngle): minimise sum_k r_k^2 with
//   r_k = angle(s_B,k, b_B,k) - model_angle_k,
// over log k_j and c_j (fit_offsets) by Nelder-Mead (the lit set changes
// with the parameters, so the cost is not smooth; 10 parameters, a few
// hundred samples). A sample without a valid Sun vector costs
// invalid_penalty_rad^2, so that no fit wins by darkening every face.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/attitude/sensor_models.h"
#include "core/attitude/sun_vector_estimate.h"

namespace ogns::attitude {

struct CssFaceCalibration {
  std::vector<double> scale;   // k_j [sensor unit at normal incidence]; empty = each sensor's scale
  std::vector<double> offset;  // c_j [sensor unit]; empty = 0
};

struct CssCalibrationOptions {
  double lit_threshold = 0.05;        // lit when the corrected output exceeds this [-]
  bool complete_blind_axis = true;    // unit-norm completion along a face-less direction
  bool fit_offsets = true;            // c_j free (else 0)
  bool fit_scales = true;             // k_j free (else the initial ones)
  double invalid_penalty_rad = 1.0;   // residual of a sample without a Sun vector [rad]
  int max_evaluations = 20000;        // Nelder-Mead cost evaluations
  double tolerance = 1e-10;           // stop when the simplex's cost spread is below this [rad^2]
  // Optional Gaussian prior on the fitted parameters (a ridge that keeps 10
  // parameters on a few hundred samples from fitting noise; choose its width
  // by cross-validation): the cost becomes
  //   mean(r_k^2) + (sigma_r^2 / N) [sum_j (log k_j / sigma_k)^2 + sum_j (c_j / sigma_c)^2]
  // (the MAP cost divided by N / sigma_r^2). 0 = no prior on that group.
  double prior_sigma_log_scale = 0.0;  // sigma_k [-] (log of the scale)
  double prior_sigma_offset = 0.0;     // sigma_c [sensor unit]
  double prior_residual_sigma_rad = 0.25;  // sigma_r [rad] (~15 deg: the calibrated residual)
};

// One sample of the attitude-independent check.
struct SunFieldSample {
  std::vector<std::optional<double>> css;  // outputs, one per sensor
  Eigen::Vector3d b_B = Eigen::Vector3d::UnitX();  // measured field (any length > 0), body axes
  double model_angle_rad = 0.0;                    // model Sun-field angle, inertial [rad]
};

struct SunFieldResiduals {
  std::vector<std::optional<double>> residual_rad;  // per sample: measured - model angle [rad]
  std::size_t valid = 0;                            // samples with a Sun vector
  double bias_rad = 0.0;                            // mean residual over the valid samples [rad]
  double rms_rad = 0.0;                             // sqrt(mean residual^2), bias included [rad]
  double std_rad = 0.0;                             // about the bias [rad]
  double max_abs_rad = 0.0;
};

struct CssCalibrationFit {
  CssFaceCalibration calibration;
  SunFieldResiduals residuals;  // at the fitted calibration
  int evaluations = 0;
};

// Throws ogns::Error (kInvalidArgument) when outputs or calibration sizes
// do not match the sensors or a scale is <= 0.
SunVectorEstimate sunVectorCalibrated(const std::vector<CoarseSunSensor>& sensors,
                                      const std::vector<std::optional<double>>& outputs,
                                      const CssFaceCalibration& calibration, const CssCalibrationOptions& options);

// `sun(k)` gives the Sun vector of sample k; residuals as above.
SunFieldResiduals sunFieldResiduals(const std::vector<SunFieldSample>& samples,
                                    const std::vector<SunVectorEstimate>& sun);

SunFieldResiduals sunFieldResiduals(const std::vector<CoarseSunSensor>& sensors,
                                    const std::vector<SunFieldSample>& samples, const CssFaceCalibration& calibration,
                                    const CssCalibrationOptions& options);

// Starts from `initial` (empty fields: sensor scales, zero offsets).
CssCalibrationFit fitCssSunFieldAngle(const std::vector<CoarseSunSensor>& sensors,
                                      const std::vector<SunFieldSample>& samples, const CssFaceCalibration& initial,
                                      const CssCalibrationOptions& options);

}  // namespace ogns::attitude
