#pragma once
// RINEX 3.04 observation writer (RINEX 3.04, IGS/RTCM 2018: Sec. 5-6,
// Table A1 header, Table A2 data record), streaming: the header, then one
// call per epoch. The inverse of ingest/rinex_obs_reader.h for RINEX 3.
//
// Header records, in the order of Table A1 (required ones always written):
//   RINEX VERSION / TYPE   F9.2,11X,A1,19X,A1,19X (3.04, O, system)
//   PGM / RUN BY / DATE    3A20
//   COMMENT                A60 (wrapped)
//   MARKER NAME            A60
//   MARKER NUMBER          A20 (when given)
//   MARKER TYPE            A20 (e.g. SPACEBORNE; required except GEODETIC / NON_GEODETIC)
//   OBSERVER / AGENCY      A20,A40
//   REC # / TYPE / VERS    3A20
//   ANT # / TYPE           2A20
//   APPROX POSITION XYZ    3F14.4 (zeros when not given: a moving platform)
//   ANTENNA: DELTA H/E/N   3F14.4
//   SYS / # / OBS TYPES    A1,2X,I3,13(1X,A3), continuation lines 6X,13(1X,A3)
//   SIGNAL STRENGTH UNIT   A20 (DBHZ, when an S type is listed)
//   INTERVAL               F10.3 (when given)
//   TIME OF FIRST OBS      5I6,F13.7,5X,A3 (required)
//   TIME OF LAST OBS       same (when given)
//   SYS / PHASE SHIFT      A1,1X,A3,1X,F8.5 per phase type, 0 shift (required
//                          since 3.01; the GPS L1C and L2W/P/Y carriers are
//                          the reference signals of Table A23: no shift)
//   LEAP SECONDS           I6 (when given)
//   END OF HEADER
// Epoch: "> yyyy mm dd hh mm ss.sssssss  f nnn" (A1,1X,I4,4(1X,I2.2),
// F11.7,2X,I1,I3) with the receiver clock offset (6X,F15.12) when the epoch
// has one; then one line per satellite: A3 and per type F14.3,I1,I1 (value,
// LLI, signal strength; blank for a missing value or indicator), trailing
// blanks removed.
// Values the format cannot hold (|v| >= 1e10, non-finite) are an
// Error(kInvalidArgument) naming satellite and type, as are a satellite of
// a system the header has no types for, and epochs out of order.

#include <ostream>
#include <string>

#include "core/gnss/observation.h"

namespace ogns::ingest {

class RinexObsWriter {
 public:
  // Writes the header. Needs header.types (one list per system; GPS only
  // gives system 'G', several give 'M') and time_of_first_obs.
  RinexObsWriter(std::ostream& out, const ObservationHeader& header);

  // One epoch (flags 0 or 1, observations in the slot order of the
  // header's type list of each satellite's system).
  void write(const ObservationEpoch& epoch);
  std::int64_t epochsWritten() const { return epochs_; }

 private:
  std::ostream& out_;
  ObservationHeader h_;
  std::int64_t epochs_ = 0;
  bool has_last_ = false;
  Instant last_{};
  std::string line_;
};

}  // namespace ogns::ingest
