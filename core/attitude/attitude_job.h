#pragma once
// Attitude determination as one call, for the CLI, the API job and the
// benchmarks (no files): telemetry samples + the sensor layout + an orbit +
// the environment models in, one attitude state per sample and a summary out.
//
//   1. reference vectors per sample (referenceVectorsAt, held-Q path): position from the
//      orbit source (ITRF, ogns's own OD product, an SP3/GNV1B or SGP4),
//      rotated to GCRS with the IAU 2006/2000A matrix (core/frames/gcrs.h);
//      IGRF-14 field at the ITRF position rotated to GCRS; ERFA Sun; conical
//      Earth shadow (sunlit fraction with penumbra);
//   2. the estimator chosen by `method`: a single-frame solver per sample
//      (TRIAD, Davenport q-method, QUEST, SVD, FOAM: Markley & Crassidis 2014
//      Ch. 5), a sequential one (seed 001 EQUEST and explicit complementary
//      filter), or a Kalman filter (seed 002 GT-1 EKF; MEKF, M&C Ch. 6,
//      optionally with the backward RTS smoother);
//   3. the estimator's output converted to AttitudeState (attitude_history.h).
//
//   ogns::attitude::AttitudeJobInput in{samples, css};
//   ogns::attitude::AttitudeEnvironment env{&igrf, eop_table};
//   ogns::attitude::AttitudeJobOptions o;  o.method = AttitudeMethod::kMekf;  o.smooth = true;
//   const AttitudeJobResult r = runAttitudeJob(in, orbit, env, o);
//
// Pure and deterministic; runs on the caller's thread.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/attitude/attitude_history.h"
#include "core/attitude/reference_vectors.h"
#include "core/attitude/sensor_models.h"
#include "core/attitude/telemetry.h"
#include "core/flyby/ephemeris.h"
#include "core/time/earth_orientation.h"

namespace ogns::attitude {

class IgrfModel;
class EnvironmentKnots;

enum class AttitudeMethod { kTriad, kQMethod, kQuest, kSvd, kFoam, kEquest, kEcf, kEkf, kMekf, kMekfSmoother };

// Stable names: "triad", "qmethod", "quest", "svd", "foam", "equest", "ecf", "ekf", "mekf", "mekf+smoother".
const char* attitudeMethodName(AttitudeMethod m);
// Parses a name (also "q-method", "davenport", "mekf-smoother"); std::nullopt when unknown.
std::optional<AttitudeMethod> parseAttitudeMethod(std::string_view name);
// "triad, qmethod, quest, svd, foam, equest, ecf, ekf, mekf, mekf+smoother" (for help and errors).
const char* attitudeMethodList();
bool isSingleFrame(AttitudeMethod m);

// The environment models. The IGRF model is required (the caller builds it
// from ../shared/data/igrf/igrf14coeffs.txt with ingest/igrf_coefficients_reader.h).
struct AttitudeEnvironment {
  const IgrfModel* igrf = nullptr;
  EopTable eop{};        // UT1 - UTC and polar motion; empty = UT1 = UTC (see gcrs.h for the cost)
  int igrf_degree = 13;  // truncation of the IGRF sum (1..13)
};

// The satellite's state at t, GCRS.
struct OrbitStateGcrs {
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();  // [m/s]
};

// ITRF state -> GCRS with the full celestial-to-terrestrial matrix M
// (gcrs.h): r_N = M^T r, v_N = M^T (v + omega_E x r), omega_E = 7.292115e-5
// rad/s (IERS 2010 nominal; the length-of-day variation is below 1e-8 of v).
OrbitStateGcrs itrfToGcrs(const Instant& t, const StateItrf& s, const EarthOrientation& eop);

// The reference vectors at t for the satellite at r_itrf/v_itrf: field, Sun,
// shadow (see the file comment). Throws what the models throw (IGRF outside
// its years: Error(kOutOfRange)).
ReferenceVectors referenceVectorsAt(const Instant& t, const StateItrf& s_itrf, const AttitudeEnvironment& env);
// The same on the held-Q path (environment.h EnvironmentKnots: Q and the Sun
// from knots every 10 min; within 1e-8 rad of the exact path), as the job
// computes them.
ReferenceVectors referenceVectorsAt(const Instant& t, const StateItrf& s_itrf, const AttitudeEnvironment& env,
                                    EnvironmentKnots& knots);

struct AttitudeJobInput {
  std::vector<TelemetrySample> samples;  // strictly increasing times
  std::vector<CoarseSunSensor> css;      // layout, order of TelemetrySample::css
};

struct AttitudeJobOptions {
  AttitudeMethod method = AttitudeMethod::kMekf;
  bool smooth = false;  // with kMekf: the same as kMekfSmoother
  // Span; default: the whole telemetry.
  std::optional<Instant> start, stop;
  std::function<void(double)> progress;  // fraction 0..1
};

struct AttitudeJobSummary {
  std::string method;                 // attitudeMethodName of what ran ("mekf+smoother" when smoothed)
  std::int64_t samples = 0;           // telemetry samples in the span
  std::int64_t valid = 0;             // states with a solution
  std::int64_t sunlit = 0;            // samples with sunlit fraction > 0.5
  std::int64_t eclipse = 0;           // samples with sunlit fraction == 0 (umbra)
  std::int64_t no_magnetometer = 0;   // samples without a magnetometer value
  std::optional<Instant> first, last;
  std::optional<Instant> first_sunlight;  // first sample with sunlit fraction > 0.5 (seed 001's metric start)
  std::vector<std::string> notes;     // what the estimator reported (degenerate geometry counts, resets, ...)
};

struct AttitudeJobResult {
  std::vector<AttitudeState> states;   // one per telemetry sample of the span
  std::vector<ReferenceVectors> refs;  // the reference vectors of those samples
  AttitudeJobSummary summary;
};

// Throws Error(kInvalidArgument) for inputs that cannot run (no IGRF model,
// no samples in the span, times not increasing, CSS values not matching the
// layout), Error(kOutOfRange) when the orbit does not cover a sample
// (naming it).
AttitudeJobResult runAttitudeJob(const AttitudeJobInput& input, const ItrfEphemeris& orbit, const AttitudeEnvironment& env,
                                 const AttitudeJobOptions& options);

}  // namespace ogns::attitude
