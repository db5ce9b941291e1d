#pragma once
// GPS LNAV broadcast ephemerides merged across navigation files, and what
// those files say besides (Klobuchar coefficients, leap seconds).
//
// Merge rule (the one of core/gnss/broadcast_ephemeris_store.h): a record
// with the same (PRN, toe, IODE) as one held is a duplicate — merged IGS
// brdc files repeat records once per receiving station, and consecutive
// days overlap — and is not stored; duplicates whose orbit/clock values
// differ are counted as conflicting (the first one stays). Records are
// stored as the file gives them (also unhealthy or IODE/IODC-inconsistent
// ones: the system of record keeps what was broadcast); selection and
// rejection happen in core when a window is loaded.
//
// Validity: [toe - fit/2, toe + fit/2] with fit from
// GpsEphemeris::fitIntervalSeconds (IS-GPS-200N 20.3.4.4; 4 h when the
// record says 0), stored per row and indexed.

#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/gps_ephemeris.h"
#include "core/gnss/nav_header.h"
#include "storage/database.h"

namespace ogns::storage {

struct StoredEphemeris {
  GpsEphemeris eph;
  std::int64_t file_id = 0;
};

struct EphemerisInsertCounts {
  std::int64_t offered = 0;
  std::int64_t inserted = 0;
  std::int64_t duplicates = 0;              // same (PRN, toe, IODE) held: not stored
  std::int64_t conflicting_duplicates = 0;  // ... whose orbit/clock values differ from the held record
};

// A BroadcastEphemerisStore rebuilt from the records covering a window, and
// the files they came from.
struct BroadcastWindow {
  BroadcastEphemerisStore store;
  std::set<std::int64_t> file_ids;
  std::optional<KlobucharCoefficients> klobuchar;
};

class EphemerisStore {
 public:
  explicit EphemerisStore(Database& db) : db_(db) {}

  // --- writing (inside the ingest transaction) --------------------------------
  // Returns true when stored, false for a duplicate (counted in counts()).
  bool insert(std::int64_t file_id, const GpsEphemeris& eph);
  // Raises the stored longest fit interval to cover what insert() added.
  void finishFile();
  const EphemerisInsertCounts& counts() const { return counts_; }
  void setNavInfo(std::int64_t file_id, const NavHeader& header, const std::optional<KlobucharCoefficients>& klobuchar);

  // --- reading ------------------------------------------------------------------
  // Every record whose fit interval contains t, by (PRN, toe, IODE).
  std::vector<StoredEphemeris> validAt(const Instant& t) const;
  // Every record whose fit interval intersects [t0, t1].
  std::vector<StoredEphemeris> validInWindow(const Instant& t0, const Instant& t1) const;
  // The core selection store for [t0, t1] (records rejected by its rules are
  // kept aside there and counted), the files behind it, and the Klobuchar
  // coefficients of the latest of those files that has them.
  BroadcastWindow loadWindow(const Instant& t0, const Instant& t1, const BroadcastStoreOptions& options = {}) const;
  std::optional<KlobucharCoefficients> klobucharOfFiles(const std::set<std::int64_t>& file_ids) const;
  std::int64_t count() const;

 private:
  Database& db_;
  Statement insert_, held_;
  EphemerisInsertCounts counts_;
  double max_span_s_ = 0.0;
};

}  // namespace ogns::storage
