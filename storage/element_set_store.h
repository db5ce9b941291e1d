#pragma once
// TLE / OMM history: every element set ingested (core sgp4::MeanElements),
// by NORAD id and epoch, with the TLE lines as read. An element set whose
// (NORAD id, epoch) is already held — the same set in another catalog file,
// or the same object's TLE and OMM — is not stored again and is counted.
// "The latest element set of a satellite before t" is the query SGP4 runs
// and flyby predictions start from.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/sgp4/mean_elements.h"
#include "storage/database.h"

namespace ogns::storage {

struct StoredElementSet {
  std::int64_t id = 0;
  std::int64_t file_id = 0;
  sgp4::MeanElements elements;
  std::string syntax;                       // 'tle', 'omm_kvn', 'omm_xml', 'omm_csv', 'omm_json'
  std::optional<std::string> line1, line2;  // TLE input
};

class ElementSetStore {
 public:
  explicit ElementSetStore(Database& db) : db_(db) {}

  // Inside the ingest transaction. Returns false for a (NORAD id, epoch) already held.
  bool insert(std::int64_t file_id, const sgp4::MeanElements& e, const char* syntax,
              const std::string* line1 = nullptr, const std::string* line2 = nullptr);

  // The set with the latest epoch <= t of a NORAD id / of a registered satellite (its norad_id).
  std::optional<StoredElementSet> latestBefore(std::int64_t norad_id, const Instant& t) const;
  std::optional<StoredElementSet> latestForSatellite(std::int64_t satellite_id, const Instant& t) const;
  // Every set of a NORAD id with t0 <= epoch <= t1, by epoch.
  std::vector<StoredElementSet> history(std::int64_t norad_id, const Instant& t0, const Instant& t1) const;
  std::int64_t count() const;

 private:
  Database& db_;
  Statement insert_;
};

}  // namespace ogns::storage
