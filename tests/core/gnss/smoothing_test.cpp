#include "core/gnss/smoothing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/gnss/gps_constants.h"
#include "core/gnss/ionosphere.h"

namespace ogns {
namespace {

constexpr double kL1 = gps::kWavelengthL1, kL2 = gps::kWavelengthL2;

// Synthetic arc: range growing 3 km per epoch, ionosphere drifting slowly,
// code noise +-0.6 m (deterministic).
struct Arc {
  double rho(int k) const { return 2.2e7 + 3000.0 * k; }
  double iono(int k) const { return 4.0 + 0.01 * k; }
  double noise(int k) const { return 0.6 * std::sin(1.7 * k + 0.3); }
  double p1(int k) const { return rho(k) + iono(k) + noise(k); }
  double p2(int k) const { return rho(k) + gps::kGammaL1L2 * iono(k) - noise(k); }
  double l1(int k) const { return rho(k) - iono(k) + 120.0 * kL1; }
  double l2(int k) const { return rho(k) - gps::kGammaL1L2 * iono(k) + 95.0 * kL2; }
};

TEST(SatelliteArc, ContinuousArcAndEachBreakReason) {
  const Arc a;
  ArcOptions o;
  SatelliteArc arc;
  EXPECT_EQ(arc.update(0, a.l1(0), a.l2(0), a.p1(0), a.p2(0), 0, 0, o), kArcNew);
  for (int k = 1; k < 20; ++k) EXPECT_EQ(arc.update(10.0 * k, a.l1(k), a.l2(k), a.p1(k), a.p2(k), 0, 0, o), 0) << k;
  EXPECT_EQ(arc.length(), 20);
  // LLI bit 0.
  EXPECT_EQ(arc.update(200, a.l1(20), a.l2(20), a.p1(20), a.p2(20), 1, 0, o), kArcLossOfLock);
  EXPECT_EQ(arc.length(), 1);
  for (int k = 21; k < 30; ++k) arc.update(10.0 * k, a.l1(k), a.l2(k), a.p1(k), a.p2(k), 0, 0, o);
  // A one-cycle slip on L1: the geometry-free phase jumps by 0.19 m.
  EXPECT_EQ(arc.update(300, a.l1(30) + kL1, a.l2(30), a.p1(30), a.p2(30), 0, 0, o), kArcGeometryFree);
  for (int k = 31; k < 45; ++k) arc.update(10.0 * k, a.l1(k) + kL1, a.l2(k), a.p1(k), a.p2(k), 0, 0, o);
  // An (18, 14) slip: geometry-free change 18 lambda1 - 14 lambda2 = 6 mm (invisible), wide-lane 4 cycles.
  const double d1 = 18 * kL1, d2 = 14 * kL2;
  EXPECT_LT(std::abs(d1 - d2), 0.01);
  EXPECT_EQ(arc.update(450, a.l1(45) + kL1 + d1, a.l2(45) + d2, a.p1(45), a.p2(45), 0, 0, o), kArcMelbourneWubbena);
  // A gap longer than max_gap_s.
  EXPECT_EQ(arc.update(450 + 61, a.l1(46), a.l2(46), a.p1(46), a.p2(46), 0, 0, o), kArcGap);
  // No phase: no arc.
  EXPECT_EQ(arc.update(600, NAN, NAN, a.p1(47), a.p2(47), 0, 0, o), kArcNoPhase);
  EXPECT_EQ(arc.length(), 0);
  EXPECT_STREQ(arcBreakName(3), "geometry_free");
}

TEST(SatelliteArc, SingleFrequencyCodePhaseCheck) {
  const Arc a;
  ArcOptions o;
  SatelliteArc arc;
  for (int k = 0; k < 5; ++k) arc.update(10.0 * k, a.l1(k), NAN, a.p1(k), NAN, 0, 0, o);
  EXPECT_EQ(arc.update(50, a.l1(5) + 200 * kL1, NAN, a.p1(5), NAN, 0, 0, o), kArcCodePhase);  // 38 m slip
  // A receiver clock step seen by the code only is absorbed when announced.
  arc.update(60, a.l1(6) + 200 * kL1, NAN, a.p1(6), NAN, 0, 0, o);
  arc.shiftPhase(-300.0);
  EXPECT_EQ(arc.update(70, a.l1(7) + 200 * kL1, NAN, a.p1(7) + 300.0, NAN, 0, 0, o), 0);
}

TEST(HatchFilter, IonoFreeSmoothingAveragesTheNoiseWithoutDivergence) {
  const Arc a;
  HatchFilter h;
  double worst_raw = 0.0, last_err = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double pif = iono::ionoFree(a.p1(k), a.p2(k));
    const double lif = iono::ionoFree(a.l1(k), a.l2(k));
    const double s = h.update(pif, lif, 360);
    worst_raw = std::max(worst_raw, std::abs(pif - a.rho(k)));
    last_err = s - a.rho(k);
  }
  EXPECT_GT(worst_raw, 2.0);              // the iono-free code noise is ~3-4x the P noise
  EXPECT_LT(std::abs(last_err), 0.05);    // 300 epochs later the smoothed code sits on the range
  EXPECT_EQ(h.count(), 300);
}

TEST(HatchFilter, SingleFrequencySmoothingDivergesByTwiceTheIonosphereChange) {
  const Arc a;
  HatchFilter h;
  double s = 0.0;
  for (int k = 0; k < 200; ++k) s = h.update(a.p1(k), a.l1(k), 200);
  // The phase follows the range with -dI, the code with +dI: the smoothed
  // code lags the ionosphere change by about 2 dI over the window.
  const double err = s - (a.rho(199) + a.iono(199));
  EXPECT_LT(err, -0.5);   // lags behind the ionosphere: 2 x 0.01 m/epoch x ~100 epochs = -2 m
  EXPECT_GT(err, -3.0);
  // With the divergence-free phase there is no such lag.
  HatchFilter df;
  for (int k = 0; k < 200; ++k) s = df.update(a.p1(k), iono::divergenceFreeL1(a.l1(k), a.l2(k)), 200);
  EXPECT_LT(std::abs(s - (a.rho(199) + a.iono(199))), 0.05);
  df.reset();
  EXPECT_FALSE(df.active());
}

}  // namespace
}  // namespace ogns
