#include "core/gnss/troposphere.h"

#include <cmath>

namespace ogns {

double troposphereMapping(double elevation_rad) {
  const double s = std::sin(elevation_rad);
  return 1.001 / std::sqrt(0.002001 + s * s);
}

TroposphereDelay saastamoinenDelay(double lat_rad, double height_m, double elevation_rad, double relative_humidity) {
  TroposphereDelay d;
  if (height_m < -500.0 || height_m > 10000.0 || elevation_rad <= -0.1) return d;
  const double h = height_m < 0.0 ? 0.0 : height_m;
  const double p_hpa = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);
  const double t_k = 15.0 - 6.5e-3 * h + 273.16;
  const double e_hpa = 6.108 * relative_humidity * std::exp((17.15 * t_k - 4684.0) / (t_k - 38.45));
  d.zhd_m = 0.0022768 * p_hpa / (1.0 - 0.00266 * std::cos(2.0 * lat_rad) - 0.00028 * h / 1000.0);
  d.zwd_m = 0.002277 * (1255.0 / t_k + 0.05) * e_hpa;
  d.mapping = troposphereMapping(elevation_rad);
  d.slant_m = (d.zhd_m + d.zwd_m) * d.mapping;
  return d;
}

}  // namespace ogns
