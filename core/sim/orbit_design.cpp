#include "core/sim/orbit_design.h"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/frames/geodetic.h"
#include "core/orbit/orbit_constants.h"

namespace ogns::sim {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
double wrap2Pi(double x) {
  x = std::fmod(x, kTwoPi);
  return x < 0.0 ? x + kTwoPi : x;
}
}  // namespace

StateEci keplerToState(const KeplerElements& k, double mu) {
  if (!(k.a_m > 0.0) || !(k.e >= 0.0 && k.e < 1.0)) {
    throw Error(ErrorCode::kInvalidArgument, "orbital elements: need a > 0 and 0 <= e < 1",
                {.field = "elements", .expected = "a > 0 m, 0 <= e < 1",
                 .got = "a = " + std::to_string(k.a_m) + " m, e = " + std::to_string(k.e)});
  }
  // Kepler's equation by Newton (|dE| < 1e-14).
  double ea = k.e < 0.8 ? k.mean_anomaly_rad : std::numbers::pi;
  for (int it = 0; it < 50; ++it) {
    const double d = (ea - k.e * std::sin(ea) - k.mean_anomaly_rad) / (1.0 - k.e * std::cos(ea));
    ea -= d;
    if (std::abs(d) < 1e-14) break;
  }
  const double ce = std::cos(ea), se = std::sin(ea);
  const double sq = std::sqrt(1.0 - k.e * k.e);
  const double r = k.a_m * (1.0 - k.e * ce);
  // Perifocal position and velocity.
  const Eigen::Vector3d p(k.a_m * (ce - k.e), k.a_m * sq * se, 0.0);
  const double f = std::sqrt(mu * k.a_m) / r;
  const Eigen::Vector3d v(-f * se, f * sq * ce, 0.0);
  const double cO = std::cos(k.raan_rad), sO = std::sin(k.raan_rad);
  const double cw = std::cos(k.argp_rad), sw = std::sin(k.argp_rad);
  const double ci = std::cos(k.i_rad), si = std::sin(k.i_rad);
  Eigen::Matrix3d m;
  m << cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si,  //
      sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si,  //
      sw * si, cw * si, ci;
  StateEci s;
  s.r_m = m * p;
  s.v_mps = m * v;
  return s;
}

KeplerElements stateToKepler(const StateEci& s, double mu) {
  const Eigen::Vector3d& r = s.r_m;
  const Eigen::Vector3d& v = s.v_mps;
  const Eigen::Vector3d h = r.cross(v);
  const Eigen::Vector3d nvec(-h.y(), h.x(), 0.0);
  const double rn = r.norm();
  const Eigen::Vector3d evec = v.cross(h) / mu - r / rn;
  KeplerElements k;
  k.e = evec.norm();
  const double energy = 0.5 * v.squaredNorm() - mu / rn;
  k.a_m = -mu / (2.0 * energy);
  k.i_rad = std::acos(std::clamp(h.z() / h.norm(), -1.0, 1.0));
  const double nn = nvec.norm();
  k.raan_rad = nn > 0.0 ? wrap2Pi(std::atan2(nvec.y(), nvec.x())) : 0.0;
  // Argument of perigee and true anomaly; for near-circular orbits the
  // argument of latitude is well defined even when they are not.
  double argp = 0.0, nu = 0.0;
  const Eigen::Vector3d nhat = nn > 0.0 ? Eigen::Vector3d(nvec / nn) : Eigen::Vector3d(1.0, 0.0, 0.0);
  const Eigen::Vector3d w = h.normalized().cross(nhat);
  const double u = std::atan2(r.dot(w), r.dot(nhat));
  if (k.e > 1e-12) {
    argp = std::atan2(evec.dot(w), evec.dot(nhat));
    nu = u - argp;
  } else {
    nu = u;
  }
  k.argp_rad = wrap2Pi(argp);
  const double ea = 2.0 * std::atan2(std::sqrt(1.0 - k.e) * std::sin(nu / 2.0), std::sqrt(1.0 + k.e) * std::cos(nu / 2.0));
  k.mean_anomaly_rad = wrap2Pi(ea - k.e * std::sin(ea));
  return k;
}

double sunSynchronousInclination(double a_m, double e) {
  const double mu = orbit::kGmEgm96, re = orbit::kREgm96, j2 = orbit::kJ2Egm96;
  const double p = 1.0 - e * e;
  const double c = -(2.0 / 3.0) * kSunMeanMotionRadps * std::pow(a_m, 3.5) * p * p / (j2 * re * re * std::sqrt(mu));
  if (!(c >= -1.0 && c <= 1.0)) {
    throw Error(ErrorCode::kInvalidArgument, "no Sun-synchronous inclination for this semi-major axis",
                {.field = "altitude", .expected = "a below ~12,350 km", .got = std::to_string(a_m / 1e3) + " km"});
  }
  return std::acos(c);
}

double frozenEccentricity(double a_m, double i_rad) {
  return -(orbit::kJ3Egm96 / (2.0 * orbit::kJ2Egm96)) * (orbit::kREgm96 / a_m) * std::sin(i_rad);
}

double meanSunRightAscensionCio(const Instant& t) {
  const JulianDate tt = t.julianDate(TimeScale::kTt);
  const double d = (tt.jd1 - 2451545.0) + tt.jd2;
  const double l_deg = 280.460 + 0.9856474 * d;
  const double eo = eraEo06a(tt.jd1, tt.jd2);
  return wrap2Pi(l_deg * std::numbers::pi / 180.0 + eo);
}

KeplerElements sunSynchronousElements(const SunSynchronousOrbit& d, const Instant& epoch) {
  if (!(d.altitude_m > 100e3)) {
    throw Error(ErrorCode::kInvalidArgument, "orbit altitude must be above 100 km",
                {.field = "altitude", .expected = "> 100 km", .got = std::to_string(d.altitude_m / 1e3) + " km"});
  }
  if (!(d.ltan_h >= 0.0 && d.ltan_h < 24.0)) {
    throw Error(ErrorCode::kInvalidArgument, "local time of the ascending node must be in [0, 24) h",
                {.field = "ltan", .expected = "0..24 h", .got = std::to_string(d.ltan_h)});
  }
  KeplerElements k;
  k.a_m = kWgs84A + d.altitude_m;
  // The inclination depends on e only through (1 - e^2)^2 (1e-6 here): take
  // it for e = 0, then the frozen eccentricity for that inclination.
  k.i_rad = sunSynchronousInclination(k.a_m, 0.0);
  if (d.frozen) {
    k.e = frozenEccentricity(k.a_m, k.i_rad);
    k.i_rad = sunSynchronousInclination(k.a_m, k.e);
    k.argp_rad = std::numbers::pi / 2.0;
  }
  k.raan_rad = wrap2Pi(meanSunRightAscensionCio(epoch) + (d.ltan_h - 12.0) * 15.0 * std::numbers::pi / 180.0);
  // Mean anomaly for the requested argument of latitude (e small: M ~ nu).
  const double nu = d.arg_latitude_rad - k.argp_rad;
  const double ea = 2.0 * std::atan2(std::sqrt(1.0 - k.e) * std::sin(nu / 2.0), std::sqrt(1.0 + k.e) * std::cos(nu / 2.0));
  k.mean_anomaly_rad = wrap2Pi(ea - k.e * std::sin(ea));
  return k;
}

SpacecraftModel cubeSat2U() {
  SpacecraftModel s;
  s.name = "2U CubeSat";
  s.mass_kg = 2.66;
  const double surface = 2.0 * 0.100 * 0.100 + 4.0 * 0.100 * 0.227;  // [m^2]
  s.drag_area_m2 = surface / 4.0;
  s.drag_cd = 2.2;
  s.srp_area_m2 = surface / 4.0;
  s.srp_cr = 1.5;
  s.source =
      "CubeSat Design Specification rev. 13 (2U: 100 x 100 x 227 mm, 2.66 kg); mean cross-section = surface/4 "
      "(Cauchy); C_D = 2.2 (Vallado 2013 ch. 8); C_R = 1.5";
  return s;
}

}  // namespace ogns::sim
