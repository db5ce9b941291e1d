// DOPs against the closed form of a symmetric geometry: one satellite at
// the zenith and three at elevation E, 120 deg apart in azimuth. With rows
// [-e, 1], G^T G is block diagonal: east and north 1.5 cos^2 E each; the
// (up, clock) block [[1 + 3 s^2, -(1 + 3 s)], [-(1 + 3 s), 4]], s = sin E,
// with determinant 3 (1 - s)^2. Hence
//   HDOP^2 = 2 / (1.5 cos^2 E), VDOP^2 = 4 / (3 (1 - s)^2), TDOP^2 = (1 + 3 s^2) / (3 (1 - s)^2).
#include "core/gnss/dop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/frames/geodetic.h"

namespace ogns {
namespace {

std::vector<Eigen::Vector3d> symmetricLos(const Eigen::Matrix3d& enu, double el) {
  std::vector<Eigen::Vector3d> los;
  los.push_back(enu.transpose() * Eigen::Vector3d(0, 0, 1));
  for (int k = 0; k < 3; ++k) {
    const double az = k * 2.0 * M_PI / 3.0;
    const Eigen::Vector3d l(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    los.push_back(enu.transpose() * l);
  }
  return los;
}

TEST(Dop, SymmetricGeometryMatchesTheClosedForm) {
  const Eigen::Vector3d site = geodeticToItrf(Geodetic::fromDegrees(47.0, 8.0, 400.0));
  const Eigen::Matrix3d enu = enuRotation(site);
  for (double el_deg : {5.0, 20.0, 45.0}) {
    const double el = el_deg * M_PI / 180.0, s = std::sin(el), c = std::cos(el);
    const Dops d = computeDops(symmetricLos(enu, el), site);
    ASSERT_TRUE(d.valid);
    const double h = std::sqrt(2.0 / (1.5 * c * c));
    const double v = std::sqrt(4.0 / (3.0 * (1 - s) * (1 - s)));
    const double t = std::sqrt((1 + 3 * s * s) / (3.0 * (1 - s) * (1 - s)));
    EXPECT_NEAR(d.hdop, h, 1e-9);
    EXPECT_NEAR(d.vdop, v, 1e-9);
    EXPECT_NEAR(d.tdop, t, 1e-9);
    EXPECT_NEAR(d.pdop, std::hypot(h, v), 1e-9);
    EXPECT_NEAR(d.gdop, std::sqrt(h * h + v * v + t * t), 1e-9);
  }
}

TEST(Dop, EnuRowsAreEastNorthUp) {
  const Eigen::Matrix3d r = enuRotation(geodeticToItrf(Geodetic::fromDegrees(0.0, 0.0, 0.0)));
  EXPECT_NEAR((r.row(0) - Eigen::RowVector3d(0, 1, 0)).norm(), 0.0, 1e-12);  // east = +y at (0, 0)
  EXPECT_NEAR((r.row(1) - Eigen::RowVector3d(0, 0, 1)).norm(), 0.0, 1e-12);  // north = +z
  EXPECT_NEAR((r.row(2) - Eigen::RowVector3d(1, 0, 0)).norm(), 0.0, 1e-12);  // up = +x
}

TEST(Dop, DegenerateGeometriesAreInvalid) {
  const Eigen::Vector3d site = geodeticToItrf(Geodetic::fromDegrees(10.0, 20.0, 0.0));
  std::vector<Eigen::Vector3d> three(3, Eigen::Vector3d::UnitX());
  EXPECT_FALSE(computeDops(three, site).valid);
  // Four lines of sight on one cone around the zenith: position and clock inseparable.
  const Eigen::Matrix3d enu = enuRotation(site);
  std::vector<Eigen::Vector3d> cone;
  for (int k = 0; k < 4; ++k) {
    const double az = k * M_PI / 2.0, el = 0.5;
    cone.push_back(enu.transpose() * Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)));
  }
  EXPECT_FALSE(computeDops(cone, site).valid);
}

}  // namespace
}  // namespace ogns
