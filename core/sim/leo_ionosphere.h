#pragma once
// The ionospheric delay seen by a receiver in low Earth orbit: only the
// electrons above the receiver count, and the slant factor is that of a
// shell above it.
//
// Model (state it, it is a model, not a measurement):
//  * Full-column vertical delay at the pierce point from the GPS broadcast
//    (Klobuchar) model, IS-GPS-200N 20.3.3.5.2.5, evaluated for the zenith
//    direction of a virtual ground user at the pierce point (divided by
//    the obliquity factor F(90 deg) = 1 + 16 (0.53 - 0.5)^3, so it is the
//    vertical delay itself).
//  * Fraction of the vertical content above the receiver height h for an
//    alpha-Chapman layer N(z) = N_m exp((1 - z - e^-z) / 2), z = (h - hmF2)/H
//    (Chapman 1931; Davies, Ionospheric Radio, 1990, ch. 3). Its integral
//    from z0 to infinity is 2 sqrt(e) sqrt(pi/2) erf(e^(-z0/2) / sqrt 2),
//    so the fraction above z0 is F(z0) = erf(exp(-z0 / 2) / sqrt 2).
//    With hmF2 = 350 km and H = 100 km (a topside scale height large enough
//    to stand in for the plasmasphere) 36 % of the content lies above
//    500 km; the real share varies widely with solar activity and local
//    time, so treat it as a plausible scenario, not a prediction.
//  * Thin shell at the height above the receiver below which half of the
//    content above it lies (the median height; ~640 km for a 500 km
//    receiver): pierce point where the line of sight crosses that shell,
//    mapping function M(E) = 1 / sqrt(1 - (r_rx cos E / r_shell)^2)
//    (the single-layer mapping of a shell of radius r_shell seen from
//    radius r_rx, as Montenbruck & Gill, "Ionospheric correction for GPS
//    tracking of LEO satellites", J. Navigation 55, 2002, use for LEOs).
// Delay on L1 [m]: I1 = c T_vert(ipp) F(h_rx) M(E); L2: gamma I1.
// Elevations below the antenna horizon map through the same shell (the ray
// first descends, then rises through the shell farther away): M(E) is used
// with |E| and the pierce point on the ray's exit through the shell.

#include <Eigen/Core>

#include "core/frames/geodetic.h"
#include "core/gnss/nav_header.h"
#include "core/sim/receiver_model.h"
#include "core/time/instant.h"

namespace ogns::sim {

// erf(exp(-z/2)/sqrt 2) for z = (h - hmf2)/H: fraction of an alpha-Chapman
// layer's vertical content above height h.
double chapmanFractionAbove(double h_m, double hmf2_m, double scale_height_m);
// Height [m] above h below which half of the content above h lies.
double chapmanMedianHeightAbove(double h_m, double hmf2_m, double scale_height_m);

// The broadcast (Klobuchar) full-column vertical L1 delay [s] at a point
// (geodetic latitude/longitude [rad]) and GPS time of week [s]
// (IS-GPS-200N 20.3.3.5.2.5 for E = 90 deg, without the obliquity factor).
double klobucharVerticalDelayL1(const KlobucharCoefficients& k, double lat_rad, double lon_rad, double gps_tow_s);

struct LeoIonoDelay {
  double delay_l1_m = 0.0;         // slant L1 group delay [m]
  double vertical_full_l1_m = 0.0; // full-column vertical delay at the pierce point [m]
  double fraction_above = 0.0;     // of the vertical content above the receiver
  double mapping = 0.0;            // slant factor of the shell
  double shell_height_m = 0.0;     // above the WGS-84 equatorial radius [m]
  Geodetic pierce_point{};
};

// The part that depends on the receiver height only (once per epoch).
struct LeoIonoShell {
  double fraction_above = 0.0;  // chapmanFractionAbove(h_rx)
  double shell_height_m = 0.0;  // chapmanMedianHeightAbove(h_rx), above the WGS-84 equatorial radius
};
LeoIonoShell leoIonoShell(const IonosphereModel& model, const Eigen::Vector3d& r_rx_itrf_m);

// Slant L1 delay for a receiver at r_rx (ITRF [m]) towards the unit line of
// sight `los` (ITRF), elevation E above the local horizon [rad], at GPS time t.
LeoIonoDelay leoIonosphereDelay(const IonosphereModel& model, const LeoIonoShell& shell,
                                const Eigen::Vector3d& r_rx_itrf_m, const Eigen::Vector3d& los_unit,
                                double elevation_rad, const Instant& t);
inline LeoIonoDelay leoIonosphereDelay(const IonosphereModel& model, const Eigen::Vector3d& r_rx_itrf_m,
                                       const Eigen::Vector3d& los_unit, double elevation_rad, const Instant& t) {
  return leoIonosphereDelay(model, leoIonoShell(model, r_rx_itrf_m), r_rx_itrf_m, los_unit, elevation_rad, t);
}

}  // namespace ogns::sim
