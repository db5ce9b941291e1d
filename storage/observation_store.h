#pragma once
// Observation epochs of our satellites (RINEX obs, Hatanaka, GRACE GPS1B),
// stored one row per epoch with the observations packed
// (storage/obs_epoch_codec.h), indexed by (satellite, time) for the read the
// algorithms need: all epochs of one satellite in a window, in time order,
// decoded back into ObservationEpoch.
//
// Only epochs that carry observations (flags 0 and 1) are stored; event
// records (flags 2-5) and cycle-slip records (flag 6) are counted on the
// file by the pipeline. An epoch whose (satellite, time tag) is already held
// — the same day from another file — is not inserted and is counted as a
// duplicate: the first file's epoch stays (its file id is what runs record).

#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "core/gnss/observation.h"
#include "storage/database.h"

namespace ogns::storage {

// The type lists an epoch's slots refer to (scale factors already applied
// to the values at ingest, so `scale` reads back as 1).
struct ObsTypeSet {
  std::int64_t id = 0;
  std::int64_t file_id = 0;
  int stride = 0;
  std::vector<ObsTypeList> types;
  const ObsTypeList* typesFor(GnssSystem s) const;
};

struct StoredEpochRef {
  std::int64_t file_id = 0;
  std::int64_t type_set_id = 0;
};

// One satellite's epochs in [t0, t1), in time order.
struct ObservationWindow {
  std::vector<ObsTypeSet> type_sets;
  std::vector<ObservationEpoch> epochs;
  std::vector<std::size_t> type_set_index;  // per epoch: index into type_sets
  std::set<std::int64_t> file_ids;          // the files the epochs came from (for run provenance)
};

class ObservationStore {
 public:
  explicit ObservationStore(Database& db) : db_(db) {}

  // --- writing (inside the ingest transaction) --------------------------------
  std::int64_t addTypeSet(std::int64_t file_id, const std::vector<ObsTypeList>& types, int stride);
  // Stores an epoch with observations. Returns false (nothing written) when
  // the satellite already has an epoch at this time tag. Throws
  // Error(kInvalidArgument) for an epoch without observations (flags 2-6).
  bool insertEpoch(std::int64_t satellite_id, std::int64_t file_id, std::int64_t type_set_id,
                   const ObservationEpoch& epoch);

  // --- reading ------------------------------------------------------------------
  // Calls `f` for each epoch of the satellite with t0 <= t < t1 in time order;
  // the epoch object is reused between calls.
  void forEachEpoch(std::int64_t satellite_id, const Instant& t0, const Instant& t1,
                    const std::function<void(const ObservationEpoch&, const ObsTypeSet&, std::int64_t file_id)>& f) const;
  ObservationWindow readWindow(std::int64_t satellite_id, const Instant& t0, const Instant& t1) const;
  ObsTypeSet typeSet(std::int64_t id) const;
  std::int64_t countEpochs(std::int64_t satellite_id) const;

 private:
  Database& db_;
  Statement insert_;
  std::vector<unsigned char> buf_;
};

}  // namespace ogns::storage
