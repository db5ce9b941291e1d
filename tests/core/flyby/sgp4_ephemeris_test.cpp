// SGP4 as an ItrfEphemeris (core/flyby/sgp4_ephemeris.h).
//
// stateAt is SGP4 (core/sgp4, itself checked against Vallado's
// tcppver.out) followed by core/frames/teme.h (checked against Vallado's
// Example 3-15): asserted equal to those two calls to 1e-9 m. statesAt uses
// the per-day linear GMST82 model and vectorised propagation: asserted equal
// to stateAt to 10 um and 1e-8 m/s (the
// difference is the rounding of the two time paths, ~1e-9 s), over spans that cross UTC days.

#include "core/flyby/sgp4_ephemeris.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/frames/teme.h"

namespace ogns {
namespace {

// GRACE-FO 1 of 2020-12-01 (Debian rtklib's TLE_20201201txt.txt):
// 1 43476U 18047A   20335.81807184  .00000770  00000-0  30295-4 0  9991
// 2 43476  88.9826 115.2737 0017012 357.1452   2.9695 15.24120600140558
sgp4::MeanElements graceFo() {
  sgp4::MeanElements e;
  e.catalog_number = 43476;
  e.setTleEpoch(20, 335, 0.81807184);
  e.mean_motion_rev_per_day = 15.24120600;
  e.eccentricity = 0.0017012;
  e.inclination_deg = 88.9826;
  e.raan_deg = 115.2737;
  e.arg_perigee_deg = 357.1452;
  e.mean_anomaly_deg = 2.9695;
  e.bstar_per_earth_radius = 0.30295e-4;
  return e;
}

TEST(Sgp4Ephemeris, StateAtIsSgp4ThenTemeToItrf) {
  const sgp4::MeanElements el = graceFo();
  EarthOrientation eop;
  eop.ut1_minus_utc = -0.18;
  const Instant t0 = el.epoch();
  const Sgp4Ephemeris eph(el, t0 - Duration::days(1), t0 + Duration::days(3), eop);
  const sgp4::Sgp4 ref(el);
  for (double h : {-20.0, 0.0, 1.5, 30.0, 71.9}) {
    const Instant t = t0 + Duration::hours(h);
    const StateItrf a = eph.stateAt(t);
    const StateItrf b = temeToItrf(ref.propagate(t).state, t, eop);
    EXPECT_LT((a.r_m - b.r_m).norm(), 1e-9) << h;
    EXPECT_LT((a.v_mps - b.v_mps).norm(), 1e-12) << h;
  }
}

TEST(Sgp4Ephemeris, BatchStatesEqualSingleStatesAcrossUtcDays) {
  const sgp4::MeanElements el = graceFo();
  EarthOrientation eop;
  eop.ut1_minus_utc = 0.31;
  const Instant start = el.epoch() - Duration::hours(5);
  const Sgp4Ephemeris eph(el, start, start + Duration::days(7), eop);
  std::vector<Instant> t;
  for (int i = 0; i < 2000; ++i) t.push_back(start + Duration::seconds(i * 302.17));
  std::vector<StateItrf> batch(t.size());
  eph.statesAt(t.data(), t.size(), batch.data());
  double worst_r = 0, worst_v = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const StateItrf s = eph.stateAt(t[i]);
    worst_r = std::max(worst_r, (s.r_m - batch[i].r_m).norm());
    worst_v = std::max(worst_v, (s.v_mps - batch[i].v_mps).norm());
  }
  EXPECT_LT(worst_r, 1e-5);
  EXPECT_LT(worst_v, 1e-8);
}

TEST(Sgp4Ephemeris, RadiusEnvelopeHoldsOverAWeek) {
  for (double bstar : {0.30295e-4, 5e-4}) {  // the real B* and a strongly decaying orbit
    sgp4::MeanElements el = graceFo();
    el.bstar_per_earth_radius = bstar;
    const Instant start = el.epoch();
    const Sgp4Ephemeris eph(el, start, start + Duration::days(7));
    double lo = 1e300, hi = 0;
    for (int i = 0; i <= 7 * 1440; ++i) {
      const double r = eph.stateAt(start + Duration::minutes(i)).r_m.norm();
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    EXPECT_LT(eph.minRadius(), lo) << bstar;
    EXPECT_GT(eph.maxRadius(), hi) << bstar;
    // and it is not uselessly wide
    EXPECT_GT(eph.minRadius(), lo - 200e3) << bstar;
    EXPECT_LT(eph.maxRadius(), hi + 200e3) << bstar;
  }
}

TEST(Sgp4Ephemeris, ErrorsNameTheSatelliteAndTheProblem) {
  const sgp4::MeanElements el = graceFo();
  const Sgp4Ephemeris eph(el, el.epoch(), el.epoch() + Duration::days(1));
  EXPECT_THROW(eph.stateAt(el.epoch() - Duration::seconds(1)), Error);
  EXPECT_THROW(Sgp4Ephemeris(el, el.epoch(), el.epoch()), Error);
  sgp4::MeanElements bad = el;
  bad.eccentricity = 1.5;
  try {
    Sgp4Ephemeris e2(bad, el.epoch(), el.epoch() + Duration::days(1));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnprocessable);
    EXPECT_NE(e.message().find("43476"), std::string::npos);
  }
  // A satellite that decays inside the span.
  sgp4::MeanElements decay = el;
  decay.mean_motion_rev_per_day = 16.3;
  decay.bstar_per_earth_radius = 0.05;
  const Sgp4Ephemeris e3(decay, el.epoch(), el.epoch() + Duration::days(30));
  try {
    for (int d = 0; d <= 30; ++d) e3.stateAt(el.epoch() + Duration::days(d));
    ADD_FAILURE() << "no decay seen";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNumerical);
    EXPECT_NE(e.message().find("SGP4 cannot propagate satellite 43476"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace ogns
