#pragma once
// RINEX 3.04 GPS navigation writer (RINEX 3.04, IGS/RTCM 2018: Table A3
// header, Table A6 GPS record), the inverse of ingest/rinex_nav.h for GPS
// LNAV records.
//
// Header records in the order of Table A3: RINEX VERSION / TYPE (3.04, N,
// G), PGM / RUN BY / DATE, COMMENT, IONOSPHERIC CORR (GPSA, GPSB: the
// Klobuchar alpha/beta, 4D12.4), TIME SYSTEM CORR (D17.10, D16.9, I7, I5),
// LEAP SECONDS (I6, current only unless future values are known), END OF
// HEADER. All lines 80 columns with the label in 61-80.
// Record: "Gnn yyyy mm dd hh mm ss" + af0 af1 af2, then BROADCAST ORBIT 1-7
// (4X, 4D19.12) in the fields of Table A6: IODE Crs Delta-n M0 / Cuc e Cus
// sqrt(A) / toe Cic OMEGA0 Cis / i0 Crc omega OMEGA-DOT / IDOT L2-codes
// week L2P-flag / accuracy health TGD IODC / transmission-time fit-interval.
// Numbers are written as %19.12E (13 significant digits); angles in
// radians, as RINEX stores them. The transmission time is given in seconds
// of the record's GPS week (may be negative, RINEX 3.04 Sec. 6.13); an
// unknown transmission time is written as 0.999999999999E+09.
// Errors: Error(kInvalidArgument) for a non-GPS record or a toc that is not
// a whole second (the record line has no fraction).

#include <ostream>
#include <span>
#include <string>

#include "core/gnss/gps_ephemeris.h"
#include "core/gnss/nav_header.h"

namespace ogns::ingest {

struct NavWriteInfo {
  std::string program = "ogns";   // PGM (A20)
  std::string run_by;             // RUN BY (A20)
  std::string date;               // "yyyymmdd hhmmss UTC" (A20): creation time, from the caller (core has no clock)
  std::vector<std::string> comments;
};

// Writes the header and every record (in the given order).
void writeRinexNav(std::ostream& out, const NavHeader& header, std::span<const GpsEphemeris> records,
                   const NavWriteInfo& info);

// One record as text (8 lines, each ending in '\n').
std::string formatRinexNavRecord(const GpsEphemeris& e);

}  // namespace ogns::ingest
