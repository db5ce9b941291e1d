#include "core/gnss/ionosphere.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/gnss/gps_constants.h"

namespace ogns {
namespace {

// Reference: the Klobuchar example of the GPS Toolbox programs of O. Ovstedal
// (GPS Solutions, "GPS Toolbox", https://www.ngs.noaa.gov/gps-toolbox/ovstedal.htm),
// also used as the test vector of the midgard (NMA) Klobuchar implementation:
// alpha = (0.382e-7, 0.149e-7, -0.179e-6, 0), beta = (0.143e6, 0, -0.328e6, 0.113e6),
// receiver 40 deg N, 260 deg E, azimuth 210 deg, elevation 20 deg, GPS time
// of week 593100 s: L1 delay 23.784 m. Tolerance 1 mm (the value's rounding).
TEST(KlobucharRef, OvstedalGpsToolboxExample) {
  KlobucharCoefficients k;
  k.alpha = {0.382e-7, 0.149e-7, -0.179e-6, 0.0};
  k.beta = {0.143e6, 0.0, -0.328e6, 0.113e6};
  const double d2r = M_PI / 180.0;
  const double delay_s = klobucharDelayL1(k, 40.0 * d2r, 260.0 * d2r, 210.0 * d2r, 20.0 * d2r, 593100.0);
  EXPECT_NEAR(delay_s * gps::kSpeedOfLight, 23.784, 1e-3);
}

TEST(Klobuchar, NightFloorAndObliquity) {
  KlobucharCoefficients k;
  k.alpha = {1e-8, 0, 0, 0};
  k.beta = {80000, 0, 0, 0};
  // Local time at the pierce point far from 14:00: only the 5 ns constant, scaled by F.
  const double e = 90.0 * M_PI / 180.0;
  const double night = klobucharDelayL1(k, 0.0, 0.0, 0.0, e, 0.0);  // 00:00 local
  const double f_zenith = 1.0 + 16.0 * std::pow(0.53 - 0.5, 3);
  EXPECT_NEAR(night, 5e-9 * f_zenith, 1e-15);
  // 14:00 local time at the pierce point: 5 ns + AMP.
  const double day = klobucharDelayL1(k, 0.0, 0.0, 0.0, e, 50400.0);
  EXPECT_NEAR(day, f_zenith * (5e-9 + 1e-8), 1e-15);
  // Low elevations are longer paths.
  EXPECT_GT(klobucharDelayL1(k, 0.0, 0.0, 0.0, 10.0 * M_PI / 180.0, 50400.0), 2.5 * day);
}

TEST(Combinations, RemoveOrFollowTheFirstOrderIonosphere) {
  const double rho = 22e6, i1 = 7.3, g = gps::kGammaL1L2;
  const double p1 = rho + i1, p2 = rho + g * i1;
  const double b1 = 1234.5, b2 = -987.25;
  const double l1 = rho - i1 + b1, l2 = rho - g * i1 + b2;
  EXPECT_NEAR(iono::ionoFree(p1, p2), rho, 1e-6);
  EXPECT_NEAR(iono::ionoFree(l1, l2), rho + iono::ionoFree(b1, b2), 1e-6);
  EXPECT_NEAR(iono::geometryFree(l1, l2), (g - 1.0) * i1 + b1 - b2, 1e-6);
  // The divergence-free phases carry +I like the codes (plus a constant).
  const double df1 = iono::divergenceFreeL1(l1, l2) - iono::divergenceFreeL1(b1, b2);
  const double df2 = iono::divergenceFreeL2(l1, l2) - iono::divergenceFreeL2(b1, b2);
  EXPECT_NEAR(df1, rho + i1, 1e-6);
  EXPECT_NEAR(df2, rho + g * i1, 1e-6);
  // Melbourne-Wubbena: independent of geometry and ionosphere.
  const double mw = iono::melbourneWubbena(l1, l2, p1, p2);
  const double mw2 = iono::melbourneWubbena(l1 + 500 - 3, l2 + 500 - 3 * g, p1 + 500 + 3, p2 + 500 + 3 * g);
  EXPECT_NEAR(mw, mw2, 1e-6);
  EXPECT_NEAR(iono::kWideLaneWavelength, 0.8619, 1e-4);
  EXPECT_NEAR(iono::kIfC1 + iono::kIfC2, 1.0, 1e-15);
}

}  // namespace
}  // namespace ogns
