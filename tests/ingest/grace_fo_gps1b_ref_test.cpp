// Real GRACE-FO RL04 ASCII GPS1B records (issue 19 item 5): parser and SPS
// regression on ../shared/data/grace-fo-2023-082 (GRACE C and D,
// 2023-03-23, with that day's broadcast navigation brdc0820.23n).
//
// Reference: the data README — the excerpt holds the full 196-line YAML
// header and the first 14 epochs (123 records, 00:00:00-00:02:10 GPS, 8-10
// PRNs each); the last-records files hold 8 records of the day's last epoch
// (23:59:50). An SPS on them gives an orbit radius of ~6,866 km with post-fit
// residuals below 1 m (the README's check that no digit above the metre level
// was mistyped when the records were copied). Bounds: residual RMS < 1 m per
// epoch, radius 6,850-6,900 km (GRACE-FO's ~490 km altitude; the radius
// varies by ~20 km around the near-polar orbit: 6,866-6,869 km in the first
// two minutes, 6,883 km at the last epoch), and the
// receiver time tags within 1 ms of the whole GPS second (the receiver clock is
// steered; the tags are not corrected by CLK1B).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "ingest/grace_l1b_reader.h"
#include "ingest/rinex_nav.h"
#include "tests/support/test_data.h"

namespace ogns::ingest {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct SpsResult {
  int epochs = 0, fixes = 0;
  double worst_rms_m = 0.0, r_min_km = 1e9, r_max_km = 0.0;
  std::vector<Instant> times;
  std::vector<int> sats;
};

SpsResult runSps(Gps1bReader& r, const EphemerisSource& eph, const std::optional<KlobucharCoefficients>& klob) {
  SpsResult out;
  const SpsMeasurementExtractor ex(r.observationHeader());
  SpsSolver solver(eph, SpsOptions{}, ex.availability(), klob);  // `ogns sps` defaults
  ObservationEpoch ep;
  SpsEpoch se;
  SpsSolution sol;
  while (r.next(ep)) {
    ++out.epochs;
    out.times.push_back(ep.t);
    out.sats.push_back(static_cast<int>(ep.size()));
    ex.extract(ep, se);
    if (!solver.solve(se, sol)) continue;
    ++out.fixes;
    out.worst_rms_m = std::max(out.worst_rms_m, sol.residual_rms_m);
    out.r_min_km = std::min(out.r_min_km, sol.r_itrf_m.norm() / 1e3);
    out.r_max_km = std::max(out.r_max_km, sol.r_itrf_m.norm() / 1e3);
  }
  return out;
}

class GraceFoGps1bRef : public ::testing::Test {
 protected:
  void SetUp() override {
    OGNS_REQUIRE_SHARED("grace-fo-2023-082/GPS1B_2023-03-23_C_04.excerpt.txt");
    OGNS_REQUIRE_SHARED("grace-fo-2023-082/brdc0820.23n");
    dir_ = test::sharedData("grace-fo-2023-082/");
    const NavFile nav = readNavigationFile(dir_ + "brdc0820.23n");
    BroadcastStoreOptions so;
    so.fit_margin_s = 60.0;
    store_ = std::make_unique<BroadcastEphemerisStore>(so);
    store_->add(nav.gps);
    store_->rejectInconsistent();
    klob_ = nav.gps_klobuchar;
  }
  std::string dir_;
  std::unique_ptr<BroadcastEphemerisStore> store_;
  std::optional<KlobucharCoefficients> klob_;
};

TEST_F(GraceFoGps1bRef, ExcerptFourteenEpochsAndSpsBelowOneMetre) {
  Gps1bReader r = Gps1bReader::open(dir_ + "GPS1B_2023-03-23_C_04.excerpt.txt");
  EXPECT_EQ(r.header().style, L1bHeaderStyle::kYaml);
  EXPECT_EQ(r.header().product, L1bProduct::kGps1b);
  EXPECT_EQ(r.header().num_records.value_or(-1), 71443);  // as declared for the full day
  const SpsResult s = runSps(r, *store_, klob_);
  EXPECT_EQ(s.epochs, 14);
  EXPECT_EQ(r.stats().records, 123);
  EXPECT_EQ(s.fixes, 14);
  for (int n : s.sats) {
    EXPECT_GE(n, 8);
    EXPECT_LE(n, 10);
  }
  const Instant t0 = Instant::fromCalendar({2023, 3, 23, 0, 0, 0.0}, TimeScale::kGps);
  ASSERT_FALSE(s.times.empty());
  EXPECT_LT(std::abs((s.times.front() - t0).toSeconds()), 1e-3);
  EXPECT_NEAR((s.times.back() - s.times.front()).toSeconds(), 130.0, 1e-3);
  EXPECT_LT(s.worst_rms_m, 1.0);
  EXPECT_GT(s.r_min_km, 6850.0);
  EXPECT_LT(s.r_max_km, 6900.0);
  std::printf("GRACE-FO C excerpt: %d epochs, %d fixes, worst post-fit RMS %.3f m, radius %.3f..%.3f km\n", s.epochs,
              s.fixes, s.worst_rms_m, s.r_min_km, s.r_max_km);
}

TEST_F(GraceFoGps1bRef, LastEpochOfBothSatellites) {
  // The last-records files have no header: the excerpt's header in front.
  const std::string excerpt = slurp(dir_ + "GPS1B_2023-03-23_C_04.excerpt.txt");
  const std::size_t end = excerpt.find("# End of YAML header");
  ASSERT_NE(end, std::string::npos);
  const std::string head = excerpt.substr(0, excerpt.find('\n', end) + 1);
  for (const char sat : {'C', 'D'}) {
    const std::string path = dir_ + "GPS1B_2023-03-23_" + sat + "_04.last-records.txt";
    if (!std::ifstream(path)) GTEST_SKIP() << "absent: " << path;
    const std::string text = head + slurp(path);
    Gps1bReader r(TextLineSource::fromMemory(path, text));
    const SpsResult s = runSps(r, *store_, klob_);
    EXPECT_EQ(s.epochs, 1) << sat;
    EXPECT_EQ(r.stats().records, 8) << sat;
    EXPECT_EQ(s.fixes, 1) << sat;
    ASSERT_EQ(s.times.size(), 1u);
    const Instant t = Instant::fromCalendar({2023, 3, 23, 23, 59, 50.0}, TimeScale::kGps);
    EXPECT_LT(std::abs((s.times.front() - t).toSeconds()), 1e-3) << sat;
    EXPECT_LT(s.worst_rms_m, 1.0) << sat;
    EXPECT_GT(s.r_min_km, 6850.0) << sat;
    EXPECT_LT(s.r_max_km, 6900.0) << sat;
    std::printf("GRACE-FO %c last epoch: post-fit RMS %.3f m, radius %.3f km\n", sat, s.worst_rms_m, s.r_min_km);
  }
}

}  // namespace
}  // namespace ogns::ingest
