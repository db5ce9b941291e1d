#pragma once
// GRACE Level-1B products in the binary format the GRACE archive
// distributes (issue 19 item 5): the classic ASCII header (80-column
// "LABEL<30 columns>: value" lines, "FILE FORMAT 0=BINARY 1=ASCII : 0",
// ending with the "END OF HEADER" line) followed by fixed big-endian binary
// records (GRACE Level-1B Data Product User Handbook, JPL D-22027, Sec. 1.5
// "Byte Order": big-endian, IEEE doubles; record layouts as for ASCII,
// ../shared/docs/grace-l1b-formats.md sections 1-2).
//
// GNV1B record, 103 bytes:
//   gps_time  int32   [s since 2000-01-01 12:00:00 GPS]
//   GRACE_id  char    A/B (C/D GRACE-FO)
//   coord_ref char    E (Earth-fixed) / I (inertial)
//   xpos ypos zpos              3 x float64 [m]
//   xpos_err ypos_err zpos_err  3 x float64 [m]
//   xvel yvel zvel              3 x float64 [m/s]
//   xvel_err yvel_err zvel_err  3 x float64 [m/s]
//   qualflg   uint8
// Checked on the real RL02 files of 2005-12-10 (../shared/data/grace-2005-344):
// 25 header records + END OF HEADER (26 x 81 bytes), 17,305 records of 103
// bytes = the FILESIZE of the header exactly.
//
// GPS1B in the binary format is not read: no real binary GPS1B file was
// available to check its variable-length records against (Error
// kNotImplemented says so).

#include <string>
#include <string_view>

#include "ingest/grace_l1b_reader.h"

namespace ogns::ingest {

inline constexpr std::size_t kGnv1bBinaryRecordBytes = 103;

// A whole (binary or ASCII) GNV1B file held in memory (plain or gzip
// content): the format comes from the header. Records as readGnv1b gives
// them; for binary records Gnv1bRecord::line is the 1-based record number.
// Throws Error(kParse) naming the file, the record (as line) and the field
// for a malformed header or record, a body that is not a whole number of
// records, a time tag out of order, an unknown satellite or frame letter,
// or a non-finite position or velocity; Error(kNotImplemented) for a binary
// GPS1B (or any binary product other than GNV1B).
Gnv1bFile readGnv1bBytes(const std::string& name, std::string_view bytes);

// Reads the file (plain or .gz) into memory and decodes it with readGnv1bBytes.
Gnv1bFile readGnv1bBinaryFile(const std::string& path);

}  // namespace ogns::ingest
