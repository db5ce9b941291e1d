#pragma once
// Mission orbit design for the simulator: Keplerian elements <-> state, the
// Sun-synchronous inclination from J2, the frozen eccentricity from J3/J2,
// and the default 2U Earth-observation CubeSat and its orbit.
//
// Elements are osculating Keplerian elements in the Eci frame (CIRS: true
// equator of date, CIO as x-axis; core/frames/state.h) with the EGM96 GM.

#include <string>

#include "core/frames/state.h"
#include "core/time/instant.h"

namespace ogns::sim {

struct KeplerElements {
  double a_m = 0.0;               // semi-major axis [m]
  double e = 0.0;                 // eccentricity [-], [0, 1)
  double i_rad = 0.0;             // inclination [rad]
  double raan_rad = 0.0;          // right ascension of the ascending node, from the CIO [rad]
  double argp_rad = 0.0;          // argument of perigee [rad]
  double mean_anomaly_rad = 0.0;  // [rad]
};

// Two-body conversion (Vallado 2013, Algorithms 9 and 10). Throws
// Error(kInvalidArgument) for a <= 0 or e outside [0, 1).
StateEci keplerToState(const KeplerElements& k, double mu_m3ps2);
KeplerElements stateToKepler(const StateEci& s, double mu_m3ps2);

// Inclination for which the J2 nodal regression equals the mean motion of
// the Sun, 360 deg per tropical year (secular J2 rate, Vallado 2013 ch. 9; Sun-synchronous design, ch. 11):
//   cos i = -(2/3) (dOmega/dt)_sun a^(7/2) (1 - e^2)^2 / (J2 R^2 sqrt(mu)),
// EGM96 J2, R, GM. For 500 km (a = 6878.1 km, e ~ 0.001): 97.40 deg.
// Throws Error(kInvalidArgument) when no inclination exists (a above
// ~12,350 km).
double sunSynchronousInclination(double a_m, double e);
// Sun's mean motion used above: 2 pi / 365.2421897 days [rad/s].
inline constexpr double kSunMeanMotionRadps = 1.990968656e-7;

// Frozen-orbit eccentricity with argument of perigee 90 deg: the J3 term
// balances J2's apsidal motion, e_f = -(J3 / (2 J2)) (R / a) sin i
// (first order; Vallado 2013 ch. 11, frozen orbits). ~0.0011 at 500 km SSO.
double frozenEccentricity(double a_m, double i_rad);

// Right ascension of the fictitious mean Sun, measured from the CIO (so it
// can be compared with a CIRS RAAN) [rad]: the Sun's mean longitude
// L = 280.460 deg + 0.9856474 deg d (d = days from J2000 TT; Astronomical
// Almanac low-precision formula) taken as a right ascension from the
// equinox, plus the equation of the origins (ERFA eraEo06a: RA from the CIO
// = RA from the equinox + EO).
double meanSunRightAscensionCio(const Instant& t);

// A Sun-synchronous orbit given by its height and its local time of the
// ascending node (mean solar time).
struct SunSynchronousOrbit {
  double altitude_m = 500e3;  // above the WGS-84 equatorial radius [m]
  double ltan_h = 10.5;       // local mean solar time at the ascending node [h]
  bool frozen = true;         // frozen eccentricity and argument of perigee 90 deg (else circular)
  double arg_latitude_rad = 0.0;  // where the satellite is at the epoch (0: at the ascending node)
};

// Osculating elements at `epoch` for the design: a = R_WGS84 + h,
// i = sunSynchronousInclination, RAAN = mean Sun RA + (LTAN - 12 h) 15 deg/h.
KeplerElements sunSynchronousElements(const SunSynchronousOrbit& d, const Instant& epoch);

// Mass and surfaces of a spacecraft, for drag and solar radiation pressure.
struct SpacecraftModel {
  std::string name;
  double mass_kg = 0.0;       // [kg]
  double drag_area_m2 = 0.0;  // mean cross-section facing the flow [m^2]
  double drag_cd = 2.2;       // drag coefficient [-]
  double srp_area_m2 = 0.0;   // mean cross-section facing the Sun [m^2]
  double srp_cr = 1.5;        // radiation pressure coefficient [-]
  std::string source;         // where the numbers come from

  double dragB() const { return drag_cd * drag_area_m2 / mass_kg; }           // B = C_D A / m [m^2/kg]
  double srpAreaOverMass() const { return srp_area_m2 / mass_kg; }            // [m^2/kg]
};

// A 2U CubeSat: 100 x 100 x 227 mm, 2.66 kg (CubeSat Design Specification
// rev. 13, Cal Poly 2014: 1.33 kg per unit, the figure the thesis quotes in
// Sec. 2.3.1), tumbling or not attitude-controlled for drag: mean
// cross-section = surface / 4 for a convex body (Cauchy's surface-area
// formula) = 0.1108 / 4 = 0.0277 m^2; C_D = 2.2 (the usual value for a
// compact LEO body, Vallado 2013 ch. 8); C_R = 1.5 (solar cells and
// anodised aluminium). B = 0.0229 m^2/kg, five times GRACE's.
SpacecraftModel cubeSat2U();

}  // namespace ogns::sim
