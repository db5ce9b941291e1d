// Observation epochs -> RDEKF measurement epochs (core/orbit/
// rdekf_measurements.h) with a stub ephemeris whose answer is known: the
// observable choice, the combination, the attached phase and the counts.

#include "core/orbit/rdekf_measurements.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/frames/sagnac.h"
#include "core/gnss/gps_constants.h"

namespace ogns::orbit {
namespace {

// GPS satellites fixed in ECEF, clock offset 1 us, no relativity, TGD 5 ns;
// PRN 9 has no data.
class StubEphemeris : public EphemerisSource {
 public:
  EphemerisStatus evaluate(const SatelliteId& sat, const Instant&, SatelliteState& out) const override {
    if (sat.prn == 9) return EphemerisStatus::kNoData;
    out = SatelliteState{};
    out.r_itrf_m = position(sat);
    out.clock_bias_s = 1e-6;
    out.tgd_s = 5e-9;
    return EphemerisStatus::kOk;
  }
  EphemerisStatus clock(const SatelliteId& sat, const Instant&, SatelliteClock& out) const override {
    if (sat.prn == 9) return EphemerisStatus::kNoData;
    out.bias_s = 1e-6;
    out.tgd_s = 5e-9;
    return EphemerisStatus::kOk;
  }
  std::string explain(const SatelliteId&, const Instant&) const override { return "stub"; }
  std::vector<SatelliteId> satellites() const override { return {}; }
  std::string_view kind() const override { return "stub"; }
  static Eigen::Vector3d position(const SatelliteId& s) { return {2.0e7 + 1e5 * s.prn, 1.0e7, 1.2e7}; }
};

ObservationHeader header(bool with_p2) {
  ObservationHeader h;
  ObsTypeList t;
  t.system = GnssSystem::kGps;
  t.codes = {ObsCode('C', '1', 'C'), ObsCode('L', '1', 'C'), ObsCode('C', '1', 'W')};
  if (with_p2) {
    t.codes.push_back(ObsCode('C', '2', 'W'));
    t.codes.push_back(ObsCode('L', '2', 'W'));
  }
  t.scale.assign(t.codes.size(), 1.0);
  h.types.push_back(t);
  return h;
}

ObservationEpoch epoch(const ObservationHeader& h) {
  ObservationEpoch e;
  e.t = Instant::fromGpsWeekTow(1419, 259200.0);
  e.reset(h.maxTypes());
  const auto add = [&](SatelliteId s, double c1, double l1, double p1, double p2, double l2) {
    const std::size_t i = e.addSatellite(s);
    e.at(i, 0).value = c1;
    e.at(i, 1).value = l1;
    e.at(i, 2).value = p1;
    if (e.stride > 3) {
      e.at(i, 3).value = p2;
      e.at(i, 4).value = l2;
    }
  };
  add({GnssSystem::kGps, 1}, 2.2e7, 1.15e8, 2.2e7 + 0.4, 2.2e7 + 2.0, 9.0e7);
  add({GnssSystem::kGps, 2}, 2.3e7, 1.20e8, 2.3e7 + 0.4, std::nan(""), 9.1e7);  // P2 blank
  add({GnssSystem::kGps, 9}, 2.4e7, 1.25e8, 2.4e7, 2.4e7, 9.2e7);              // no ephemeris
  add({GnssSystem::kGlonass, 3}, 2.1e7, 1.1e8, 2.1e7, 2.1e7, 8.5e7);          // not GPS
  e.at(0, 1).lli = 1;  // loss of lock on G01's L1
  return e;
}

TEST(RdekfMeasurements, C1WithSatelliteClockAndSagnac) {
  const ObservationHeader h = header(true);
  const StubEphemeris eph;
  MeasurementBuilder b(h, eph);
  MeasurementEpoch m;
  ASSERT_TRUE(b.build(epoch(h), m));
  ASSERT_EQ(m.pseudoranges.size(), 2u);  // G01, G02
  const PseudorangeObservation& o = m.pseudoranges[0];
  EXPECT_EQ(o.sat.prn, 1);
  // rho' = rho + c (b_s - T_GD) for L1 C/A (IS-GPS-200N 20.3.3.3.3.2).
  const double bs = 1e-6 - 5e-9;
  EXPECT_NEAR(o.pseudorange_m, 2.2e7 + gps::kSpeedOfLight * bs, 1e-6);
  // Satellite position rotated by the flight time rho'/c (Eq. 3.2).
  const Eigen::Vector3d expected =
      rotateForSignalFlight(StubEphemeris::position(o.sat), o.pseudorange_m / gps::kSpeedOfLight);
  EXPECT_LT((o.r_sat_itrf_m - expected).norm(), 1e-6);
  // L1 phase in metres with the same clock correction; the LLI is carried.
  EXPECT_NEAR(o.phase_m, 1.15e8 * gps::kWavelengthL1 + gps::kSpeedOfLight * bs, 1e-6);
  EXPECT_TRUE(o.phase_slip);
  EXPECT_TRUE(std::isnan(o.geometry_free_phase_m));
  const MeasurementBuildStats& s = b.stats();
  EXPECT_EQ(s.satellites_seen, 3);
  EXPECT_EQ(s.non_gps, 1);
  EXPECT_EQ(s.no_ephemeris[static_cast<std::size_t>(EphemerisStatus::kNoData)], 1);
  EXPECT_EQ(s.usable, 2);
}

TEST(RdekfMeasurements, IonosphereFreeCombination) {
  const ObservationHeader h = header(true);
  const StubEphemeris eph;
  MeasurementBuildOptions o;
  o.observable = PseudorangeObservable::kIonoFreeP1P2;
  MeasurementBuilder b(h, eph, o);
  MeasurementEpoch m;
  ASSERT_TRUE(b.build(epoch(h), m));
  ASSERT_EQ(m.pseudoranges.size(), 1u);  // G02 lacks P2
  EXPECT_EQ(b.stats().missing_observable, 1);
  const double g = gps::kGammaL1L2;
  const double p_if = (g * (2.2e7 + 0.4) - (2.2e7 + 2.0)) / (g - 1.0);
  // No T_GD for the combination.
  EXPECT_NEAR(m.pseudoranges[0].pseudorange_m, p_if + gps::kSpeedOfLight * 1e-6, 1e-6);
  const double l1 = 1.15e8 * gps::kWavelengthL1, l2 = 9.0e7 * gps::kWavelengthL2;
  EXPECT_NEAR(m.pseudoranges[0].geometry_free_phase_m, l1 - l2, 1e-6);
  EXPECT_NEAR(m.pseudoranges[0].phase_m, (g * l1 - l2) / (g - 1.0) + gps::kSpeedOfLight * 1e-6, 1e-6);
}

TEST(RdekfMeasurements, GraphicIsHalfCodePlusPhaseAndNeedsTheL1Phase) {
  // GRAPHIC (Yunck 1993): G = (C1 + lambda1 L1) / 2, both with the satellite
  // clock correction; C1 itself stays in pseudorange_m (used alongside).
  const ObservationHeader h = header(false);
  const StubEphemeris eph;
  MeasurementBuildOptions o;
  o.observable = PseudorangeObservable::kGraphicC1;
  MeasurementBuilder b(h, eph, o);
  MeasurementEpoch m;
  ASSERT_TRUE(b.build(epoch(h), m));
  ASSERT_EQ(m.pseudoranges.size(), 2u);
  const PseudorangeObservation& g = m.pseudoranges[0];
  const double bs = 1e-6 - 5e-9;
  EXPECT_NEAR(g.pseudorange_m, 2.2e7 + gps::kSpeedOfLight * bs, 1e-6);
  EXPECT_NEAR(g.graphic_m, 0.5 * (g.pseudorange_m + g.phase_m), 1e-6);
  EXPECT_NEAR(g.graphic_m, 0.5 * (2.2e7 + 1.15e8 * gps::kWavelengthL1) + gps::kSpeedOfLight * bs, 1e-6);
  EXPECT_TRUE(g.phase_slip);
  EXPECT_EQ(parsePseudorangeObservable("graphic"), PseudorangeObservable::kGraphicC1);
  EXPECT_STREQ(pseudorangeObservableName(PseudorangeObservable::kGraphicC1), "graphic");
  // Other observables leave it empty.
  MeasurementBuilder c1(h, eph);
  ASSERT_TRUE(c1.build(epoch(h), m));
  EXPECT_TRUE(std::isnan(m.pseudoranges[0].graphic_m));
  // Without the L1 phase: an error naming it.
  ObservationHeader no_phase = h;
  no_phase.types[0].codes = {ObsCode('C', '1', 'C'), ObsCode('C', '1', 'W')};
  no_phase.types[0].scale.assign(2, 1.0);
  try {
    MeasurementBuilder bad(no_phase, eph, o);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnprocessable);
    EXPECT_NE(e.message().find("L1 carrier phase"), std::string::npos);
  }
}

TEST(RdekfMeasurements, MissingCodesAreAnErrorNamingThem) {
  const ObservationHeader h = header(false);
  const StubEphemeris eph;
  MeasurementBuildOptions o;
  o.observable = PseudorangeObservable::kIonoFreeP1P2;
  try {
    MeasurementBuilder b(h, eph, o);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnprocessable);
    EXPECT_NE(e.message().find("P2"), std::string::npos);
  }
  EXPECT_EQ(parsePseudorangeObservable("if"), PseudorangeObservable::kIonoFreeP1P2);
  EXPECT_THROW(parsePseudorangeObservable("l5"), Error);
  // Event records give no measurement epoch.
  MeasurementBuilder b(h, eph);
  ObservationEpoch ev;
  ev.flag = kEpochExternalEvent;
  MeasurementEpoch m;
  EXPECT_FALSE(b.build(ev, m));
  EXPECT_EQ(b.stats().epochs_without_obs, 1);
}

}  // namespace
}  // namespace ogns::orbit
