// The attitude job's own part: reference vectors per sample (frames, field,
// Sun, shadow) and its input checks; the estimators are tested on their own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/attitude/attitude_job.h"
#include "core/attitude/environment.h"
#include "core/attitude/igrf.h"
#include "core/error.h"
#include "core/frames/gcrs.h"

namespace ogns::attitude {
namespace {

// A pure axial dipole g10 (nT) for 2020 and 2025: B_r = -2 g10 (a/r)^3 cos(theta)
// (Schmidt P10 = cos theta), so at the equator |B| = |g10| (a/r)^3 along +-z.
IgrfModel dipole(double g10_nt) {
  IgrfCoefficients c;
  for (double y : {2020.0, 2025.0}) {
    IgrfCoefficients::Epoch e;
    e.year = y;
    e.g_nt[IgrfCoefficients::index(1, 0)] = g10_nt;
    c.epochs.push_back(e);
  }
  return IgrfModel(c);
}

// Circular equatorial orbit fixed in ITRF (enough for the geometry checks).
class FixedEphemeris final : public ItrfEphemeris {
 public:
  FixedEphemeris(Instant a, Instant b, Eigen::Vector3d r) : a_(a), b_(b), r_(r) {}
  StateItrf stateAt(const Instant& t) const override {
    if (t < a_ || t > b_) throw Error(ErrorCode::kOutOfRange, "outside");
    StateItrf s;
    s.r_m = r_;
    return s;
  }
  Instant begin() const override { return a_; }
  Instant end() const override { return b_; }
  double minRadius() const override { return r_.norm(); }
  double maxRadius() const override { return r_.norm(); }

 private:
  Instant a_, b_;
  Eigen::Vector3d r_;
};

TEST(AttitudeJob, MethodNamesRoundTrip) {
  for (AttitudeMethod m : {AttitudeMethod::kTriad, AttitudeMethod::kQMethod, AttitudeMethod::kQuest, AttitudeMethod::kSvd,
                           AttitudeMethod::kFoam, AttitudeMethod::kEquest, AttitudeMethod::kEcf, AttitudeMethod::kEkf,
                           AttitudeMethod::kMekf, AttitudeMethod::kMekfSmoother}) {
    EXPECT_EQ(parseAttitudeMethod(attitudeMethodName(m)), m);
    EXPECT_NE(std::string(attitudeMethodList()).find(attitudeMethodName(m)), std::string::npos);
  }
  EXPECT_EQ(parseAttitudeMethod("Davenport"), AttitudeMethod::kQMethod);
  EXPECT_FALSE(parseAttitudeMethod("kalman"));
  EXPECT_TRUE(isSingleFrame(AttitudeMethod::kFoam));
  EXPECT_FALSE(isSingleFrame(AttitudeMethod::kEcf));
}

TEST(AttitudeJob, ReferenceVectorsRotateFieldAndPositionIntoGcrs) {
  const IgrfModel igrf = dipole(-30000.0);
  AttitudeEnvironment env;
  env.igrf = &igrf;
  const Instant t = Instant::fromUtc(2025, 3, 20, 12, 0, 0.0);
  const double r = 6378137.0 + 500e3;
  StateItrf s;
  s.r_m = Eigen::Vector3d(r, 0, 0);  // over the equator at 0 deg longitude
  const ReferenceVectors ref = referenceVectorsAt(t, s, env);
  const Eigen::Matrix3d m = gcrsToItrfMatrix(t, env.eop.at(t));
  EXPECT_NEAR((m * ref.r_N - s.r_m).norm(), 0.0, 1e-6);
  // Dipole at the equator: |B| = 30000 nT (a/r)^3, along +z ITRF (north) for g10 < 0.
  const double expect_T = 30000e-9 * std::pow(6371.2e3 / r, 3);
  const Eigen::Vector3d b_itrf = m * ref.B_N;
  EXPECT_NEAR(b_itrf.norm(), expect_T, 1e-12);
  EXPECT_GT(b_itrf.z(), 0.0);
  EXPECT_NEAR(b_itrf.x(), 0.0, 1e-12);
  // The satellite co-rotates with the Earth: |v_N| = omega_E r.
  EXPECT_NEAR(ref.v_N.norm(), 7.292115e-5 * r, 1e-6);
  EXPECT_NEAR(ref.s_sun_N.norm(), 1.0, 1e-15);
  // Equinox noon at 0 deg longitude: the Sun is overhead, so sunlit and the
  // Sun direction is close to the zenith (within the equinox/EoT offsets, a few degrees).
  EXPECT_DOUBLE_EQ(ref.sunlit_fraction, 1.0);
  EXPECT_GT(ref.s_sun_N.dot(ref.r_N.normalized()), std::cos(5.0 * std::numbers::pi / 180.0));
  EXPECT_NEAR(ref.sun_distance_m, 1.496e11, 3e9);
  // Midnight on the same meridian: umbra.
  const ReferenceVectors night = referenceVectorsAt(Instant::fromUtc(2025, 3, 20, 0, 0, 0.0), s, env);
  EXPECT_DOUBLE_EQ(night.sunlit_fraction, 0.0);
}

// The job's held-Q path (Q and the Sun from 10-minute knots) against the
// per-sample ERFA path over six hours: gcrs.h bounds Q's error held 5 min by
// 5e-9 rad and environment.h the Sun's chord error by 2e-9 rad; asserted at
// 2e-8 rad (and the 1e-6 rad budget for the job is far above it).
TEST(AttitudeJob, HeldQReferenceVectorsMatchThePerSampleErfaPath) {
  const IgrfModel igrf = dipole(-30000.0);
  AttitudeEnvironment env;
  env.igrf = &igrf;
  const Instant t0 = Instant::fromUtc(2025, 3, 20, 12, 0, 0.0);
  EnvironmentKnots knots(t0);
  auto angle = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); };
  double worst_b = 0.0, worst_s = 0.0, worst_r = 0.0;
  for (double dt = 0.0; dt < 6 * 3600.0; dt += 137.3) {
    const Instant t = t0 + Duration::seconds(dt);
    StateItrf s;
    const double u = 1.1e-3 * dt;
    s.r_m = 6.9e6 * Eigen::Vector3d(std::cos(u), 0.6 * std::sin(u), 0.8 * std::sin(u));
    s.v_mps = 7.6e3 * Eigen::Vector3d(-std::sin(u), 0.6 * std::cos(u), 0.8 * std::cos(u));
    const ReferenceVectors exact = referenceVectorsAt(t, s, env);
    const ReferenceVectors held = referenceVectorsAt(t, s, env, knots);
    worst_b = std::max(worst_b, angle(exact.B_N, held.B_N));
    worst_s = std::max(worst_s, angle(exact.s_sun_N, held.s_sun_N));
    worst_r = std::max(worst_r, (exact.r_N - held.r_N).norm() / exact.r_N.norm());
    EXPECT_NEAR(held.B_N.norm(), exact.B_N.norm(), 1e-15);
    EXPECT_NEAR(held.sunlit_fraction, exact.sunlit_fraction, 1e-6);
  }
  EXPECT_LT(worst_b, 2e-8);
  EXPECT_LT(worst_s, 2e-8);
  EXPECT_LT(worst_r, 2e-8);
}

TEST(AttitudeJob, InputChecksAndNotYetMergedMethods) {
  const IgrfModel igrf = dipole(-30000.0);
  AttitudeEnvironment env;
  const Instant t0 = Instant::fromUtc(2025, 3, 20, 12, 0, 0.0);
  const FixedEphemeris orbit(t0, t0 + Duration::seconds(100), Eigen::Vector3d(6878137.0, 0, 0));
  AttitudeJobInput in;
  for (int i = 0; i < 10; ++i) {
    TelemetrySample s;
    s.t = t0 + Duration::seconds(i);
    s.B_meas_B = Eigen::Vector3d(0, 0, 2e-5);
    in.samples.push_back(s);
  }
  AttitudeJobOptions o;
  auto code = [&](const AttitudeJobInput& x, const ItrfEphemeris& e) {
    try {
      (void)runAttitudeJob(x, e, env, o);
    } catch (const Error& err) {
      return err.code();
    }
    return ErrorCode::kInternal;
  };
  EXPECT_EQ(code(in, orbit), ErrorCode::kInvalidArgument);  // no IGRF
  env.igrf = &igrf;
  const FixedEphemeris short_orbit(t0, t0 + Duration::seconds(5), Eigen::Vector3d(6878137.0, 0, 0));
  EXPECT_EQ(code(in, short_orbit), ErrorCode::kOutOfRange);
  o.start = t0 + Duration::seconds(1000);
  EXPECT_EQ(code(in, orbit), ErrorCode::kInvalidArgument);  // nothing in the span
  o.start.reset();
  o.method = AttitudeMethod::kTriad;
  o.smooth = true;
  EXPECT_EQ(code(in, orbit), ErrorCode::kInvalidArgument);  // smoother over TRIAD
  o.smooth = false;
  AttitudeJobInput bad = in;
  bad.samples[3].t = bad.samples[2].t;
  EXPECT_EQ(code(bad, orbit), ErrorCode::kInvalidArgument);
}

// End to end through the job: noise-free telemetry of a body tumbling at a
// constant rate, made from the job's own reference vectors; the Kalman
// methods must follow the truth (their accuracy is tested in att-filter's
// tests; this checks the wiring: alignment, frames, conversion of the output).
TEST(AttitudeJob, KalmanMethodsFollowANoiseFreeTumble) {
  const IgrfModel igrf = dipole(-30000.0);
  AttitudeEnvironment env;
  env.igrf = &igrf;
  const Instant t0 = Instant::fromUtc(2025, 3, 20, 12, 0, 0.0);
  const FixedEphemeris orbit(t0, t0 + Duration::seconds(1000), Eigen::Vector3d(4.0e6, 3.0e6, 4.5e6));
  const Eigen::Vector3d omega = Eigen::Vector3d(0.5, -0.3, 0.2) * std::numbers::pi / 180.0;  // [rad/s]
  AttitudeJobInput in;
  in.css = gt1CoarseSunSensors();
  Quaternion q = quaternionFromRotationVector(Eigen::Vector3d(0.3, -1.0, 0.5));
  std::vector<Quaternion> truth;
  for (int i = 0; i < 600; ++i) {
    TelemetrySample s;
    s.t = t0 + Duration::seconds(i);
    StateItrf st;
    st.r_m = Eigen::Vector3d(4.0e6, 3.0e6, 4.5e6);
    const ReferenceVectors r = referenceVectorsAt(s.t, st, env);
    s.B_meas_B = q * r.B_N;
    s.omega_meas_B = omega;
    for (const CoarseSunSensor& c : in.css) s.css.push_back(cssOutput(c, q * r.s_sun_N, r.sunlit_fraction));
    in.samples.push_back(s);
    truth.push_back(q);
    q = propagate(q, omega, 1.0);
  }
  for (AttitudeMethod m : {AttitudeMethod::kMekf, AttitudeMethod::kMekfSmoother, AttitudeMethod::kEkf}) {
    AttitudeJobOptions o;
    o.method = m;
    const AttitudeJobResult r = runAttitudeJob(in, orbit, env, o);
    ASSERT_EQ(r.states.size(), in.samples.size());
    EXPECT_EQ(r.summary.method, attitudeMethodName(m));
    EXPECT_GT(r.summary.valid, 500);
    double worst = 0.0;
    for (std::size_t i = 300; i < r.states.size(); ++i) {
      ASSERT_TRUE(r.states[i].valid);
      worst = std::max(worst, errorAngle(truth[i], r.states[i].q_BN) * 180.0 / std::numbers::pi);
    }
    // Noise-free data: the filters' assumed noise bounds how fast they settle; 0.5 deg after 300 s.
    EXPECT_LT(worst, 0.5) << attitudeMethodName(m);
    EXPECT_TRUE(r.states.back().sigma_theta_B.has_value());
  }
}

}  // namespace
}  // namespace ogns::attitude
