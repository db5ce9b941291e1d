#include "core/gnss/troposphere.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ogns {
namespace {

// Reference: Saastamoinen's zenith hydrostatic delay for standard sea-level
// pressure 1013.25 hPa at 45 deg latitude is 0.0022768 * 1013.25 = 2.3070 m
// (Davis et al. 1985, Radio Science 20(6), eq. A11; the "2.3 m" of every
// textbook, e.g. Hofmann-Wellenhof et al., GNSS 2008, section 5.3.3).
// Tolerance 0.1 mm.
TEST(SaastamoinenRef, ZenithHydrostaticDelayAtSeaLevel) {
  const TroposphereDelay d = saastamoinenDelay(45.0 * M_PI / 180.0, 0.0, M_PI / 2.0);
  EXPECT_NEAR(d.zhd_m, 2.3070, 1e-4);
  // Wet delay of the standard atmosphere (15 degC, 70 % humidity, e = 12.0 hPa): 0.12 m.
  EXPECT_GT(d.zwd_m, 0.10);
  EXPECT_LT(d.zwd_m, 0.14);
  EXPECT_NEAR(d.mapping, 1.0, 1e-3);
  EXPECT_NEAR(d.slant_m, (d.zhd_m + d.zwd_m) * d.mapping, 1e-12);
}

TEST(Saastamoinen, HeightLatitudeAndMapping) {
  const double lat = 30.0 * M_PI / 180.0;
  const TroposphereDelay sea = saastamoinenDelay(lat, 0.0, M_PI / 2.0);
  const TroposphereDelay km2 = saastamoinenDelay(lat, 2000.0, M_PI / 2.0);
  // Pressure, hence ZHD, falls by ~21 % in the first 2 km.
  EXPECT_GT(km2.zhd_m / sea.zhd_m, 0.76);
  EXPECT_LT(km2.zhd_m / sea.zhd_m, 0.82);
  EXPECT_LT(km2.zwd_m, sea.zwd_m);
  // RTCA DO-229 mapping at 5 deg: 1.001 / sqrt(0.002001 + sin^2 5deg) = 10.22.
  EXPECT_NEAR(troposphereMapping(5.0 * M_PI / 180.0), 10.22, 0.01);
  EXPECT_LT(troposphereMapping(5.0 * M_PI / 180.0), 1.0 / std::sin(5.0 * M_PI / 180.0));
  // No model for receivers far above the troposphere.
  EXPECT_EQ(saastamoinenDelay(lat, 470e3, 0.5).slant_m, 0.0);
}

}  // namespace
}  // namespace ogns
