#pragma once
// The ionosphere in single-point positioning: the GPS broadcast (Klobuchar)
// model for single-frequency ground receivers, and the dual-frequency linear
// combinations that remove or track the first-order ionospheric delay.
//
// First-order model (Misra & Enge 2nd ed. section 5.3; IS-GPS-200N
// 20.3.3.3.3.3): the group delay on frequency f is I_f = 40.3 TEC / f^2, so
// with gamma = (f1/f2)^2 = (77/60)^2
//   code   P1 = rho + I1,          P2 = rho + gamma I1
//   phase  L1 = rho - I1 + B1,     L2 = rho - gamma I1 + B2   (metres, B = ambiguity)
// and
//   iono-free      P_IF = (gamma P1 - P2) / (gamma - 1)      (noise x ~3 of P)
//                  L_IF = (gamma L1 - L2) / (gamma - 1)
//   geometry-free  L_GF = L1 - L2 = (gamma - 1) I1 + const   (cycle-slip and TEC monitor)
//   divergence-free phase for P1:  L1 + 2 (L1 - L2)/(gamma - 1) = rho + I1 + const,
//                  the carrier that follows P1 including its ionosphere, so a
//                  Hatch filter of P1 with it does not diverge (Hwang, McGraw &
//                  Bader, NAVIGATION 46(2), 1999); for P2: L2 + 2 gamma (L1 - L2)/(gamma - 1)
//   Melbourne-Wubbena  MW = (f1 L1 - f2 L2)/(f1 - f2) - (f1 P1 + f2 P2)/(f1 + f2)
//                  = lambda_w N_w + noise, lambda_w = c/(f1 - f2) = 0.862 m
//                  (Melbourne 1985; Wubbena 1985): constant over an arc without slips.
//
// Klobuchar: IS-GPS-200N 20.3.3.5.2.5 and Figure 20-4, the single-frequency
// user algorithm with the eight broadcast coefficients. Valid for receivers
// on or near the ground only: it models the whole vertical TEC, most of which
// lies below a LEO satellite (so SPS never applies it to space receivers).

#include <Eigen/Core>

#include "core/gnss/gps_constants.h"
#include "core/gnss/nav_header.h"

namespace ogns {

namespace iono {
inline constexpr double kGamma = gps::kGammaL1L2;                   // (f1/f2)^2
inline constexpr double kIfC1 = kGamma / (kGamma - 1.0);            // 2.5457: weight of L1 in the IF combination
inline constexpr double kIfC2 = -1.0 / (kGamma - 1.0);              // -1.5457: weight of L2
inline constexpr double kAlpha = 1.0 / (kGamma - 1.0);              // 1.5457
inline constexpr double kWideLaneWavelength = gps::kSpeedOfLight / (gps::kFreqL1 - gps::kFreqL2);  // 0.862 m

inline double ionoFree(double x1, double x2) { return kIfC1 * x1 + kIfC2 * x2; }
inline double geometryFree(double l1_m, double l2_m) { return l1_m - l2_m; }
// Phase combinations (metres) that carry +I on L1 resp. L2 like the codes.
inline double divergenceFreeL1(double l1_m, double l2_m) { return l1_m + 2.0 * kAlpha * (l1_m - l2_m); }
inline double divergenceFreeL2(double l1_m, double l2_m) { return l2_m + 2.0 * kGamma * kAlpha * (l1_m - l2_m); }
// Melbourne-Wubbena combination [m]; divide by kWideLaneWavelength for cycles.
inline double melbourneWubbena(double l1_m, double l2_m, double p1_m, double p2_m) {
  constexpr double f1 = gps::kFreqL1, f2 = gps::kFreqL2;
  return (f1 * l1_m - f2 * l2_m) / (f1 - f2) - (f1 * p1_m + f2 * p2_m) / (f1 + f2);
}
}  // namespace iono

// Klobuchar L1 group delay [s] (IS-GPS-200N 20.3.3.5.2.5). Inputs: receiver
// geodetic latitude and longitude [rad], satellite azimuth and elevation seen
// from the receiver [rad], GPS time of week [s]. Returns the delay for L1
// (multiply by gamma for L2). The result is >= 5 ns * obliquity (the night-time
// constant).
double klobucharDelayL1(const KlobucharCoefficients& k, double lat_rad, double lon_rad, double azimuth_rad,
                        double elevation_rad, double gps_tow_s);

}  // namespace ogns
