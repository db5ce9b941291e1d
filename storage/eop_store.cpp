#include "storage/eop_store.h"

#include <utility>
#include <vector>

namespace ogns::storage {

void EopStore::insert(std::int64_t file_id, const EopEntry& e, bool predicted) {
  if (!insert_.prepared()) {
    insert_ = db_.prepare(
        "INSERT INTO eop_rows(file_id, mjd_utc, ut1_minus_utc_s, xp_rad, yp_rad, lod_s, predicted) "
        "VALUES (?, ?, ?, ?, ?, ?, ?)");
  }
  insert_.reset();
  insert_.bind(1, file_id).bind(2, e.mjd_utc).bind(3, e.ut1_minus_utc).bind(4, e.xp).bind(5, e.yp).bind(6, e.lod);
  insert_.bind(7, predicted ? 1 : 0);
  insert_.run();
}

std::optional<StoredEopTable> EopStore::ofFile(std::int64_t file_id) const {
  Statement f = db_.prepare("SELECT original_name, format, received_at FROM input_files WHERE id = ? AND status = 'ingested'");
  f.bind(1, file_id);
  if (!f.step()) return std::nullopt;
  StoredEopTable out;
  out.file_id = file_id;
  out.original_name = f.text(0);
  out.format = f.text(1);
  out.received_at = f.text(2);
  Statement q = db_.prepare(
      "SELECT mjd_utc, ut1_minus_utc_s, xp_rad, yp_rad, lod_s, predicted FROM eop_rows WHERE file_id = ? ORDER BY mjd_utc");
  q.bind(1, file_id);
  std::vector<EopEntry> rows;
  while (q.step()) {
    EopEntry e;
    e.mjd_utc = q.real(0);
    e.ut1_minus_utc = q.real(1);
    e.xp = q.real(2);
    e.yp = q.real(3);
    e.lod = q.real(4);
    if (q.int64(5) == 0) out.last_observed_mjd = e.mjd_utc;
    rows.push_back(e);
  }
  if (rows.empty()) return std::nullopt;
  out.table = EopTable(std::move(rows));
  return out;
}

std::optional<StoredEopTable> EopStore::newest() const {
  Statement q = db_.prepare(
      "SELECT id FROM input_files WHERE status = 'ingested' AND format IN ('iers_finals', 'iers_eop_c04') "
      "AND EXISTS (SELECT 1 FROM eop_rows WHERE file_id = input_files.id) ORDER BY id DESC LIMIT 1");
  if (!q.step()) return std::nullopt;
  return ofFile(q.int64(0));
}

}  // namespace ogns::storage
