#pragma once
// The published 24-slot GPS reference constellation as LNAV broadcast
// ephemeris records, for simulations without a real navigation file.
//
// Slots: GPS SPS Performance Standard, 4th ed. (2008), Table 3.1-1
// "Baseline 24-Slot Constellation Slot Assignments as of the Defined Epoch"
// (the same values as Table 3-1 of the 3rd ed., 2001; the 5th ed., 2020,
// keeps the baseline): six planes A-F with right ascensions of the
// ascending node (RAAN) 272.847 deg + k 60 deg, four slots per plane given
// by their argument of latitude, at the defined epoch 1993-07-01 00:00 UTC
// with Greenwich hour angle 18h 36m 14.4s, referenced to FK5/J2000.
// Nominal orbit: semi-major axis 26,559.7 km, eccentricity 0 (tolerance
// 0..0.02), inclination 55 deg.
// PRN k (1..24) is given to the k-th slot in table order A1 A2 A3 A4 B1 ...
// F4 (the real PRN-to-slot map changes with every launch).
//
// Motion: circular Keplerian orbits with the IS-GPS-200 value of mu, and
// the J2 nodal regression (first-order secular J2 rate, Vallado 2013 ch. 9; EGM96 J2 and R)
//   dOmega/dt = -3/2 n J2 (R/a)^2 cos i   (= -7.8e-9 rad/s = -0.039 deg/day),
// the same for every plane, so the relative geometry of the table is kept
// at any date:
//   u(t)        = u_slot + n (t - t_ref)                 argument of latitude
//   RAAN(t)     = RAAN_plane + dOmega/dt (t - t_ref)
//   lambda(t)   = RAAN(t) - (GHA_ref + omega_e (t - t_ref))   node longitude (ECEF)
// with omega_e the IS-GPS-200 Earth rotation rate.
//
// Records (IS-GPS-200N 20.3.3.4, Table 20-III/IV): sqrt(A), e = 0, omega = 0,
// M0 = u(toe), i0 = 55 deg, every perturbation term (Delta n, IDOT, Cuc ...
// Cis) zero, OMEGA DOT = dOmega/dt and the LNAV node convention
//   OMEGA0 = lambda(toe) + omega_e toe_sow
// (the longitude of the node at the start of the GPS week plus what the
// Earth turns until toe, so that Table 20-IV's
//   Omega_k = OMEGA0 + (OMEGA DOT - omega_e) t_k - omega_e toe
// is lambda(toe + t_k) exactly). Evaluated by the ICD's equations each
// record gives the nominal orbit exactly (to the rounding of its fields),
// and consecutive records agree to < 0.1 mm.
// Clock: per satellite a seeded af0 in +/- af0_max, af1 in +/- af1_max,
// af2 = 0 and T_GD in +/- tgd_max (IS-GPS-200 ranges: |af0| < 1 ms,
// |af1| < 4.7e-10; broadcast values are typically |af0| ~ 0.1-0.5 ms,
// |af1| ~ 1e-12..1e-11, |T_GD| < 10 ns); one linear clock per satellite, so
// every record's af0 = clock(toc) is consistent with the next.
// Data sets every toe_interval_s (default 2 h, toe on the even hours, as the
// control segment cuts over; IS-GPS-200N 20.3.4.5), fit interval 4 h (fit
// flag 0), transmitted from toe - 2 h, URA 2.0 m, healthy, L2 P code on;
// IODC = (toe in units of the interval since the GPS epoch) mod 1024 and
// IODE = IODC mod 256 (IS-GPS-200N 20.3.4.4).
// Every floating-point field is rounded to 13 significant digits, what a
// RINEX navigation file holds (D19.12 written as %19.12E), so the file
// written from these records reads back bit-identical and the simulation
// and any reader of the file use the same numbers.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/gnss/gps_ephemeris.h"
#include "core/time/instant.h"

namespace ogns::sim {

struct GpsSlot {
  const char* name;      // "A1" .. "F4"
  double raan_deg;       // RAAN at the defined epoch [deg]
  double arg_lat_deg;    // argument of latitude at the defined epoch [deg]
};

// The 24 slots of Table 3.1-1 in table order (PRN = index + 1).
const std::array<GpsSlot, 24>& referenceSlots();

struct ReferenceOrbit {
  double a_m = 26559.7e3;             // semi-major axis [m]
  double inclination_rad = 0.0;       // 55 deg
  double mean_motion_radps = 0.0;     // sqrt(mu_GPS / a^3)
  double node_rate_radps = 0.0;       // J2 nodal regression
  Instant epoch;                      // 1993-07-01T00:00:00 UTC
  double gha_rad = 0.0;               // Greenwich hour angle at the epoch: 18h 36m 14.4s
};
const ReferenceOrbit& referenceOrbit();

// The nominal ECEF position of a slot at GPS time t (the orbit above, in
// the Earth-fixed axes of t) [m]: what the records evaluate to.
Eigen::Vector3d referenceSlotPosition(int slot_index, const Instant& t);

struct ReferenceConstellationOptions {
  double toe_interval_s = 7200.0;  // one data set per satellite every 2 h
  double fit_interval_h = 4.0;
  double ura_m = 2.0;
  double af0_max_s = 5.0e-4;
  double af1_max_sps = 5.0e-12;
  double tgd_max_s = 1.0e-8;
};

// Records of all 24 satellites with toe on the grid k * toe_interval_s (GPS
// time since the GPS epoch) from the last grid point at or before `start` to
// the first at or after `stop`, so every instant of [start, stop] (and a
// fit/2 margin around it) is covered. Sorted by PRN then toe. Throws
// Error(kInvalidArgument) for stop < start or a toe interval outside
// (0, fit interval].
std::vector<GpsEphemeris> referenceConstellationRecords(const Instant& start, const Instant& stop, std::uint64_t seed,
                                                        const ReferenceConstellationOptions& options = {});

// v rounded to `digits` significant decimal digits (round to nearest, via
// the shortest exact decimal text): the value a fixed-format text field
// holds. 13 for RINEX navigation D19.12 fields.
double roundToSignificantDigits(double v, int digits);

}  // namespace ogns::sim
