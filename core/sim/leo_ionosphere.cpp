#include "core/sim/leo_ionosphere.h"

#include <cmath>
#include <numbers>

#include "core/gnss/gps_constants.h"

namespace ogns::sim {

double chapmanFractionAbove(double h_m, double hmf2_m, double scale_height_m) {
  const double z0 = (h_m - hmf2_m) / scale_height_m;
  return std::erf(std::exp(-0.5 * z0) / std::numbers::sqrt2);
}

double chapmanMedianHeightAbove(double h_m, double hmf2_m, double scale_height_m) {
  // F(z) is decreasing in z: bisect F(z) = F(z0) / 2 on [z0, z0 + 40].
  const double target = 0.5 * chapmanFractionAbove(h_m, hmf2_m, scale_height_m);
  double lo = h_m, hi = h_m + 40.0 * scale_height_m;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (chapmanFractionAbove(mid, hmf2_m, scale_height_m) > target) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double klobucharVerticalDelayL1(const KlobucharCoefficients& k, double lat_rad, double lon_rad, double gps_tow_s) {
  // IS-GPS-200N 20.3.3.5.2.5 at zenith: the pierce point is the user
  // position (psi -> 0), the obliquity factor is left out. Semicircles with
  // the ICD's pi.
  constexpr double pi = gps::kPi;
  double phi_i = lat_rad / pi;
  if (phi_i > 0.416) phi_i = 0.416;
  if (phi_i < -0.416) phi_i = -0.416;
  const double lam_i = lon_rad / pi;
  const double phi_m = phi_i + 0.064 * std::cos((lam_i - 1.617) * pi);  // geomagnetic latitude [sc]
  double t = std::fmod(4.32e4 * lam_i + gps_tow_s, 86400.0);            // local time [s]
  if (t < 0.0) t += 86400.0;
  double per = k.beta[0] + phi_m * (k.beta[1] + phi_m * (k.beta[2] + phi_m * k.beta[3]));
  if (per < 72000.0) per = 72000.0;
  double amp = k.alpha[0] + phi_m * (k.alpha[1] + phi_m * (k.alpha[2] + phi_m * k.alpha[3]));
  if (amp < 0.0) amp = 0.0;
  const double x = 2.0 * pi * (t - 50400.0) / per;
  if (std::abs(x) >= 1.57) return 5.0e-9;
  const double x2 = x * x;
  return 5.0e-9 + amp * (1.0 - x2 / 2.0 + x2 * x2 / 24.0);
}

LeoIonoShell leoIonoShell(const IonosphereModel& m, const Eigen::Vector3d& r_rx) {
  const double h_rx = r_rx.norm() - kWgs84A;
  return {chapmanFractionAbove(h_rx, m.hmf2_m, m.scale_height_m), chapmanMedianHeightAbove(h_rx, m.hmf2_m, m.scale_height_m)};
}

LeoIonoDelay leoIonosphereDelay(const IonosphereModel& m, const LeoIonoShell& shell, const Eigen::Vector3d& r_rx,
                                const Eigen::Vector3d& los, double elevation_rad, const Instant& t) {
  LeoIonoDelay out;
  const double rr = r_rx.norm();
  out.fraction_above = shell.fraction_above;
  out.shell_height_m = shell.shell_height_m;
  const double rs = kWgs84A + out.shell_height_m;
  // Exit of the ray r_rx + s los through the shell (s > 0).
  const double b = r_rx.dot(los);
  const double s = -b + std::sqrt(b * b - (rr * rr - rs * rs));
  const Eigen::Vector3d ipp = r_rx + s * los;
  out.pierce_point = itrfToGeodetic(ipp);
  const double ce = std::cos(std::abs(elevation_rad)) * rr / rs;
  out.mapping = 1.0 / std::sqrt(1.0 - ce * ce);
  const double tow = t.gpsWeekTow().tow;
  out.vertical_full_l1_m =
      gps::kSpeedOfLight * klobucharVerticalDelayL1(m.klobuchar, out.pierce_point.lat_rad, out.pierce_point.lon_rad, tow);
  out.delay_l1_m = out.vertical_full_l1_m * out.fraction_above * out.mapping;
  return out;
}

}  // namespace ogns::sim
