// RINEX 3.04 observation writer: the epochs of a simulated 20 minutes (dual
// frequency: C1C L1C D1C S1C C2W L2W S2W) written and read back by
// ingest/rinex_obs_reader.h are the same to the format's resolution. The
// simulator already rounds to it (1 mm, 0.001 cycle, 0.001 Hz, 0.001
// dB-Hz), so the values must come back exactly as F14.3 reads them (within
// 1e-6 of the written value), with the same LLI and signal strength, the
// same satellites and time tags; the header as given.

#include "ingest/rinex_obs_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "ingest/rinex_obs_reader.h"
#include "tests/ingest/sim_writers_fixture.h"

namespace ogns::ingest {
namespace {

ObservationHeader headerFor(const sim::MissionSimulator& s, const Instant& first) {
  ObservationHeader h;
  h.program = "test";
  h.date = "20250320 000000 UTC";
  h.marker_name = "SIM";
  h.marker_type = "SPACEBORNE";
  h.receiver_type = "OGNS-SIM L1";
  h.antenna_type = "ZENITH PATCH";
  h.types = {s.observationTypes()};
  h.interval_s = 10.0;
  h.time_of_first_obs = first;
  h.leap_seconds = 18;
  h.comments = {"a comment that is longer than sixty characters so that the writer has to wrap it onto two lines"};
  return h;
}

TEST(RinexObsWriter, SimulatedEpochsRoundTrip) {
  const auto& day = test::shortSimulation();
  ASSERT_GT(day.epochs.size(), 100u);
  std::ostringstream os;
  RinexObsWriter w(os, headerFor(*day.simulator, day.epochs.front().t));
  for (const ObservationEpoch& e : day.epochs) w.write(e);
  EXPECT_EQ(w.epochsWritten(), static_cast<std::int64_t>(day.epochs.size()));
  const std::string text = os.str();
  RinexObsReader rd = RinexObsReader::fromMemory("obs.rnx", text);
  const ObservationHeader& h = rd.header();
  EXPECT_EQ(h.major_version, 3);
  EXPECT_DOUBLE_EQ(h.version, 3.04);
  EXPECT_EQ(h.marker_name, "SIM");
  EXPECT_EQ(h.marker_type, "SPACEBORNE");
  ASSERT_EQ(h.types.size(), 1u);
  EXPECT_EQ(h.types[0].codes, day.simulator->observationTypes().codes);
  EXPECT_EQ(h.types[0].codes.size(), 7u);
  ASSERT_TRUE(h.time_of_first_obs.has_value());
  EXPECT_EQ(*h.time_of_first_obs, day.epochs.front().t);
  EXPECT_EQ(h.leap_seconds, 18);
  EXPECT_EQ(h.phase_shift_records, 2);  // L1C, L2W
  ASSERT_EQ(h.comments.size(), 2u);
  ObservationEpoch e;
  std::size_t k = 0;
  std::int64_t values = 0;
  while (rd.next(e)) {
    ASSERT_LT(k, day.epochs.size());
    const ObservationEpoch& x = day.epochs[k];
    EXPECT_EQ(e.t, x.t);
    ASSERT_EQ(e.satellites, x.satellites);
    for (std::size_t i = 0; i < e.size(); ++i)
      for (int s = 0; s < x.stride; ++s) {
        const ObsValue& a = e.at(i, s);
        const ObsValue& b = x.at(i, s);
        ASSERT_EQ(a.present(), b.present());
        if (!b.present()) continue;
        EXPECT_NEAR(a.value, b.value, 1e-6);
        EXPECT_EQ(a.lli, b.lli);
        EXPECT_EQ(a.ssi, b.ssi);
        ++values;
      }
    ++k;
  }
  EXPECT_EQ(k, day.epochs.size());
  EXPECT_EQ(rd.stats().observations, values);
  std::istringstream is(text);
  std::string line;
  bool in_header = true;
  while (std::getline(is, line)) {
    if (in_header) {
      EXPECT_EQ(line.size(), 80u) << line;  // label in columns 61-80
      in_header = line.find("END OF HEADER") == std::string::npos;
    } else {
      EXPECT_LE(line.size(), 3u + 7u * 16u) << line;
    }
  }
}

TEST(RinexObsWriter, RefusesValuesAndOrderTheFormatCannotHold) {
  const auto& day = test::shortSimulation();
  std::ostringstream os;
  RinexObsWriter w(os, headerFor(*day.simulator, day.epochs.front().t));
  w.write(day.epochs[1]);
  EXPECT_THROW(w.write(day.epochs[0]), Error);  // out of order
  ObservationEpoch big = day.epochs[2];
  big.at(0, 0).value = 2e10;
  EXPECT_THROW(w.write(big), Error);
  ObservationEpoch glo = day.epochs[3];
  glo.satellites[0] = SatelliteId{GnssSystem::kGlonass, 1};
  EXPECT_THROW(w.write(glo), Error);  // no types for R
  ObservationHeader no_first = headerFor(*day.simulator, day.epochs.front().t);
  no_first.time_of_first_obs.reset();
  std::ostringstream os2;
  EXPECT_THROW(RinexObsWriter(os2, no_first), Error);
}

}  // namespace
}  // namespace ogns::ingest
