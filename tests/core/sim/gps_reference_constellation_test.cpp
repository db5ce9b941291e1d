// The 24-slot reference constellation as broadcast records: the slot table
// (GPS SPS PS 2008 Table 3.1-1), records that IS-GPS-200 evaluates to the
// nominal orbit, consistent clocks and issue-of-data numbers.

#include "core/sim/gps_reference_constellation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/gps_constants.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrapDeg(double d) {
  d = std::fmod(d, 360.0);
  return d < 0 ? d + 360.0 : d;
}

// Reference: GPS SPS Performance Standard 4th ed. (2008) Table 3.1-1 (also
// 2001 Table 3-1): at 1993-07-01 00:00 UTC with GHA 18h36m14.4s, every slot's
// RAAN and argument of latitude as tabulated. The inertial angles are
// recovered from the ECEF position by undoing the GHA; tolerance 1e-9 deg
// (numerical only: the model is built from the table).
TEST(ReferenceConstellationRef, SlotsAtTheDefinedEpochAreTheTable) {
  const ReferenceOrbit& o = referenceOrbit();
  EXPECT_EQ(o.epoch, Instant::fromUtc(1993, 7, 1));
  EXPECT_NEAR(o.gha_rad / kDeg, 279.06, 1e-12);  // 18h36m14.4s * 15 deg/h
  EXPECT_NEAR(o.inclination_rad / kDeg, 55.0, 1e-12);
  EXPECT_EQ(o.a_m, 26559.7e3);
  const auto& slots = referenceSlots();
  ASSERT_EQ(slots.size(), 24u);
  for (int k = 0; k < 24; ++k) {
    const Eigen::Vector3d r = referenceSlotPosition(k, o.epoch);
    const double c = std::cos(o.gha_rad), s = std::sin(o.gha_rad);
    const Eigen::Vector3d ri(c * r.x() - s * r.y(), s * r.x() + c * r.y(), r.z());  // Rz(-GHA)
    EXPECT_NEAR(ri.norm(), o.a_m, 1e-6);
    // Node direction from the slot's RAAN; argument of latitude from it.
    const double raan = slots[static_cast<std::size_t>(k)].raan_deg * kDeg;
    const Eigen::Vector3d n(std::cos(raan), std::sin(raan), 0.0);
    const Eigen::Vector3d w(-std::sin(raan) * std::cos(o.inclination_rad), std::cos(raan) * std::cos(o.inclination_rad),
                            std::sin(o.inclination_rad));
    EXPECT_NEAR(ri.dot(n.cross(w)), 0.0, 1e-6) << slots[static_cast<std::size_t>(k)].name;  // in the plane
    const double u = wrapDeg(std::atan2(ri.dot(w), ri.dot(n)) / kDeg);
    EXPECT_NEAR(u, slots[static_cast<std::size_t>(k)].arg_lat_deg, 1e-9) << slots[static_cast<std::size_t>(k)].name;
  }
  // Six planes 60 deg apart, four slots each.
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 4; ++q)
      EXPECT_NEAR(slots[static_cast<std::size_t>(4 * p + q)].raan_deg, wrapDeg(272.847 + 60.0 * p), 1e-9);
}

TEST(ReferenceConstellation, NodalRegressionIsTheJ2Rate) {
  // -3/2 n J2 (R/a)^2 cos i for GPS: about -0.039 deg/day.
  EXPECT_NEAR(referenceOrbit().node_rate_radps * 86400.0 / kDeg, -0.0388, 0.0005);
}

TEST(ReferenceConstellation, RecordsEvaluateToTheNominalOrbit) {
  const Instant start = Instant::fromCalendar({2025, 3, 20, 0, 0, 0.0}, TimeScale::kGps);
  const Instant stop = start + Duration::hours(24);
  const auto recs = referenceConstellationRecords(start, stop, 1);
  ASSERT_EQ(recs.size(), 24u * 13u);  // toe 00:00 .. 24:00 every 2 h
  BroadcastEphemerisStore store;
  store.add(recs);
  EXPECT_EQ(store.size(), recs.size());  // none rejected (IODE/IODC, elements)
  EXPECT_EQ(store.rejected().size(), 0u);
  double worst = 0.0;
  for (const GpsEphemeris& e : recs) {
    EXPECT_TRUE(iodConsistent(e));
    EXPECT_EQ(e.health, 0);
    EXPECT_EQ(e.toc, e.toe);
    for (double dt : {-7200.0, -3600.0, 0.0, 1800.0, 7200.0}) {
      const Instant t = e.toe + Duration::seconds(dt);
      const Eigen::Vector3d want = referenceSlotPosition(e.sat.prn - 1, t);
      const GpsOrbitState got = evaluateGpsOrbit(e, t);
      worst = std::max(worst, (got.r_itrf_m - want).norm());
    }
  }
  // Limit: the 13-digit rounding of M0 and OMEGA0 (~3e-12 rad * 26,560 km).
  EXPECT_LT(worst, 1e-3);
}

TEST(ReferenceConstellation, ConsecutiveRecordsAgreeAndClocksAreContinuous) {
  const Instant start = Instant::fromCalendar({2025, 3, 20, 1, 0, 0.0}, TimeScale::kGps);
  const auto recs = referenceConstellationRecords(start, start + Duration::hours(6), 9);
  for (std::size_t i = 1; i < recs.size(); ++i) {
    const GpsEphemeris& a = recs[i - 1];
    const GpsEphemeris& b = recs[i];
    if (!(a.sat == b.sat)) continue;
    EXPECT_EQ((b.toe - a.toe).toSeconds(), 7200.0);
    EXPECT_NE(a.iode, b.iode);
    const Instant mid = a.toe + Duration::seconds(3600.0);
    EXPECT_LT((evaluateGpsOrbit(a, mid).r_itrf_m - evaluateGpsOrbit(b, mid).r_itrf_m).norm(), 1e-3);
    const GpsClockPolynomial ca = evaluateGpsClock(a, b.toc), cb = evaluateGpsClock(b, b.toc);
    EXPECT_NEAR(ca.bias_s, cb.bias_s, 1e-15);
    EXPECT_LT(std::abs(a.af0_s), 5e-4);
    EXPECT_LT(std::abs(a.af1_sps), 5e-12);
    EXPECT_LT(std::abs(a.tgd_s), 1e-8);
  }
}

TEST(ReferenceConstellation, SeedChangesClocksNotOrbits) {
  const Instant t0 = Instant::fromCalendar({2025, 3, 20, 0, 0, 0.0}, TimeScale::kGps);
  const auto a = referenceConstellationRecords(t0, t0, 1), b = referenceConstellationRecords(t0, t0, 2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a[0].m0_rad, b[0].m0_rad);
  EXPECT_NE(a[0].af0_s, b[0].af0_s);
}

TEST(ReferenceConstellation, FieldsHoldThirteenSignificantDigits) {
  EXPECT_EQ(roundToSignificantDigits(1.2345678901234567, 13), 1.234567890123);
  EXPECT_EQ(roundToSignificantDigits(-7.834958857709123e-09, 13), -7.834958857709e-09);
  EXPECT_EQ(roundToSignificantDigits(0.0, 13), 0.0);
  const auto recs = referenceConstellationRecords(Instant::fromGpsSeconds(1.4e9), Instant::fromGpsSeconds(1.4e9), 3);
  for (const auto& e : recs) {
    EXPECT_EQ(e.m0_rad, roundToSignificantDigits(e.m0_rad, 13));
    EXPECT_EQ(e.omega0_rad, roundToSignificantDigits(e.omega0_rad, 13));
    EXPECT_EQ(e.af0_s, roundToSignificantDigits(e.af0_s, 13));
  }
}

TEST(ReferenceConstellation, RejectsBadArguments) {
  const Instant t0 = Instant::fromGpsSeconds(1.4e9);
  EXPECT_THROW(referenceConstellationRecords(t0, t0 - Duration::seconds(1), 1), Error);
  ReferenceConstellationOptions o;
  o.toe_interval_s = 5.0 * 3600.0;  // longer than the 4 h fit interval
  EXPECT_THROW(referenceConstellationRecords(t0, t0, 1, o), Error);
}

}  // namespace
}  // namespace ogns::sim
