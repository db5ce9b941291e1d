#pragma once
// What the single-frame-based sequential estimators (EQUEST, the explicit
// complementary filter) share: the per-sample output, the sensor setup that
// turns a TelemetrySample into body vectors, and the input checks.
//
// Inputs are two aligned vectors of the same size: samples[k] (telemetry)
// and refs[k] (model vectors at samples[k].t, |dt| <= 1 us), times strictly
// increasing. Vectors per sample: the magnetometer (b = B_meas_B / |.|,
// r = B_N / |.|) and the CSS Sun direction (sun_vector_estimate.h: the seed-001 Eq. 4.14 face
// sum or the seed-002 LS-MN, over the sensors above the lit threshold; r = s_sun_N)
// when at least one CSS is lit and the model says the satellite is not in
// umbra (refs[k].sunlit_fraction > 0).
//
// Gyro: the rate measured at sample k-1, minus the current bias estimate, is
// held over [t_{k-1}, t_k] and integrated exactly (quaternion.h propagate;
// the seed's Annex A.4 uses a second-order expansion of the same step).
// An interval without a rate (a sample without omega_meas_B) cannot be
// propagated: the estimator restarts from the next single-frame solution and
// the samples in between are output with valid = false.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/attitude/quaternion.h"
#include "core/attitude/reference_vectors.h"
#include "core/attitude/sensor_models.h"
#include "core/attitude/sun_vector_estimate.h"
#include "core/attitude/telemetry.h"
#include "core/attitude/wahba.h"
#include "core/time/instant.h"

namespace ogns::attitude {

struct SequentialAttitudeEstimate {
  Instant t;
  Quaternion q_BN = Quaternion::Identity();  // estimate at t (canonical)
  Eigen::Vector3d bias_B =
      Eigen::Vector3d::Zero();  // gyro bias estimate, body axes [rad/s] (ECF; EQUEST: the fixed one)
  bool valid = false;           // false before the first single-frame fix / after a gyro gap
  int lit_sensors = 0;          // CSS counted as lit at t
};

// kFaceSum: sunVectorFaceSum (seed 001 Eq. 4.14, what EQUEST / ECF used in
// the seed); kLsMn: sunVectorLsMn (seed 002 Eq. 6-10; equal to the face sum
// for orthonormal face normals, exact for skewed ones with >= 3 lit).
enum class SunVectorMethod { kFaceSum, kLsMn };

struct AttitudeSensorSetup {
  std::vector<CoarseSunSensor> css;  // order of TelemetrySample::css
  double css_lit_threshold = 0.05;   // lit when output > threshold * scale [-]; below it the output counts as 0
  SunVectorMethod sun_method = SunVectorMethod::kFaceSum;
};

// The body/reference vector pairs of one sample.
struct SampleVectors {
  std::optional<VectorObservation> mag;  // weight left at 1; the caller sets it
  std::optional<VectorObservation> sun;
  int lit = 0;
};

SampleVectors sampleVectors(const TelemetrySample& s, const ReferenceVectors& ref, const AttitudeSensorSetup& setup);

// The input check of every sequential estimator (EQUEST, ECF, MEKF, GT-1
// EKF): throws ogns::Error (kInvalidArgument) naming the estimator and the
// index when the sizes differ, refs[i] is not at samples[i]'s time (1 us),
// the times do not increase strictly, or a sample's CSS outputs do not match
// the configured sensors (css_count; std::nullopt: the estimator reads no CSS).
void checkSequentialInputs(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                           std::optional<std::size_t> css_count, const char* estimator);

}  // namespace ogns::attitude
