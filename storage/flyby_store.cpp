#include "storage/flyby_store.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "storage/queries.h"
#include "storage/span_limits.h"

namespace ogns::storage {

namespace {
FlybyRecord read(const Statement& q) {
  FlybyRecord f;
  f.id = q.int64(0);
  f.run_id = q.int64(1);
  f.target_id = q.int64(2);
  f.pass.rise = Instant::fromGpsSeconds(q.real(3));
  f.pass.culmination = Instant::fromGpsSeconds(q.real(4));
  f.pass.set = Instant::fromGpsSeconds(q.real(5));
  f.pass.max_elevation_rad = q.real(6);
  f.pass.starts_at_window = q.int64(7) != 0;
  f.pass.ends_at_window = q.int64(8) != 0;
  f.pass.sun_clipped = q.int64(9) != 0;
  return f;
}
}  // namespace

std::vector<std::int64_t> FlybyStore::insert(std::int64_t run_id, const std::vector<Pass>& passes,
                                             const std::vector<std::int64_t>& target_ids) {
  return db_.transaction([&] {
    Statement q = db_.prepare(
        "INSERT INTO flybys(run_id, target_id, rise_gps, culmination_gps, set_gps, max_elevation_rad, "
        "starts_at_window, ends_at_window, sun_clipped) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
    std::vector<std::int64_t> ids;
    double longest = 0.0;
    for (const Pass& p : passes) {
      if (p.target >= target_ids.size()) {
        throw Error(ErrorCode::kInvalidArgument, "pass target index " + std::to_string(p.target) +
                                                     " has no target id", {.field = "target"});
      }
      q.reset();
      q.bind(1, run_id).bind(2, target_ids[p.target]).bind(3, p.rise.gpsSeconds()).bind(4, p.culmination.gpsSeconds());
      q.bind(5, p.set.gpsSeconds()).bind(6, p.max_elevation_rad).bind(7, p.starts_at_window ? 1 : 0);
      q.bind(8, p.ends_at_window ? 1 : 0).bind(9, p.sun_clipped ? 1 : 0);
      q.step();
      ids.push_back(q.int64(0));
      longest = std::max(longest, p.durationSeconds());
    }
    if (!passes.empty()) raiseSpanLimit(db_, kSpanFlybys, longest);
    return ids;
  });
}

std::vector<FlybyRecord> FlybyStore::ofTarget(std::int64_t target_id, const Instant& t0, const Instant& t1,
                                              std::optional<std::int64_t> run_id) const {
  Statement q = db_.prepare(queries::kFlybysOfTargetInWindow);
  q.bind(1, target_id).bind(2, t0.gpsSeconds()).bind(3, spanLimit(db_, kSpanFlybys)).bind(4, t1.gpsSeconds());
  std::vector<FlybyRecord> out;
  while (q.step()) {
    FlybyRecord f = read(q);
    if (!run_id || f.run_id == *run_id) out.push_back(f);
  }
  return out;
}

std::optional<FlybyRecord> FlybyStore::get(std::int64_t id) const {
  Statement q = db_.prepare(
      "SELECT id, run_id, target_id, rise_gps, culmination_gps, set_gps, max_elevation_rad, starts_at_window, "
      "ends_at_window, sun_clipped FROM flybys WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read(q);
}

}  // namespace ogns::storage
