#include "core/gnss/ionosphere.h"

#include <cmath>

namespace ogns {

double klobucharDelayL1(const KlobucharCoefficients& k, double lat_rad, double lon_rad, double azimuth_rad,
                        double elevation_rad, double gps_tow_s) {
  // The ICD works in semicircles; its trigonometric functions take radians
  // (20.3.3.5.2.5: "cos(pi x)"), with the ICD's value of pi.
  constexpr double pi = gps::kPi;
  const double e_sc = elevation_rad / pi;
  const double phi_u = lat_rad / pi;
  const double lam_u = lon_rad / pi;
  // Earth-centred angle between the user and the ionospheric pierce point [sc].
  const double psi = 0.0137 / (e_sc + 0.11) - 0.022;
  // Geodetic latitude of the pierce point [sc], limited to +/- 0.416.
  double phi_i = phi_u + psi * std::cos(azimuth_rad);
  if (phi_i > 0.416) phi_i = 0.416;
  if (phi_i < -0.416) phi_i = -0.416;
  // Geodetic longitude of the pierce point [sc].
  const double lam_i = lam_u + psi * std::sin(azimuth_rad) / std::cos(phi_i * pi);
  // Geomagnetic latitude of the pierce point [sc].
  const double phi_m = phi_i + 0.064 * std::cos((lam_i - 1.617) * pi);
  // Local time at the pierce point [s], in [0, 86400).
  double t = 4.32e4 * lam_i + gps_tow_s;
  t = std::fmod(t, 86400.0);
  if (t < 0.0) t += 86400.0;
  // Obliquity factor.
  const double f = 1.0 + 16.0 * std::pow(0.53 - e_sc, 3);
  // Period and amplitude of the cosine [s].
  double per = k.beta[0] + phi_m * (k.beta[1] + phi_m * (k.beta[2] + phi_m * k.beta[3]));
  if (per < 72000.0) per = 72000.0;
  double amp = k.alpha[0] + phi_m * (k.alpha[1] + phi_m * (k.alpha[2] + phi_m * k.alpha[3]));
  if (amp < 0.0) amp = 0.0;
  const double x = 2.0 * pi * (t - 50400.0) / per;  // phase [rad]
  if (std::abs(x) >= 1.57) return f * 5.0e-9;
  const double x2 = x * x;
  return f * (5.0e-9 + amp * (1.0 - x2 / 2.0 + x2 * x2 / 24.0));
}

}  // namespace ogns
