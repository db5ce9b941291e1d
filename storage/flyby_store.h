#pragma once
// Predicted flybys (core/flyby/pass.h) per target, by the run that
// predicted them (an od_runs row of method 'flyby', whose parent is the
// orbit it propagated): that link is the flyby's provenance.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/flyby/pass.h"
#include "storage/database.h"

namespace ogns::storage {

struct FlybyRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  std::int64_t target_id = 0;
  Pass pass;  // pass.target is left 0: the target is target_id
};

class FlybyStore {
 public:
  explicit FlybyStore(Database& db) : db_(db) {}
  // Stores passes of one prediction run; `target_ids[pass.target]` is the
  // targets-table id of each pass's target. Returns the new ids in order.
  std::vector<std::int64_t> insert(std::int64_t run_id, const std::vector<Pass>& passes,
                                   const std::vector<std::int64_t>& target_ids);
  // Flybys of a target overlapping [t0, t1] (set >= t0 and rise <= t1), by
  // rise time; optionally only those of one run.
  std::vector<FlybyRecord> ofTarget(std::int64_t target_id, const Instant& t0, const Instant& t1,
                                    std::optional<std::int64_t> run_id = std::nullopt) const;
  std::optional<FlybyRecord> get(std::int64_t id) const;

 private:
  Database& db_;
};

}  // namespace ogns::storage
