#pragma once
// Tropospheric delay for ground receivers: Saastamoinen zenith delays with a
// standard atmosphere, mapped to the elevation of the satellite.
//
// Zenith delays (Saastamoinen 1972, "Atmospheric correction for the
// troposphere and stratosphere in radio ranging of satellites", Geophysical
// Monograph 15; with the gravity correction of Davis et al. 1985, Radio
// Science 20(6)):
//   ZHD = 0.0022768 P / (1 - 0.00266 cos 2 phi - 0.00028 H)       [m], P [hPa], H [km]
//   ZWD = 0.002277 (1255 / T + 0.05) e                              [m], T [K], e [hPa]
// Meteorology from a standard atmosphere at the receiver height h [m]
// (Berg 1948, as used by RTKLIB's tropmodel and GNSSTk):
//   P = 1013.25 (1 - 2.2557e-5 h)^5.2568,  T = 288.15 - 6.5e-3 h (+0.01 as RTKLIB: 15 degC + 273.16),
//   e = 6.108 RH exp((17.15 T - 4684) / (T - 38.45))   (RH = 0.7 unless given).
// Mapping: RTCA DO-229 (SBAS MOPS) Appendix A.4.2.4,
//   m(E) = 1.001 / sqrt(0.002001 + sin^2 E),
// valid down to the horizon (the plain 1/sin E of Saastamoinen's short form
// is 13 % too large at 5 deg). The height is ellipsoidal (no geoid: an
// undulation of 30 m changes ZHD by ~8 mm). Receivers above 10 km get 0:
// the model is for the ground, and SPS never applies it to space receivers.

namespace ogns {

struct TroposphereDelay {
  double zhd_m = 0.0;      // zenith hydrostatic delay [m]
  double zwd_m = 0.0;      // zenith wet delay [m]
  double mapping = 0.0;    // m(E) [-]
  double slant_m = 0.0;    // (ZHD + ZWD) m(E) [m]
};

TroposphereDelay saastamoinenDelay(double lat_rad, double height_m, double elevation_rad,
                                   double relative_humidity = 0.7);

// RTCA DO-229 mapping function m(E).
double troposphereMapping(double elevation_rad);

}  // namespace ogns
