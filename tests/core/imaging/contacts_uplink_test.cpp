// Ground-station contacts and the upload deadline (issue 16).
//
// Contacts are the exact event search (core/flyby/exact_predictor.h) with
// the station as the site and its elevation mask. Reference (issue 16 allows
// it: "check the elevation at ogns's times, as precise peers may be coarser
// than 1 ms"): at every rise and set ogns reports, the elevation of the
// satellite, computed independently here from the same ephemeris through
// core/frames/topocentric.h, equals the mask to within what 1 ms of timing
// allows, |d elevation / dt| * 1 ms (+1e-9 rad).

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/frames/topocentric.h"
#include "core/imaging/uplink.h"

namespace ogns::imaging {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sgp4::MeanElements graceFo() {
  // 1 43476U 18047A   20335.81807184  .00000770  00000-0  30295-4 0  9991
  // 2 43476  88.9826 115.2737 0017012 357.1452   2.9695 15.24120600140558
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

std::vector<Target> stations() {
  std::vector<Target> s(3);
  s[0].name = "Svalbard";
  s[0].site = Geodetic::fromDegrees(78.23, 15.39, 500.0);
  s[0].min_elevation_rad = 5 * kDeg;
  s[1].name = "Halifax";
  s[1].site = Geodetic::fromDegrees(44.65, -63.57, 30.0);
  s[1].min_elevation_rad = 10 * kDeg;
  s[2].name = "Hartebeesthoek";
  s[2].site = Geodetic::fromDegrees(-25.89, 27.69, 1415.0);
  s[2].min_elevation_rad = 0.0;
  return s;
}

TEST(GroundContactsRef, ElevationAtRiseAndSetIsTheMask) {
  const Instant t0 = Instant::fromUtc(2020, 12, 2), t1 = t0 + Duration::days(2);
  const Sgp4Ephemeris eph(graceFo(), t0 - Duration::hours(1), t1 + Duration::hours(1));
  const std::vector<Target> st = stations();
  const std::vector<Pass> contacts = findPassesExact(eph, st, t0, t1);
  ASSERT_GT(contacts.size(), 20u);  // Svalbard alone sees ~10 passes a day at 89 deg inclination
  double worst_rad = 0.0, worst_bound = 0.0;
  for (const Pass& c : contacts) {
    const Topocentric topo(st[c.target].site);
    for (const auto& [t, cut] : {std::pair{c.rise, c.starts_at_window}, std::pair{c.set, c.ends_at_window}}) {
      if (cut) continue;  // cut by the search window, not a crossing
      const double el = topo.elevation(eph.stateAt(t).r_m);
      const double h = 0.5;
      const double rate = (topo.elevation(eph.stateAt(t + Duration::seconds(h)).r_m) -
                           topo.elevation(eph.stateAt(t - Duration::seconds(h)).r_m)) / (2 * h);
      const double bound = std::abs(rate) * 1e-3 + 1e-9;  // 1 ms of timing (ExactSearchOptions default)
      EXPECT_LE(std::abs(el - st[c.target].min_elevation_rad), bound) << st[c.target].name << " " << t.toIso8601(3);
      worst_rad = std::max(worst_rad, std::abs(el - st[c.target].min_elevation_rad));
      worst_bound = std::max(worst_bound, bound);
    }
    EXPECT_GT(c.max_elevation_rad, st[c.target].min_elevation_rad);
  }
  std::printf("%zu contacts over 2 days; worst |elevation - mask| at rise/set %.2e deg (bound up to %.2e deg)\n",
              contacts.size(), worst_rad / kDeg, worst_bound / kDeg);
}

Pass contact(std::size_t station, double rise_s, double set_s) {
  const Instant t0 = Instant::fromUtc(2020, 12, 2);
  Pass p;
  p.target = station;
  p.rise = t0 + Duration::seconds(rise_s);
  p.set = t0 + Duration::seconds(set_s);
  p.culmination = t0 + Duration::seconds(0.5 * (rise_s + set_s));
  return p;
}

TEST(UplinkDeadline, LatestContactEndingBeforeTheFirstCommandWithMargin) {
  const std::vector<std::string> names = {"Svalbard", "Halifax"};
  const std::vector<Pass> c = {contact(0, 0, 600), contact(1, 3000, 3030), contact(1, 3200, 3500), contact(0, 6000, 6600)};
  const Instant first = Instant::fromUtc(2020, 12, 2) + Duration::seconds(4500);
  const UplinkChoice u = chooseUplinkContact(c, names, first, 600.0, 60.0);
  ASSERT_TRUE(u.ok);
  EXPECT_EQ(*u.contact, 2u);  // ends 3500 <= 4500 - 600; the 30 s one is too short; 6000.. is too late
  EXPECT_NEAR((u.deadline - c[2].set).toSeconds(), 0.0, 1e-9);
  EXPECT_NE(u.note.find("Halifax"), std::string::npos);
  // A margin that leaves only the first contact
  EXPECT_EQ(*chooseUplinkContact(c, names, first, 1100.0, 60.0).contact, 0u);
  // None in time: the note names the time a contact must end by and the earliest contact
  const UplinkChoice late = chooseUplinkContact(c, names, Instant::fromUtc(2020, 12, 2) + Duration::seconds(500), 60.0, 60.0);
  EXPECT_FALSE(late.ok);
  EXPECT_NE(late.note.find("a contact ending by 2020-12-02T00:07:20Z is needed"), std::string::npos) << late.note;
  EXPECT_NE(late.note.find("Svalbard"), std::string::npos) << late.note;
  EXPECT_THROW(chooseUplinkContact(c, names, first, -1.0, 60.0), Error);
}

}  // namespace
}  // namespace ogns::imaging
