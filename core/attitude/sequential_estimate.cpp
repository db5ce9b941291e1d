#include "core/attitude/sequential_estimate.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace ogns::attitude {

SampleVectors sampleVectors(const TelemetrySample& s, const ReferenceVectors& ref, const AttitudeSensorSetup& setup) {
  SampleVectors v;
  if (s.B_meas_B && s.B_meas_B->allFinite() && s.B_meas_B->norm() > 0.0 && ref.B_N.norm() > 0.0) {
    v.mag = VectorObservation{s.B_meas_B->normalized(), ref.B_N.normalized(), 1.0};
  }
  if (!s.css.empty()) {
    if (s.css.size() != setup.css.size()) {
      throw Error(ErrorCode::kInvalidArgument, "CSS outputs do not match the configured coarse sun sensors",
                  ErrorContext{"", 0, 0, "css", std::to_string(setup.css.size()) + " outputs",
                               std::to_string(s.css.size())});
    }
    // Outputs at or below the lit threshold (and non-finite ones) count as dark.
    std::vector<std::optional<double>> y(s.css.size());
    for (std::size_t i = 0; i < s.css.size(); ++i) {
      if (s.css[i] && std::isfinite(*s.css[i]) && *s.css[i] / setup.css[i].scale > setup.css_lit_threshold) {
        y[i] = *s.css[i];
      }
    }
    const SunVectorEstimate d = setup.sun_method == SunVectorMethod::kLsMn ? sunVectorLsMn(setup.css, y)
                                                                           : sunVectorFaceSum(setup.css, y);
    v.lit = d.lit;
    if (d.valid && ref.sunlit_fraction > 0.0 && ref.s_sun_N.norm() > 0.0) {
      v.sun = VectorObservation{d.s_B, ref.s_sun_N.normalized(), 1.0};
    }
  }
  return v;
}

void checkSequentialInputs(const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                           std::optional<std::size_t> css_count, const char* estimator) {
  if (samples.size() != refs.size()) {
    throw Error(
        ErrorCode::kInvalidArgument,
        std::string(estimator) + ": telemetry and reference vectors must be aligned (same size)",
        ErrorContext{"", 0, 0, "reference_vectors", std::to_string(samples.size()), std::to_string(refs.size())});
  }
  // (the field name is built only for an error: this loop runs per sample)
  auto field = [](std::size_t k) { return "samples[" + std::to_string(k) + "].t"; };
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (std::abs((refs[k].t - samples[k].t).toSeconds()) > 1e-6) {
      throw Error(ErrorCode::kInvalidArgument,
                  std::string(estimator) + ": reference vectors are not at the telemetry time",
                  ErrorContext{"", 0, 0, field(k), samples[k].t.toIso8601(), refs[k].t.toIso8601()});
    }
    if (css_count && !samples[k].css.empty() && samples[k].css.size() != *css_count) {
      throw Error(ErrorCode::kInvalidArgument,
                  std::string(estimator) + ": CSS outputs do not match the configured coarse sun sensors",
                  ErrorContext{"", 0, 0, "samples[" + std::to_string(k) + "].css", std::to_string(*css_count),
                               std::to_string(samples[k].css.size())});
    }
    if (k > 0 && !((samples[k].t - samples[k - 1].t).toSeconds() > 0.0)) {
      throw Error(ErrorCode::kInvalidArgument, std::string(estimator) + ": telemetry times must increase strictly",
                  ErrorContext{"", 0, 0, field(k), "> " + samples[k - 1].t.toIso8601(), samples[k].t.toIso8601()});
    }
  }
}

}  // namespace ogns::attitude
