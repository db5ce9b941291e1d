// The LEO ionosphere model (core/sim/leo_ionosphere.h) against the figures
// its header states: the alpha-Chapman fraction above a height (closed form
// erf(exp(-z/2)/sqrt 2)), its median height, the Klobuchar night floor and
// day maximum, and the slant delay = vertical x fraction x shell mapping.

#include "core/sim/leo_ionosphere.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "core/frames/geodetic.h"
#include "core/gnss/gps_constants.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(LeoIonosphere, ChapmanFractionAboveHeights) {
  // At the peak: erf(1/sqrt 2) = 0.6827 (the layer is skewed upwards).
  EXPECT_NEAR(chapmanFractionAbove(350e3, 350e3, 100e3), 0.682689, 1e-6);
  // 500 km with hmF2 350 km, H 100 km: erf(exp(-0.75)/sqrt 2) = 0.3597 (header: 36 %).
  EXPECT_NEAR(chapmanFractionAbove(500e3, 350e3, 100e3), std::erf(std::exp(-0.75) / std::numbers::sqrt2), 1e-12);
  EXPECT_NEAR(chapmanFractionAbove(500e3, 350e3, 100e3), 0.36, 0.005);
  // Far below the layer: everything; far above: nothing.
  EXPECT_NEAR(chapmanFractionAbove(-500e3, 350e3, 100e3), 1.0, 1e-9);
  EXPECT_LT(chapmanFractionAbove(5000e3, 350e3, 100e3), 1e-9);
  // Decreasing with height.
  double prev = 2.0;
  for (double h = 0.0; h <= 2000e3; h += 50e3) {
    const double f = chapmanFractionAbove(h, 350e3, 100e3);
    EXPECT_LT(f, prev);
    prev = f;
  }
}

TEST(LeoIonosphere, MedianHeightHalvesTheContentAbove) {
  const double h = chapmanMedianHeightAbove(500e3, 350e3, 100e3);
  EXPECT_NEAR(chapmanFractionAbove(h, 350e3, 100e3), 0.5 * chapmanFractionAbove(500e3, 350e3, 100e3), 1e-9);
  EXPECT_NEAR(h, 640e3, 20e3);  // header: ~640 km for a 500 km receiver
}

TEST(LeoIonosphere, KlobucharNightFloorAndAfternoonMaximum) {
  const IonosphereModel m;
  // Local time = 4.32e4 lambda_i + tow [s]: at lon 0 and tow 14 h the maximum
  // 5 ns + amplitude; at 02:00 local the 5 ns floor.
  const double day = klobucharVerticalDelayL1(m.klobuchar, 0.0, 0.0, 50400.0);
  const double night = klobucharVerticalDelayL1(m.klobuchar, 0.0, 0.0, 7200.0);
  EXPECT_DOUBLE_EQ(night, 5e-9);
  EXPECT_GT(day, night);
  // At the equator (geomagnetic latitude 0.064 cos(-1.617 pi) sc) the
  // amplitude is the alpha polynomial there.
  const double phi_m = 0.064 * std::cos(-1.617 * gps::kPi);
  const auto& a = m.klobuchar.alpha;
  EXPECT_NEAR(day, 5e-9 + a[0] + phi_m * (a[1] + phi_m * (a[2] + phi_m * a[3])), 1e-15);
}

TEST(LeoIonosphere, SlantDelayIsVerticalTimesFractionTimesMapping) {
  const IonosphereModel m;
  const Eigen::Vector3d r_rx = geodeticToItrf({10.0 * kDeg, 20.0 * kDeg, 500e3});
  const Eigen::Vector3d up = r_rx.normalized();
  const Instant t = Instant::fromCalendar({2025, 3, 20, 12, 0, 0.0}, TimeScale::kGps);
  // Zenith: mapping 1, pierce point straight above.
  const LeoIonoDelay z = leoIonosphereDelay(m, r_rx, up, std::numbers::pi / 2, t);
  EXPECT_NEAR(z.mapping, 1.0, 1e-12);
  EXPECT_NEAR(z.delay_l1_m, z.vertical_full_l1_m * z.fraction_above, 1e-12);
  EXPECT_NEAR(z.pierce_point.lon_rad, 20.0 * kDeg, 1e-3);
  // 10 deg: M(E) = 1 / sqrt(1 - (r_rx cos E / r_shell)^2) > 1.
  const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(up).normalized();
  const double e = 10.0 * kDeg;
  const Eigen::Vector3d los = (std::cos(e) * east + std::sin(e) * up).normalized();
  const LeoIonoDelay s = leoIonosphereDelay(m, r_rx, los, e, t);
  const double rr = r_rx.norm(), rs = kWgs84A + s.shell_height_m;
  EXPECT_NEAR(s.mapping, 1.0 / std::sqrt(1.0 - std::pow(rr * std::cos(e) / rs, 2)), 1e-12);
  EXPECT_GT(s.mapping, 2.0);
  EXPECT_NEAR(s.delay_l1_m, s.vertical_full_l1_m * s.fraction_above * s.mapping, 1e-12);
  EXPECT_GT(s.delay_l1_m, z.delay_l1_m);
}

}  // namespace
}  // namespace ogns::sim
