// SP3-c writer: write -> ingest/sp3.h reader -> the same values to the
// format's resolution (1 mm position F14.6 km, 1e-5 m/s velocity F14.6
// dm/s, 1 ps clock F14.6 us, 1e-16 s/s clock rate), the header as
// announced, and the errors the writer promises.

#include "ingest/sp3_writer.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/error.h"
#include "ingest/common/line_source.h"
#include "ingest/sp3.h"
#include "tests/ingest/sim_writers_fixture.h"

namespace ogns::ingest {
namespace {

Sp3WriteHeader leoHeader(const Instant& start, int epochs, double interval) {
  Sp3WriteHeader h;
  h.start = start;
  h.epochs = epochs;
  h.interval_s = interval;
  h.satellites = {SatelliteId{GnssSystem::kLeo, 1}};
  h.comments = {"round-trip test"};
  return h;
}

TEST(Sp3Writer, SimulatedTruthRoundTripsToTheFormatResolution) {
  const auto& day = test::shortSimulation();
  const sim::TruthOrbit& truth = day.simulator->truth();
  const Instant t0 = day.scenario.start;
  const int n = 121;  // 20 min at 10 s
  std::ostringstream os;
  Sp3Writer w(os, leoHeader(t0, n, 10.0));
  std::vector<Sp3WriteRecord> written;
  for (int k = 0; k < n; ++k) {
    const Instant t = t0 + Duration::seconds(10.0 * k);
    const StateItrf s = truth.itrfAt(t);
    Sp3WriteRecord r;
    r.sat = SatelliteId{GnssSystem::kLeo, 1};
    r.r_m = s.r_m;
    r.v_mps = s.v_mps;
    r.clock_s = day.simulator->receiverClockAt(t).bias_s;
    r.clock_rate_sps = day.simulator->receiverClockAt(t).drift_sps;
    if (k == 5) r.clock_s.reset();  // bad-value marker
    w.epoch(t, std::span<const Sp3WriteRecord>(&r, 1));
    written.push_back(r);
  }
  w.finish();
  const std::string text = os.str();
  auto src = TextLineSource::fromMemory("truth.sp3", text);
  Sp3Reader rd(*src);
  const Sp3Header& h = rd.header();
  EXPECT_EQ(h.version, 'c');
  EXPECT_EQ(h.pv_flag, 'V');
  EXPECT_EQ(h.epochs, n);
  EXPECT_DOUBLE_EQ(h.interval_s, 10.0);
  EXPECT_EQ(h.start, t0);
  EXPECT_EQ(h.file_type, 'L');
  ASSERT_EQ(h.satellites.size(), 1u);
  EXPECT_EQ(h.satellites[0], (SatelliteId{GnssSystem::kLeo, 1}));
  Sp3Epoch ep;
  int k = 0;
  while (rd.next(ep)) {
    ASSERT_LT(k, n);
    EXPECT_EQ(ep.t, t0 + Duration::seconds(10.0 * k));
    ASSERT_EQ(ep.entries.size(), 1u);
    const Sp3Entry& e = ep.entries[0];
    const Sp3WriteRecord& r = written[static_cast<std::size_t>(k)];
    ASSERT_TRUE(e.has_position && e.has_velocity);
    EXPECT_LE((e.r_itrf_m - r.r_m).cwiseAbs().maxCoeff(), 0.5e-3 + 1e-9);      // half of 1 mm
    EXPECT_LE((e.v_itrf_mps - r.v_mps).cwiseAbs().maxCoeff(), 0.5e-5 + 1e-12);  // half of 1e-5 m/s
    EXPECT_EQ(e.has_clock, k != 5);
    if (e.has_clock) {
      EXPECT_NEAR(e.clock_s, *r.clock_s, 0.5e-12 + 1e-18);
    }
    ASSERT_TRUE(e.has_clock_rate);
    EXPECT_NEAR(e.clock_rate_sps, *r.clock_rate_sps, 0.5e-16 + 1e-22);
    ++k;
  }
  EXPECT_EQ(k, n);
  EXPECT_FALSE(rd.counts().eof_missing);
  // Every line is at most 80 columns (SP3-c: 60 for header lines 1-22, 80 for /* lines).
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) EXPECT_LE(line.size(), 80u) << line;
}

TEST(Sp3Writer, RefusesWhatTheHeaderCannotSay) {
  std::ostringstream os;
  const Instant t0 = Instant::fromGpsSeconds(1.4e9);
  Sp3WriteHeader none = leoHeader(t0, 2, 10.0);
  none.satellites.clear();
  EXPECT_THROW(Sp3Writer(os, none), Error);
  EXPECT_THROW(Sp3Writer(os, leoHeader(t0, 0, 10.0)), Error);
  EXPECT_THROW(Sp3Writer(os, leoHeader(t0, 2, 0.0)), Error);
  Sp3Writer w(os, leoHeader(t0, 2, 10.0));
  Sp3WriteRecord r;
  r.sat = SatelliteId{GnssSystem::kLeo, 1};
  r.r_m = Eigen::Vector3d(6878e3, 0, 0);
  w.epoch(t0 + Duration::seconds(10), std::span<const Sp3WriteRecord>(&r, 1));
  EXPECT_THROW(w.epoch(t0, std::span<const Sp3WriteRecord>(&r, 1)), Error);  // out of order
  EXPECT_THROW(w.finish(), Error);                                          // 1 of 2 epochs
}

}  // namespace
}  // namespace ogns::ingest
