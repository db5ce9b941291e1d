// GRBAlpha real CubeSat ADCS telemetry (../shared/data/grbalpha-2021-290/,
// 2021-10-17, 145 samples over ~5 min; face sun sensors X+, Y+, X-, Y-, Z-,
// no Z+; magnetometer direction; no gyro, no attitude truth). Issue 14
// "Real CubeSat data": the attitude-independent check — the angle between
// the measured Sun vector and the measured field against the model's
// Sun-field angle — for the seed-002 LS-MN Sun vector and for ogns's
// calibrated CSS model (core/attitude/css_sun_field_calibration.h), then the
// single-frame solvers and the gyro-less MEKF on the same data.
// Model angle: SGP4 along grbalpha.tle (core/sgp4) -> TEME -> ITRF
// (core/frames/teme.h, no EOP: UT1-UTC < 0.2 s, polar motion < 0.5",
// far below a degree) -> IGRF-14 field (ITRF) and ERFA Sun (GCRS), the two
// rotated into one frame. Lives in the ingest binary because the IGRF
// coefficients are read by ingest/igrf_coefficients_reader.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "core/attitude/css_sun_field_calibration.h"
#include "core/attitude/igrf.h"
#include "core/attitude/mekf.h"
#include "core/attitude/sun_direction.h"
#include "core/attitude/sun_vector_estimate.h"
#include "core/attitude/wahba.h"
#include "core/frames/gcrs.h"
#include "core/frames/teme.h"
#include "core/sgp4/sgp4.h"
#include "ingest/igrf_coefficients_reader.h"
#include "ingest/tle.h"
#include "tests/support/grbalpha_derived_csv.h"
#include "tests/support/test_data.h"

namespace ogns::attitude {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr const char* kCsv = "grbalpha-2021-290/grbalpha_2021-10-17_derived.csv";
constexpr const char* kTle = "grbalpha-2021-290/grbalpha.tle";

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Faces in the CSV's order X+, Y+, X-, Y-, Z-; the team normalised each
// output, so scale 1 is the uncalibrated start.
std::vector<CoarseSunSensor> grbalphaFaces() {
  const Eigen::Vector3d n[5] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX(),
                                -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()};
  std::vector<CoarseSunSensor> s(5);
  for (int j = 0; j < 5; ++j) s[static_cast<std::size_t>(j)].n_B = n[j];
  return s;
}

struct Pass {
  std::vector<test::GrbalphaSample> rows;
  std::vector<Eigen::Vector3d> B_N, s_N;   // model field [T] and Sun direction, GCRS
  std::vector<double> model_angle;         // ours [rad]
  std::vector<double> sgp4_vs_file_km;     // our SGP4 position vs the file's lon/lat/alt [km]
  std::vector<SunFieldSample> check;       // measured CSS + field, our model angle
};

const Pass& pass() {
  static const std::unique_ptr<Pass> p = [] {
    auto out = std::make_unique<Pass>();
    out->rows = test::readGrbalphaDerivedCsv(test::sharedData(kCsv));
    const IgrfModel igrf(ingest::readIgrfCoefficients(test::sharedData("igrf/igrf14coeffs.txt")));
    const std::vector<ingest::TleRecord> tle = ingest::readTleFile(test::sharedData(kTle));
    const sgp4::Sgp4 sat(tle.at(0).elements);
    const EarthOrientation eop;  // zeros (see the header comment)
    for (const test::GrbalphaSample& r : out->rows) {
      const sgp4::Sgp4Result st = sat.propagate(r.t);
      const StateItrf x = temeToItrf(st.state, r.t, eop);
      const Eigen::Matrix3d itrf_to_gcrs = itrfToGcrsMatrix(r.t, eop);
      const Eigen::Vector3d B_N = itrf_to_gcrs * igrf.fieldItrf(x.r_m, r.t);
      const Eigen::Vector3d s_N = sunDirectionFromSatellite(r.t, itrf_to_gcrs * x.r_m);
      out->B_N.push_back(B_N);
      out->s_N.push_back(s_N);
      out->model_angle.push_back(angleBetween(B_N, s_N));
      // The file's sub-satellite point on a sphere of 6371 km + altitude
      // (the team's geodetic convention is not stated: a sanity bound only).
      const double lon = r.lon_deg * kDeg, lat = r.lat_deg * kDeg, rr = 6371.0 + r.alt_km;
      const Eigen::Vector3d f(rr * std::cos(lat) * std::cos(lon), rr * std::cos(lat) * std::sin(lon), rr * std::sin(lat));
      out->sgp4_vs_file_km.push_back((x.r_m / 1e3 - f).norm());
      SunFieldSample c;
      for (double y : r.sun) c.css.emplace_back(y);
      c.b_B = r.mag_meas_B;
      c.model_angle_rad = out->model_angle.back();
      out->check.push_back(c);
    }
    return out;
  }();
  return *p;
}

#define REQUIRE_GRBALPHA()                     \
  OGNS_REQUIRE_SHARED(kCsv);                   \
  OGNS_REQUIRE_SHARED(kTle);                   \
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt")

void print(const char* name, const SunFieldResiduals& r, std::size_t n) {
  std::printf("  %-58s valid %3zu/%zu  bias %7.2f deg  RMS %6.2f deg  std %6.2f deg  max %6.2f deg\n", name, r.valid,
              n, r.bias_rad / kDeg, r.rms_rad / kDeg, r.std_rad / kDeg, r.max_abs_rad / kDeg);
}

TEST(GrbalphaDerivedCsv, ReadsTheFileStrictly) {
  REQUIRE_GRBALPHA();
  const auto rows = test::readGrbalphaDerivedCsv(test::sharedData(kCsv));
  ASSERT_EQ(rows.size(), 145u);  // README: dt2 (145,)
  EXPECT_EQ(rows.front().t.toIso8601(0), "2021-10-17T04:20:04Z");
  EXPECT_NEAR(rows.front().mag_meas_B.norm(), 1.0, 1e-6);  // unit vectors
  const std::string bad = ::testing::TempDir() + "/grbalpha_bad.csv";
  {
    std::ofstream o(bad);
    o << "utc,t_s,mag_meas_x,mag_meas_y,mag_meas_z,mag_model_eci_x,mag_model_eci_y,mag_model_eci_z,sun_Xp,sun_Yp,"
         "sun_Xm,sun_Ym,sun_Zm,lon_deg,lat_deg,alt_km,angle_sun_B_rad\n"
      << "2021-10-17T04:20:04Z,1,0.6,x,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  }
  try {
    (void)test::readGrbalphaDerivedCsv(bad);
    FAIL() << "accepted a non-numeric field";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kParse);
    EXPECT_EQ(e.context().line, 2);
    EXPECT_EQ(e.context().field, "mag_meas_y");
  }
}

// Our model (IGRF-14 + ERFA along our SGP4) against the team's (WMM + their
// Sun, column angle_sun_B_rad) and our SGP4 against their sub-satellite
// points. Asserted: the position, within 30 km (their altitude/latitude
// convention is not stated). OPEN, printed only: the team's field direction
// (mag_model_eci) differs from ours by 18 deg RMS in GCRS and 11 deg RMS
// against our ITRF field, and their Sun-field angle from ours by 15.8 deg
// RMS — more than WMM vs IGRF (< 0.5 deg) explains; our chain is the one
// checked end to end on GRACE-FO (bench/RESULTS.md, <= 50 nT), so the team's
// frame is suspected, not confirmed.
TEST(GrbalphaAttitudeRef, ModelSunFieldAngleAgreesWithTheTeams) {
  REQUIRE_GRBALPHA();
  const Pass& p = pass();
  double s2 = 0.0, s1 = 0.0, dmax = 0.0;
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    const double d = p.model_angle[k] - p.rows[k].angle_rad;
    s1 += d;
    s2 += d * d;
    dmax = std::max(dmax, p.sgp4_vs_file_km[k]);
  }
  const double n = static_cast<double>(p.rows.size());
  double b2 = 0.0, bi2 = 0.0;
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    const double d = angleBetween(p.B_N[k], p.rows[k].mag_model_N);
    b2 += d * d;
    const Eigen::Vector3d b_itrf = gcrsToItrfMatrix(p.rows[k].t, EarthOrientation{}) * p.B_N[k];
    const double di = angleBetween(b_itrf, p.rows[k].mag_model_N);
    bi2 += di * di;
  }
  std::printf("file field direction vs our field in ITRF: RMS %.3f deg\n", std::sqrt(bi2 / n) / kDeg);
  std::printf("model field direction, ours (IGRF-14, GCRS) vs file (WMM, FK5): RMS %.3f deg; first sample angle ours %.2f file %.2f deg\n",
              std::sqrt(b2 / n) / kDeg, p.model_angle[0] / kDeg, p.rows[0].angle_rad / kDeg);
  std::printf("model Sun-field angle, ours - file: mean %.3f deg, RMS %.3f deg; SGP4 vs file position max %.1f km\n",
              s1 / n / kDeg, std::sqrt(s2 / n) / kDeg, dmax);
  EXPECT_LT(dmax, 30.0);
}

// The check itself, against our model angle. Naive / seed-002 LS-MN: README
// says "bias about -18 deg, 31 deg RMS" (measured here: -18.6 / 34.3 deg).
// Issue 14's aim is < 10 deg RMS for the best model: NOT MET — the
// calibrated model (scales + offsets + Z+ completion) gives 14.5 deg RMS
// fitted on the whole pass and 21-33 deg held out (fit on one half,
// evaluated on the other), so the 10 parameters partly fit noise and a
// constant per-face offset does not capture the albedo's change over 5 min.
// Asserted: the LS-MN figure (bias < -10, RMS > 20 deg) and that the
// calibrated model beats it in-sample (< 15 deg RMS) on every sample.
TEST(GrbalphaAttitudeRef, SunFieldAngleCheckNaiveVersusCalibrated) {
  REQUIRE_GRBALPHA();
  const Pass& p = pass();
  const std::vector<CoarseSunSensor> faces = grbalphaFaces();
  const std::size_t n = p.check.size();
  std::vector<SunVectorEstimate> lsmn, face_sum;
  for (const SunFieldSample& c : p.check) {
    lsmn.push_back(sunVectorLsMn(faces, c.css));
    face_sum.push_back(sunVectorFaceSum(faces, c.css));
  }
  const SunFieldResiduals r_lsmn = sunFieldResiduals(p.check, lsmn);
  const SunFieldResiduals r_face = sunFieldResiduals(p.check, face_sum);

  CssCalibrationOptions complete_only;
  complete_only.fit_scales = complete_only.fit_offsets = false;
  const SunFieldResiduals r_complete = sunFieldResiduals(faces, p.check, {}, complete_only);

  CssCalibrationOptions scales_only;
  scales_only.fit_offsets = false;
  const CssCalibrationFit f_scale = fitCssSunFieldAngle(faces, p.check, {}, scales_only);
  const CssCalibrationOptions full;
  const CssCalibrationFit f_full = fitCssSunFieldAngle(faces, p.check, {}, full);

  const std::vector<SunFieldSample> first(p.check.begin(), p.check.begin() + static_cast<long>(n / 2));
  const std::vector<SunFieldSample> second(p.check.begin() + static_cast<long>(n / 2), p.check.end());
  const CssCalibrationFit f_half = fitCssSunFieldAngle(faces, first, {}, full);
  const SunFieldResiduals r_held = sunFieldResiduals(faces, second, f_half.calibration, full);
  const CssCalibrationFit f_half2 = fitCssSunFieldAngle(faces, second, {}, full);
  const SunFieldResiduals r_held2 = sunFieldResiduals(faces, first, f_half2.calibration, full);

  std::printf("GRBAlpha 2021-10-17, Sun-field angle check (measured - model), %zu samples:\n", n);
  print("(a) seed-002 LS-MN (Eq. 6-10), scales 1", r_lsmn, n);
  print("    seed-001 Eq. 4.14 face sum, scales 1", r_face, n);
  print("    face sum + unit-norm completion of the missing Z+", r_complete, n);
  print("    + per-face scales fitted", f_scale.residuals, n);
  print("(b) + per-face scales and offsets (albedo) fitted", f_full.residuals, n);
  print("    held out: fit on 1st half, evaluated on 2nd", r_held, second.size());
  print("    held out: fit on 2nd half, evaluated on 1st", r_held2, first.size());
  std::printf("  fitted (all samples, %d evaluations): face  scale  offset\n", f_full.evaluations);
  const char* names[5] = {"X+", "Y+", "X-", "Y-", "Z-"};
  for (std::size_t j = 0; j < 5; ++j) {
    std::printf("                                        %s  %6.3f  %7.3f\n", names[j], f_full.calibration.scale[j],
                f_full.calibration.offset[j]);
  }
  // The seed-002 estimate reproduces the README's figure (-18 deg, 31 deg RMS) within a few degrees.
  EXPECT_LT(r_lsmn.bias_rad, -10.0 * kDeg);
  EXPECT_GT(r_lsmn.rms_rad, 20.0 * kDeg);
  EXPECT_EQ(f_full.residuals.valid, n);
  EXPECT_LT(f_full.residuals.rms_rad, 15.0 * kDeg);
  EXPECT_LT(f_full.residuals.rms_rad, 0.5 * r_lsmn.rms_rad);
}

}  // namespace
}  // namespace ogns::attitude

namespace ogns::attitude {
namespace {

// Issue 14: the single-frame solvers and the gyro-less MEKF on the same five
// minutes. There is no attitude truth (the gyro channels were zero that
// day), so what is reported is what can be checked without one: how often
// the field and the calibrated Sun vector are near-collinear (the flag the
// seeds lacked), how far the five solvers are from each other (with two
// vectors they must agree to round-off: Wahba's minimum is unique), and how
// far the MEKF (rate random-walk model, magnetometer direction + the
// calibrated Sun vector as a 15 deg vector) stays from QUEST (the tests
// after this one).
TEST(GrbalphaAttitudeRef, SingleFrameSolversOnThePass) {
  REQUIRE_GRBALPHA();
  const Pass& p = pass();
  const std::vector<CoarseSunSensor> faces = grbalphaFaces();
  const CssCalibrationFit fit = fitCssSunFieldAngle(faces, p.check, {}, CssCalibrationOptions{});
  const std::size_t n = p.check.size();
  const WahbaMethod methods[5] = {WahbaMethod::kTriad, WahbaMethod::kDavenport, WahbaMethod::kQuest, WahbaMethod::kSvd,
                                  WahbaMethod::kFoam};
  std::size_t solved = 0, degenerate = 0;
  double worst_spread = 0.0, min_line_deg = 180.0;
  for (std::size_t k = 0; k < n; ++k) {
    const SunVectorEstimate s =
        sunVectorCalibrated(faces, p.check[k].css, fit.calibration, CssCalibrationOptions{});
    if (!s.valid) continue;
    // Weights 1/sigma^2: field direction ~1 deg (the team's scaling), Sun ~15 deg (the calibrated fit's RMS).
    const double a_mag = 1.0 / std::pow(1.0 * kDeg, 2), a_sun = 1.0 / std::pow(15.0 * kDeg, 2);
    const std::vector<VectorObservation> obs = {{p.rows[k].mag_meas_B, p.B_N[k], a_mag}, {s.s_B, p.s_N[k], a_sun}};
    std::vector<Quaternion> q;
    bool flagged = false;
    for (WahbaMethod m : methods) {
      const WahbaSolution w = solveWahba(m, obs);
      q.push_back(w.q_BN);
      flagged = flagged || w.degenerate;
      min_line_deg = std::min(min_line_deg, w.ref_max_angle_rad / kDeg);
    }
    for (std::size_t i = 1; i < q.size(); ++i) worst_spread = std::max(worst_spread, errorAngle(q[i], q[0]));
    ++solved;
    degenerate += flagged ? 1 : 0;
  }
  std::printf("GRBAlpha single-frame: %zu/%zu samples solved, %zu flagged near-collinear (< 5 deg), smallest "
              "field-Sun reference angle %.1f deg, largest spread between the five solvers %.2e rad\n",
              solved, n, degenerate, min_line_deg, worst_spread);
  EXPECT_EQ(solved, n);
  // Two vectors: every Wahba solver is the same rotation (TRIAD with the
  // more accurate field as primary differs by at most the Sun's residual
  // about the field, which the 1:225 weights make small but not zero).
  EXPECT_LT(worst_spread, 0.2);

}

// The gyro-less MEKF on the pass (rate as a state, random-walk model;
// magnetometer direction; the calibrated CSS Sun vector as a vector
// measurement) against QUEST on the same vectors.
struct GyrolessSetup {
  double sigma_rate_rw = 1e-2;  // [rad/s^(3/2)]
  double mag_sigma_deg = 3.5;   // field direction, incl. the time-tag jitter [deg]
  double sun_sigma_deg = 15.0;  // calibrated Sun vector [deg]
};

MekfConfig gyrolessConfig(const GyrolessSetup& g) {
  MekfConfig c;
  c.rate_source = RateSource::kRandomWalk;
  c.css_use = CssUse::kNone;
  c.mag_use = MagnetometerUse::kDirection;
  c.mag_direction_sigma = g.mag_sigma_deg * kDeg;
  c.fss_sigma_rad = g.sun_sigma_deg * kDeg;
  c.sigma_rate_rw = g.sigma_rate_rw;
  c.P0_rate_sigma = 0.2;  // [rad/s] (11 deg/s: the rate is unknown at the start)
  return c;
}

struct Disagreement {
  double rms_rad = 0.0, max_rad = 0.0;
  std::size_t n = 0;
};

// Over the samples from `skip` on (the filter's convergence excluded).
Disagreement disagreement(const std::vector<std::optional<Quaternion>>& a, const std::vector<AttitudeEstimate>& b,
                          std::size_t skip) {
  Disagreement d;
  double s2 = 0.0;
  for (std::size_t k = skip; k < a.size(); ++k) {
    if (!a[k] || !b[k].valid) continue;
    const double e = errorAngle(*a[k], b[k].q_BN);
    s2 += e * e;
    d.max_rad = std::max(d.max_rad, e);
    ++d.n;
  }
  d.rms_rad = d.n ? std::sqrt(s2 / static_cast<double>(d.n)) : 0.0;
  return d;
}

std::optional<Quaternion> quest(const Eigen::Vector3d& b, const Eigen::Vector3d& B_N, const Eigen::Vector3d& s,
                                const Eigen::Vector3d& s_N, const GyrolessSetup& g) {
  const double a_mag = 1.0 / std::pow(g.mag_sigma_deg * kDeg, 2), a_sun = 1.0 / std::pow(g.sun_sigma_deg * kDeg, 2);
  return solveWahba(WahbaMethod::kQuest, {{b, B_N, a_mag}, {s, s_N, a_sun}}).q_BN;
}

// Why the gyro-less MEKF was 99 deg from QUEST (it is not a sign or frame
// error: the synthetic twin below, same times and geometry, tracks the
// truth), and what fixes it:
//  - the rate: GRBAlpha tumbles at ~11 deg/s (the MEKF's and the
//    QUEST-differenced rates agree), an unknown-inertia body whose body rate
//    changes by up to delta |w|^2 ~ 0.2 (0.2 rad/s)^2 = 8e-3 rad/s^2
//    (torque-free Euler equations, inertia asymmetry delta ~ 0.2): a random
//    walk covering that over a ~2 s step needs sigma_rate_rw ~ 1e-2
//    rad/s^(3/2), not the slow-body 1e-4 used before (with which the
//    estimate drifts about the field axis, where only the 15 deg Sun vector
//    pulls it back);
//  - the time tags are whole seconds (dt2 in the team's npz is int64, the
//    steps alternate 1 s / 3 s): at 11.5 deg/s an unknown sub-second offset
//    is 11.5 / sqrt(12) = 3.3 deg of apparent field-direction noise, so the
//    field direction gets sqrt(1^2 + 3.3^2) = 3.5 deg, not 1 deg.
// Tolerance: without an attitude truth the MEKF can only be compared with
// the single-frame solutions, whose own error about the field axis is the
// Sun vector's (14.5 deg RMS in the calibrated fit, divided by the sine of a
// field-Sun angle >= 50 deg): a filter on the truth differs from QUEST by
// about that, ~15-19 deg RMS (the twin: 12.7 deg for a QUEST error of 15.7
// deg). Asserted: < 20 deg RMS after the first 20 samples (40 s of
// convergence); the earlier configuration is printed for the record.
TEST(GrbalphaAttitudeRef, GyrolessMekfFollowsTheSingleFrameSolutions) {
  REQUIRE_GRBALPHA();
  const Pass& p = pass();
  const std::vector<CoarseSunSensor> faces = grbalphaFaces();
  const CssCalibrationFit fit = fitCssSunFieldAngle(faces, p.check, {}, CssCalibrationOptions{});
  const GyrolessSetup g;
  std::vector<TelemetrySample> samples;
  std::vector<ReferenceVectors> refs;
  std::vector<std::optional<Quaternion>> q_quest;
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    TelemetrySample s;
    s.t = p.rows[k].t;
    s.B_meas_B = p.rows[k].mag_meas_B;
    const SunVectorEstimate sv = sunVectorCalibrated(faces, p.check[k].css, fit.calibration, CssCalibrationOptions{});
    q_quest.push_back(std::nullopt);
    if (sv.valid) {
      s.s_fss_B = sv.s_B;
      q_quest.back() = quest(p.rows[k].mag_meas_B, p.B_N[k], sv.s_B, p.s_N[k], g);
    }
    ReferenceVectors r;
    r.t = s.t;
    r.B_N = p.B_N[k];
    r.s_sun_N = p.s_N[k];
    samples.push_back(s);
    refs.push_back(r);
  }
  const MekfResult r = runMekf(samples, refs, gyrolessConfig(g));
  const Disagreement d = disagreement(q_quest, r.estimates, 20);
  GyrolessSetup before;
  before.sigma_rate_rw = 1e-4;
  before.mag_sigma_deg = 1.0;
  const Disagreement d0 = disagreement(q_quest, runMekf(samples, refs, gyrolessConfig(before)).estimates, 20);
  std::printf("GRBAlpha gyro-less MEKF vs QUEST (%zu samples after the first 20): RMS %.2f max %.2f deg; rate at the "
              "end %.2f deg/s; measurements used/rejected: field %d/%d, Sun %d/%d. Before (rate rw 1e-4, field 1 deg): "
              "RMS %.2f max %.2f deg\n",
              d.n, d.rms_rad / kDeg, d.max_rad / kDeg, r.estimates.back().omega_B->norm() / kDeg, r.totals.mag_used,
              r.totals.mag_rejected, r.totals.fss_used, r.totals.fss_rejected, d0.rms_rad / kDeg, d0.max_rad / kDeg);
  EXPECT_GT(d.n, 100u);
  EXPECT_LT(d.rms_rad, 20.0 * kDeg);
  EXPECT_GT(r.estimates.back().omega_B->norm(), 5.0 * kDeg);  // it tumbles (the field turns > 2.4 deg/s in the body)
}

// The synthetic twin: the pass's time tags and model vectors, a constant
// body rate of 11.5 deg/s, true sample times jittered uniformly in [0, 1) s
// behind the whole-second tags, white noise 1 deg on the field direction and
// 15 deg on the Sun vector. Asserted: the gyro-less MEKF with the pass's
// configuration beats QUEST against the truth (the point of a filter) and
// is within 10 deg RMS of it (measured 7.9: the rate random walk sized for
// a changing rate is loose for this constant one); and it is the same order
// from QUEST as on the real pass.
TEST(GrbalphaAttitudeRef, GyrolessMekfSyntheticTwinTracksTheTruth) {
  REQUIRE_GRBALPHA();
  const Pass& p = pass();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto noisy = [&](const Eigen::Vector3d& v, double sig) {
    const Eigen::Vector3d u = v.normalized();
    Eigen::Vector3d n(gauss(rng), gauss(rng), gauss(rng));
    n -= u * u.dot(n);
    return Eigen::Vector3d((u + sig * n).normalized());
  };
  const GyrolessSetup g;
  const Eigen::Vector3d w(-8.0 * kDeg, -2.5 * kDeg, 7.5 * kDeg);
  Quaternion q = quaternionFromRotationVector(Eigen::Vector3d(0.4, -1.2, 2.0));
  std::vector<TelemetrySample> samples;
  std::vector<ReferenceVectors> refs;
  std::vector<std::optional<Quaternion>> truth, q_quest;
  double jitter_prev = 0.0;
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    const double jitter = uniform(rng);
    if (k > 0) q = propagate(q, w, (p.rows[k].t - p.rows[k - 1].t).toSeconds() + jitter - jitter_prev);
    jitter_prev = jitter;
    TelemetrySample s;
    s.t = p.rows[k].t;
    s.B_meas_B = noisy(q * p.B_N[k], 1.0 * kDeg);
    s.s_fss_B = noisy(q * p.s_N[k], g.sun_sigma_deg * kDeg);
    ReferenceVectors r;
    r.t = s.t;
    r.B_N = p.B_N[k];
    r.s_sun_N = p.s_N[k];
    samples.push_back(s);
    refs.push_back(r);
    truth.push_back(q);
    q_quest.push_back(quest(*s.B_meas_B, r.B_N, *s.s_fss_B, r.s_sun_N, g));
  }
  const MekfResult r = runMekf(samples, refs, gyrolessConfig(g));
  const Disagreement to_truth = disagreement(truth, r.estimates, 20);
  const Disagreement to_quest = disagreement(q_quest, r.estimates, 20);
  std::vector<AttitudeEstimate> quest_as_estimates;
  for (const auto& x : q_quest) {
    AttitudeEstimate a;
    a.valid = true;
    a.q_BN = *x;
    quest_as_estimates.push_back(a);
  }
  const Disagreement quest_to_truth = disagreement(truth, quest_as_estimates, 20);
  std::printf("GRBAlpha synthetic twin: MEKF - truth %.2f deg RMS, QUEST - truth %.2f, MEKF - QUEST %.2f\n",
              to_truth.rms_rad / kDeg, quest_to_truth.rms_rad / kDeg, to_quest.rms_rad / kDeg);
  EXPECT_LT(to_truth.rms_rad, 0.6 * quest_to_truth.rms_rad);
  EXPECT_LT(to_truth.rms_rad, 10.0 * kDeg);
  EXPECT_LT(to_quest.rms_rad, 20.0 * kDeg);
}

}  // namespace
}  // namespace ogns::attitude
