#include "core/gnss/sps_measurement.h"

#include <gtest/gtest.h>

namespace ogns {
namespace {

ObservationHeader header(std::initializer_list<ObsCode> codes) {
  ObservationHeader h;
  ObsTypeList t;
  t.system = GnssSystem::kGps;
  t.codes = codes;
  h.types.push_back(t);
  return h;
}

TEST(SpsMeasurement, PicksObservablesBySignal) {
  // GRACE-B's RINEX 2.20 list: L1 L2 C1 P1 P2 LA SA S1 S2 -> L1W L2W C1C C1W C2W L1C S1C S1W S2W.
  const ObservationHeader h = header({{'L', '1', 'W'}, {'L', '2', 'W'}, {'C', '1', 'C'}, {'C', '1', 'W'},
                                      {'C', '2', 'W'}, {'L', '1', 'C'}, {'S', '1', 'C'}, {'S', '1', 'W'}});
  SpsMeasurementExtractor ex(h);
  const SpsAvailability& a = ex.availability();
  EXPECT_TRUE(a.c1 && a.p1 && a.p2 && a.l1 && a.l2 && a.s1);
  EXPECT_FALSE(a.d1);
  ObservationEpoch ep;
  ep.reset(h.maxTypes());
  ep.t = Instant::fromGpsWeekTow(1594, 172800.0);
  const std::size_t i = ep.addSatellite({GnssSystem::kGps, 11});
  for (int k = 0; k < 8; ++k) ep.at(i, k).value = 100.0 + k;
  ep.at(i, 0).lli = 1;
  ep.addSatellite({GnssSystem::kGlonass, 3});
  SpsEpoch out;
  ex.extract(ep, out);
  ASSERT_EQ(out.sats.size(), 1u);
  EXPECT_EQ(out.skipped_other_systems, 1);
  const SpsSatelliteObs& o = out.sats[0];
  EXPECT_EQ(o.l1_cyc, 100.0);  // L1W pairs with L2W
  EXPECT_EQ(o.l2_cyc, 101.0);
  EXPECT_EQ(o.c1_m, 102.0);
  EXPECT_EQ(o.p1_m, 103.0);
  EXPECT_EQ(o.p2_m, 104.0);
  EXPECT_EQ(o.s1, 106.0);  // S1C before S1W
  EXPECT_EQ(o.lli1, 1);
  EXPECT_TRUE(std::isnan(o.d1_hz));
}

TEST(SpsMeasurement, SingleFrequencyFileUsesTheCaPhase) {
  const ObservationHeader h = header({{'C', '1', 'C'}, {'L', '1', 'C'}, {'D', '1', 'C'}});
  SpsMeasurementExtractor ex(h);
  EXPECT_TRUE(ex.availability().l1);
  EXPECT_TRUE(ex.availability().d1);
  EXPECT_FALSE(ex.availability().p1);
  ObservationEpoch ep;
  ep.reset(3);
  ep.flag = kEpochHeaderInfo;  // an event record: no observations
  SpsEpoch out;
  ex.extract(ep, out);
  EXPECT_TRUE(out.sats.empty());
  EXPECT_EQ(out.flag, kEpochHeaderInfo);
}

}  // namespace
}  // namespace ogns
