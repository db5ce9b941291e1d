// RINEX 3.04 GPS navigation writer: the reference-constellation records of
// a simulated day written and read back by ingest/rinex_nav.h give the same
// fields to the format's 13 significant digits and the same IS-GPS-200
// positions (tolerance 1 mm: 1e-12 relative on sqrt(A) and M0 is ~3e-5 m),
// the header's Klobuchar set and leap seconds survive, and every line has
// the 80-column layout of Table A6.

#include "ingest/rinex_nav_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "ingest/common/line_source.h"
#include "ingest/rinex_nav.h"
#include "tests/ingest/sim_writers_fixture.h"

namespace ogns::ingest {
namespace {

void expectRel(double a, double b, const char* what) {
  EXPECT_LE(std::abs(a - b), 1e-12 * std::max(std::abs(b), 1e-300) + 1e-24) << what << ": " << a << " vs " << b;
}

TEST(RinexNavWriter, SimulatedRecordsRoundTrip) {
  const auto& day = test::shortSimulation();
  const std::vector<GpsEphemeris>& recs = day.simulator->gpsRecords();
  ASSERT_GE(recs.size(), 24u);
  std::ostringstream os;
  NavWriteInfo info;
  info.program = "test";
  info.date = "20250320 000000 UTC";
  info.comments = {"round trip"};
  writeRinexNav(os, day.simulator->navHeader(), recs, info);
  const std::string text = os.str();
  auto src = TextLineSource::fromMemory("gps.rnx", text);
  const NavFile nav = readNavigation(*src);
  EXPECT_DOUBLE_EQ(nav.header.version, 3.04);
  ASSERT_TRUE(nav.gps_klobuchar.has_value());
  const KlobucharCoefficients& k0 = day.scenario.receiver.ionosphere.klobuchar;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(nav.gps_klobuchar->alpha[i], k0.alpha[i], 1e-4 * std::abs(k0.alpha[i]));  // D12.4
    EXPECT_NEAR(nav.gps_klobuchar->beta[i], k0.beta[i], 1e-4 * std::abs(k0.beta[i]));
  }
  ASSERT_TRUE(nav.header.leap_seconds.has_value());
  ASSERT_EQ(nav.gps.size(), recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const GpsEphemeris& a = nav.gps[i];
    const GpsEphemeris& b = recs[i];
    ASSERT_EQ(a.sat, b.sat);
    EXPECT_EQ(a.toc, b.toc);
    EXPECT_EQ(a.iode, b.iode);
    EXPECT_EQ(a.iodc, b.iodc);
    EXPECT_TRUE(iodConsistent(a));
    EXPECT_EQ(a.week, b.week);
    EXPECT_EQ(a.health, b.health);
    EXPECT_DOUBLE_EQ(a.toe_sow, b.toe_sow);
    expectRel(a.sqrt_a, b.sqrt_a, "sqrt_a");
    expectRel(a.m0_rad, b.m0_rad, "M0");
    expectRel(a.omega0_rad, b.omega0_rad, "Omega0");
    expectRel(a.i0_rad, b.i0_rad, "i0");
    expectRel(a.omega_dot_radps, b.omega_dot_radps, "OmegaDot");
    expectRel(a.af0_s, b.af0_s, "af0");
    expectRel(a.af1_sps, b.af1_sps, "af1");
    expectRel(a.tgd_s, b.tgd_s, "TGD");
    for (double dt : {0.0, 1800.0, 7200.0}) {
      const Instant t = b.toc + Duration::seconds(dt);
      EXPECT_LT((evaluateGpsOrbit(a, t).r_itrf_m - evaluateGpsOrbit(b, t).r_itrf_m).norm(), 1e-3);
      EXPECT_NEAR(evaluateGpsClock(a, t).bias_s, evaluateGpsClock(b, t).bias_s, 1e-15);
    }
  }
  std::istringstream is(text);
  std::string line;
  bool in_header = true;
  while (std::getline(is, line)) {
    EXPECT_LE(line.size(), 80u) << line;
    if (in_header) {
      in_header = line.find("END OF HEADER") == std::string::npos;
      continue;
    }
    // Record lines: "Gnn yyyy ..." or 4 blanks + 4 D19.12 fields.
    if (line[0] == 'G') EXPECT_EQ(line.size(), 80u) << line;
    else EXPECT_EQ(line.substr(0, 4), "    ") << line;
  }
}

TEST(RinexNavWriter, RefusesRecordsTheFormatCannotHold) {
  GpsEphemeris e = test::shortSimulation().simulator->gpsRecords().front();
  e.toc = e.toc + Duration::seconds(0.5);  // the record line has whole seconds
  EXPECT_THROW(formatRinexNavRecord(e), Error);
  e = test::shortSimulation().simulator->gpsRecords().front();
  e.sat = SatelliteId{GnssSystem::kGalileo, 1};
  EXPECT_THROW(formatRinexNavRecord(e), Error);
}

}  // namespace
}  // namespace ogns::ingest
