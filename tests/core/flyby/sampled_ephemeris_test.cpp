// Sampled-state ephemeris (core/flyby/sampled_ephemeris.h).

#include "core/flyby/sampled_ephemeris.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace ogns {
namespace {

constexpr double kMu = 3.986004418e14;

// Circular orbit in the ITRF x-y plane (a test model): exact r and v.
StateItrf circular(double r, double t) {
  const double n = std::sqrt(kMu / (r * r * r));
  return {Eigen::Vector3d(r * std::cos(n * t), r * std::sin(n * t), 0.0),
          Eigen::Vector3d(-r * n * std::sin(n * t), r * n * std::cos(n * t), 0.0)};
}

std::vector<TimedStateItrf> samples(double r, double step, int n, bool with_velocity) {
  const Instant t0 = Instant::fromUtc(2007, 3, 21);
  std::vector<TimedStateItrf> v;
  for (int i = 0; i < n; ++i) {
    StateItrf s = circular(r, i * step);
    if (!with_velocity) s.v_mps.setZero();
    v.push_back({t0 + Duration::seconds(i * step), s, with_velocity});
  }
  return v;
}

TEST(SampledEphemeris, InterpolatesPositionsOnlyAndWithVelocities) {
  const double r = 6.85e6;
  for (bool vel : {false, true}) {
    const SampledEphemeris eph(samples(r, 60.0, 200, vel), "test");
    const Instant t0 = eph.begin();
    for (double t : {600.5, 3333.3, 9000.0}) {
      const StateItrf s = eph.stateAt(t0 + Duration::seconds(t));
      const StateItrf e = circular(r, t);
      EXPECT_LT((s.r_m - e.r_m).norm(), 1e-3) << t;
      EXPECT_LT((s.v_mps - e.v_mps).norm(), 1e-5) << t;
    }
    EXPECT_LE(eph.minRadius(), r - 1000.0);
    EXPECT_GE(eph.maxRadius(), r + 1000.0);
  }
}

TEST(SampledEphemeris, RefusesGapsOutsideTheSpanAndBadSamples) {
  auto v = samples(6.85e6, 10.0, 100, true);
  v.erase(v.begin() + 50, v.begin() + 53);  // a 40 s hole in a 10 s series
  const SampledEphemeris eph(v, "rdekf run", {.order = 3}, 10.0);
  const Instant t0 = eph.begin();
  EXPECT_NO_THROW(eph.stateAt(t0 + Duration::seconds(100)));
  try {
    eph.stateAt(t0 + Duration::seconds(515));
    ADD_FAILURE() << "interpolated across a gap";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kOutOfRange);
    EXPECT_NE(e.message().find("rdekf run"), std::string::npos);
  }
  EXPECT_THROW(eph.stateAt(t0 - Duration::seconds(1)), Error);
  EXPECT_THROW(eph.stateAt(eph.end() + Duration::seconds(1)), Error);
  StateItrf s;
  EXPECT_EQ(eph.interpolate(t0 + Duration::seconds(515), s), EphemerisStatus::kDataGap);

  auto unsorted = samples(6.85e6, 10.0, 20, true);
  std::swap(unsorted[3], unsorted[4]);
  EXPECT_THROW(SampledEphemeris(unsorted, "x"), Error);
  EXPECT_THROW(SampledEphemeris(samples(6.85e6, 10.0, 5, true), "x"), Error);  // order 9 needs 10
}

}  // namespace
}  // namespace ogns
