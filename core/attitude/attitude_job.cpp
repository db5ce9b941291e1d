#include "core/attitude/attitude_job.h"

#include <algorithm>
#include <cmath>

#include "core/attitude/complementary_filter.h"
#include "core/attitude/earth_shadow.h"
#include "core/attitude/environment.h"
#include "core/attitude/equest.h"
#include "core/attitude/gt1_ekf.h"
#include "core/attitude/mekf.h"
#include "core/attitude/mekf_smoother.h"
#include "core/attitude/igrf.h"
#include "core/attitude/sequential_estimate.h"
#include "core/attitude/sun_direction.h"
#include "core/attitude/wahba.h"
#include "core/error.h"
#include "core/frames/gcrs.h"

namespace ogns::attitude {

namespace {

constexpr double kOmegaEarth = 7.292115e-5;  // [rad/s], IERS Conventions 2010 Table 1.1 (nominal)

struct MethodName {
  AttitudeMethod m;
  const char* name;
};
constexpr MethodName kMethods[] = {
    {AttitudeMethod::kTriad, "triad"},   {AttitudeMethod::kQMethod, "qmethod"}, {AttitudeMethod::kQuest, "quest"},
    {AttitudeMethod::kSvd, "svd"},       {AttitudeMethod::kFoam, "foam"},       {AttitudeMethod::kEquest, "equest"},
    {AttitudeMethod::kEcf, "ecf"},       {AttitudeMethod::kEkf, "ekf"},         {AttitudeMethod::kMekf, "mekf"},
    {AttitudeMethod::kMekfSmoother, "mekf+smoother"},
};

}  // namespace

const char* attitudeMethodName(AttitudeMethod m) {
  for (const MethodName& x : kMethods) {
    if (x.m == m) return x.name;
  }
  return "unknown";
}

std::optional<AttitudeMethod> parseAttitudeMethod(std::string_view name) {
  std::string n;
  for (char c : name) n.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
  if (n == "q-method" || n == "davenport") return AttitudeMethod::kQMethod;
  if (n == "mekf-smoother" || n == "mekf_smoother") return AttitudeMethod::kMekfSmoother;
  if (n == "complementary") return AttitudeMethod::kEcf;
  for (const MethodName& x : kMethods) {
    if (n == x.name) return x.m;
  }
  return std::nullopt;
}

const char* attitudeMethodList() { return "triad, qmethod, quest, svd, foam, equest, ecf, ekf, mekf, mekf+smoother"; }

bool isSingleFrame(AttitudeMethod m) {
  return m == AttitudeMethod::kTriad || m == AttitudeMethod::kQMethod || m == AttitudeMethod::kQuest ||
         m == AttitudeMethod::kSvd || m == AttitudeMethod::kFoam;
}

OrbitStateGcrs itrfToGcrs(const Instant& t, const StateItrf& s, const EarthOrientation& eop) {
  const Eigen::Matrix3d m_NT = itrfToGcrsMatrix(t, eop);
  const Eigen::Vector3d omega(0.0, 0.0, kOmegaEarth);
  OrbitStateGcrs out;
  out.r_N = m_NT * s.r_m;
  out.v_N = m_NT * (s.v_mps + omega.cross(s.r_m));
  return out;
}

namespace {

// m_NT: ITRF -> GCRS at t; r_sun_N: geocentric Sun, GCRS [m].
ReferenceVectors referenceVectorsWith(const Instant& t, const StateItrf& s_itrf, const AttitudeEnvironment& env,
                                      const Eigen::Matrix3d& m_NT, const Eigen::Vector3d& r_sun_N) {
  ReferenceVectors r;
  r.t = t;
  r.r_N = m_NT * s_itrf.r_m;
  r.v_N = m_NT * (s_itrf.v_mps + Eigen::Vector3d(0.0, 0.0, kOmegaEarth).cross(s_itrf.r_m));
  r.B_N = m_NT * env.igrf->fieldItrf(s_itrf.r_m, t, env.igrf_degree);
  const Eigen::Vector3d d = r_sun_N - r.r_N;
  r.sun_distance_m = d.norm();
  r.s_sun_N = d / r.sun_distance_m;
  r.sunlit_fraction = sunlitFraction(r.r_N, r_sun_N);
  return r;
}

}  // namespace

ReferenceVectors referenceVectorsAt(const Instant& t, const StateItrf& s_itrf, const AttitudeEnvironment& env) {
  if (env.igrf == nullptr) throw Error(ErrorCode::kInvalidArgument, "attitude environment without an IGRF model", {.field = "igrf"});
  return referenceVectorsWith(t, s_itrf, env, itrfToGcrsMatrix(t, env.eop.at(t)), sunPositionGcrsPrecise(t));
}

ReferenceVectors referenceVectorsAt(const Instant& t, const StateItrf& s_itrf, const AttitudeEnvironment& env,
                                    EnvironmentKnots& knots) {
  if (env.igrf == nullptr) throw Error(ErrorCode::kInvalidArgument, "attitude environment without an IGRF model", {.field = "igrf"});
  const EnvironmentKnots::At k = knots.at(t);
  return referenceVectorsWith(t, s_itrf, env, gcrsToItrfMatrix(t, env.eop.at(t), k.q_cirs_gcrs).transpose(), k.sun_N);
}

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Single-frame: one Wahba solve per sample from the magnetometer direction
// and the CSS Sun vector (LS-MN, seed 002 Eq. 6-10); no solution without
// both. Weights 1/sigma^2 (M&C 2014 Sec. 5.3): magnetometer 0.5 deg (seed 001
// Sec. 7.1 measures 0.56 deg for its HMC5983), Sun by the number of lit faces
// from the CSS geometry (one lit face: the Sun is only known inside its FOV
// cone, ~35 deg; two: ~15 deg; three or more: ~2 deg; seed 001 Table 7.5
// measures the same order). Near-collinear pairs are solved and flagged
// (counted in the notes), as the seeds' 180 deg errors come from them.
void singleFrame(AttitudeMethod m, const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                 const std::vector<CoarseSunSensor>& css, AttitudeJobResult& out) {
  const WahbaMethod wm = m == AttitudeMethod::kTriad     ? WahbaMethod::kTriad
                         : m == AttitudeMethod::kQMethod ? WahbaMethod::kDavenport
                         : m == AttitudeMethod::kQuest   ? WahbaMethod::kQuest
                         : m == AttitudeMethod::kSvd     ? WahbaMethod::kSvd
                                                         : WahbaMethod::kFoam;
  AttitudeSensorSetup setup;
  setup.css = css;
  setup.sun_method = SunVectorMethod::kLsMn;
  WahbaOptions opt;
  opt.triad_primary = 0;  // the magnetometer: the more accurate vector first (seed 001 Sec. 5.1)
  std::int64_t degenerate = 0, unsolved = 0, no_pair = 0;
  out.states.reserve(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    AttitudeState st;
    st.t = samples[k].t;
    st.valid = false;
    const SampleVectors v = sampleVectors(samples[k], refs[k], setup);
    if (!v.mag || !v.sun) {
      ++no_pair;
      out.states.push_back(st);
      continue;
    }
    VectorObservation mag = *v.mag, sun = *v.sun;
    const double sig_m = 0.5 * kDeg;
    const double sig_s = v.lit >= 3 ? 2.0 * kDeg : (v.lit == 2 ? 15.0 * kDeg : 35.0 * kDeg);
    mag.weight = 1.0 / (sig_m * sig_m);
    sun.weight = 1.0 / (sig_s * sig_s);
    try {
      const WahbaSolution w = solveWahba(wm, {mag, sun}, opt);
      st.q_BN = w.q_BN;
      st.valid = true;
      if (w.degenerate) ++degenerate;
    } catch (const Error&) {
      ++unsolved;  // collinear to 1e-10 rad, or no Newton convergence: no solution at this sample
    }
    out.states.push_back(st);
  }
  out.summary.notes.push_back("single-frame " + std::string(wahbaMethodName(wm)) + ": " + std::to_string(no_pair) +
                              " samples without both a field and a Sun vector, " + std::to_string(degenerate) +
                              " solved with near-collinear vectors (flagged degenerate, < 5 deg), " + std::to_string(unsolved) +
                              " unsolvable");
}

// EQUEST (seed 001 Sec. 5.3, Table 7.9 weights per lit panel) and the
// explicit complementary filter (Sec. 5.5, Table 7.13 gains): the seed's own
// configurations, the only ones these methods have.
void sequential(AttitudeMethod m, const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
                const std::vector<CoarseSunSensor>& css, AttitudeJobResult& out) {
  const std::vector<SequentialAttitudeEstimate> e =
      m == AttitudeMethod::kEquest ? runEquest(samples, refs, equestSeed001Table79(css))
                                   : runComplementaryFilter(samples, refs, ecfSeed001Table713(css));
  out.states.reserve(e.size());
  for (const SequentialAttitudeEstimate& x : e) {
    AttitudeState st;
    st.t = x.t;
    st.q_BN = canonical(x.q_BN);
    st.valid = x.valid;
    if (x.valid && m == AttitudeMethod::kEcf) st.b_gyro_B = x.bias_B;
    out.states.push_back(st);
  }
  out.summary.notes.push_back(std::string(m == AttitudeMethod::kEquest ? "EQUEST, seed 001 Table 7.9" : "ECF, seed 001 Table 7.13") +
                              " configuration");
}

// att-filter's per-sample output -> the I/O form (sigma = sqrt of the
// attitude covariance diagonal, body axes).
AttitudeState toState(const AttitudeEstimate& e, bool has_bias) {
  AttitudeState s;
  s.t = e.t;
  s.q_BN = canonical(e.q_BN);
  s.valid = e.valid;
  if (e.valid) {
    if (has_bias) s.b_gyro_B = e.bias_B;
    s.sigma_theta_B = e.P_att.diagonal().cwiseMax(0.0).cwiseSqrt();
    s.omega_BN_B = e.omega_B;
  }
  return s;
}

std::string countersNote(const MeasurementCounters& c) {
  return "measurements used/rejected: magnetometer " + std::to_string(c.mag_used) + "/" + std::to_string(c.mag_rejected) +
         ", CSS " + std::to_string(c.css_used) + "/" + std::to_string(c.css_rejected) + " (skipped " +
         std::to_string(c.css_skipped) + "), FSS " + std::to_string(c.fss_used) + "/" + std::to_string(c.fss_rejected);
}

// White-noise sigma of one telemetry channel per sample, from its second
// differences x[k+1] - 2 x[k] + x[k-1] over equally spaced samples: for white
// noise their variance is 6 sigma^2, while a smooth signal (the field seen by
// a tumbling body, a gyro rate) contributes only its second derivative dt^2.
// Robust: 1.4826 * median |d2| (the MAD of a zero-mean Gaussian). Returns 0
// when fewer than 20 triples exist.
template <typename Get>
double secondDifferenceSigma(const std::vector<TelemetrySample>& samples, Get get) {
  std::vector<double> d2;
  for (std::size_t k = 1; k + 1 < samples.size(); ++k) {
    const auto a = get(samples[k - 1]), b = get(samples[k]), c = get(samples[k + 1]);
    if (!a || !b || !c) continue;
    const double h1 = (samples[k].t - samples[k - 1].t).toSeconds(), h2 = (samples[k + 1].t - samples[k].t).toSeconds();
    if (std::abs(h1 - h2) > 1e-6 * h1) continue;
    const Eigen::Vector3d d = *c - 2.0 * *b + *a;
    for (int i = 0; i < 3; ++i) d2.push_back(std::abs(d(i)));
  }
  if (d2.size() < 60) return 0.0;
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2), d2.end());
  return 1.4826 * d2[d2.size() / 2] / std::sqrt(6.0);
}

// MEKF (M&C Ch. 6 with att-filter's extensions), optionally with the RTS
// smoother; the GT-1 EKF (seed 002 Table 4). Default configurations: the
// filters' own defaults with the layout's CSS; gyro-less telemetry runs the
// MEKF with its random-walk rate model.
void kalman(AttitudeMethod m, const std::vector<TelemetrySample>& samples, const std::vector<ReferenceVectors>& refs,
            const std::vector<CoarseSunSensor>& css, AttitudeJobResult& out) {
  bool gyro = false;
  for (const TelemetrySample& s : samples) gyro = gyro || s.omega_meas_B.has_value();
  if (m == AttitudeMethod::kEkf) {
    Gt1EkfConfig c;
    c.css = css;
    const Gt1EkfResult r = runGt1Ekf(samples, refs, c);
    out.states.reserve(r.estimates.size());
    for (const AttitudeEstimate& e : r.estimates) out.states.push_back(toState(e, true));
    out.summary.notes.push_back(countersNote(r.totals));
    return;
  }
  MekfConfig c;
  c.css = css;
  c.rate_source = gyro ? RateSource::kGyro : RateSource::kRandomWalk;
  // Noise levels from the telemetry itself (the file declares the CSS noise;
  // magnetometer and gyro white noise are measured from second differences),
  // and 0.03 of full Sun of unmodelled CSS error: Earth albedo, which the
  // filter's current model leaves out, reaches a few % on a face that sees
  // the lit Earth (core/attitude/earth_albedo.h).
  const double mag_sigma = secondDifferenceSigma(samples, [](const TelemetrySample& s) { return s.B_meas_B; });
  if (mag_sigma > 0.0) c.mag_sigma_T = std::max(mag_sigma, 50e-9);  // floor: the best CubeSat magnetometers (seed 002: 50 nT)
  if (gyro) {
    const double dt = (samples.back().t - samples.front().t).toSeconds() / static_cast<double>(samples.size() - 1);
    const double w_sigma = secondDifferenceSigma(samples, [](const TelemetrySample& s) { return s.omega_meas_B; });
    if (w_sigma > 0.0 && dt > 0.0) c.sigma_arw = std::max(w_sigma * std::sqrt(dt), 1e-5);  // floor 0.034 deg/sqrt(h)
    out.summary.notes.push_back("noise measured from the telemetry: magnetometer " + std::to_string(c.mag_sigma_T * 1e9) +
                                " nT, gyro angle random walk " + std::to_string(c.sigma_arw) + " rad/s^0.5");
  }
  c.css_model_sigma = 0.03;
  c.store_for_smoother = m == AttitudeMethod::kMekfSmoother;
  MekfResult r = runMekf(samples, refs, c);
  out.summary.notes.push_back(countersNote(r.totals));
  if (!gyro) out.summary.notes.push_back("no gyro in the telemetry: the MEKF estimated the rate (random-walk model)");
  const std::vector<AttitudeEstimate> est = m == AttitudeMethod::kMekfSmoother ? smoothMekf(std::move(r)) : std::move(r.estimates);
  out.states.reserve(est.size());
  for (const AttitudeEstimate& e : est) out.states.push_back(toState(e, gyro));
}

}  // namespace

AttitudeJobResult runAttitudeJob(const AttitudeJobInput& input, const ItrfEphemeris& orbit, const AttitudeEnvironment& env,
                                 const AttitudeJobOptions& options) {
  if (env.igrf == nullptr) throw Error(ErrorCode::kInvalidArgument, "attitude job without an IGRF model", {.field = "igrf"});
  if (env.igrf_degree < 1 || env.igrf_degree > 13)
    throw Error(ErrorCode::kInvalidArgument, "IGRF degree out of range", {.field = "igrf_degree", .expected = "1..13",
                                                                          .got = std::to_string(env.igrf_degree)});
  AttitudeMethod method = options.method;
  if (options.smooth) {
    if (method != AttitudeMethod::kMekf && method != AttitudeMethod::kMekfSmoother)
      throw Error(ErrorCode::kInvalidArgument,
                  std::string("the smoother runs over the MEKF only, not over '") + attitudeMethodName(method) + "'",
                  {.field = "smooth", .expected = "method mekf"});
    method = AttitudeMethod::kMekfSmoother;
  }
  // The span.
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < input.samples.size(); ++i) {
    const TelemetrySample& s = input.samples[i];
    if (i > 0 && !(s.t > input.samples[i - 1].t))
      throw Error(ErrorCode::kInvalidArgument, "telemetry times must increase", {.field = "samples", .got = s.t.toIso8601(3)});
    if (!s.css.empty() && s.css.size() != input.css.size())
      throw Error(ErrorCode::kInvalidArgument,
                  "sample has " + std::to_string(s.css.size()) + " CSS values, the layout " + std::to_string(input.css.size()),
                  {.field = "css", .got = s.t.toIso8601(3)});
    if (options.start && s.t < *options.start) continue;
    if (options.stop && s.t > *options.stop) continue;
    idx.push_back(i);
  }
  if (idx.empty()) throw Error(ErrorCode::kInvalidArgument, "no telemetry sample in the requested span", {.field = "start"});
  AttitudeJobResult out;
  AttitudeJobSummary& sum = out.summary;
  sum.method = attitudeMethodName(method);
  sum.samples = static_cast<std::int64_t>(idx.size());
  sum.first = input.samples[idx.front()].t;
  sum.last = input.samples[idx.back()].t;
  // 1. Reference vectors.
  out.refs.reserve(idx.size());
  std::vector<TelemetrySample> samples;
  samples.reserve(idx.size());
  // The held-Q path (environment.h): the precession-nutation matrix and the
  // Sun at 10-minute knots, Earth rotation, polar motion, IGRF and shadow per
  // sample (< 1e-8 rad from the per-sample ERFA path; ~20x faster).
  EnvironmentKnots knots(input.samples[idx.front()].t);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const TelemetrySample& s = input.samples[idx[k]];
    if (s.t < orbit.begin() || s.t > orbit.end()) {
      throw Error(ErrorCode::kOutOfRange,
                  "the orbit (" + orbit.begin().toIso8601(0) + " .. " + orbit.end().toIso8601(0) +
                      ") does not cover the telemetry sample at " + s.t.toIso8601(3),
                  {.field = "orbit", .expected = "an orbit covering the telemetry span", .got = s.t.toIso8601(3)});
    }
    const ReferenceVectors r = referenceVectorsAt(s.t, orbit.stateAt(s.t), env, knots);
    if (r.sunlit_fraction > 0.5) {
      ++sum.sunlit;
      if (!sum.first_sunlight) sum.first_sunlight = s.t;
    }
    if (r.sunlit_fraction <= 0.0) ++sum.eclipse;
    if (!s.B_meas_B) ++sum.no_magnetometer;
    out.refs.push_back(r);
    samples.push_back(s);
    if (options.progress && (k % 1000 == 0)) options.progress(0.5 * static_cast<double>(k) / static_cast<double>(idx.size()));
  }
  // 2. The estimator.
  switch (method) {
    case AttitudeMethod::kTriad:
    case AttitudeMethod::kQMethod:
    case AttitudeMethod::kQuest:
    case AttitudeMethod::kSvd:
    case AttitudeMethod::kFoam: singleFrame(method, samples, out.refs, input.css, out); break;
    case AttitudeMethod::kEquest:
    case AttitudeMethod::kEcf: sequential(method, samples, out.refs, input.css, out); break;
    case AttitudeMethod::kEkf:
    case AttitudeMethod::kMekf:
    case AttitudeMethod::kMekfSmoother: kalman(method, samples, out.refs, input.css, out); break;
  }
  if (out.states.size() != samples.size())
    throw Error(ErrorCode::kInternal, "the estimator returned " + std::to_string(out.states.size()) + " states for " +
                                          std::to_string(samples.size()) + " samples");
  for (const AttitudeState& s : out.states) sum.valid += s.valid ? 1 : 0;
  if (options.progress) options.progress(1.0);
  return out;
}

}  // namespace ogns::attitude
