#include "storage/observation_store.h"

#include <map>
#include <string>

#include "core/error.h"
#include "storage/obs_epoch_codec.h"
#include "storage/queries.h"

namespace ogns::storage {

const ObsTypeList* ObsTypeSet::typesFor(GnssSystem s) const {
  for (const auto& t : types)
    if (t.system == s) return &t;
  return nullptr;
}

std::int64_t ObservationStore::addTypeSet(std::int64_t file_id, const std::vector<ObsTypeList>& types, int stride) {
  Statement set = db_.prepare("INSERT INTO obs_type_sets(file_id, stride) VALUES (?, ?) RETURNING id");
  set.bind(1, file_id).bind(2, stride);
  set.step();
  const std::int64_t id = set.int64(0);
  Statement t = db_.prepare("INSERT INTO obs_types(set_id, system, slot, code, file_code) VALUES (?, ?, ?, ?, ?)");
  for (const ObsTypeList& list : types) {
    const std::string sys(1, static_cast<char>(list.system));
    for (std::size_t j = 0; j < list.codes.size(); ++j) {
      t.reset();
      t.bind(1, id).bind(2, sys).bind(3, static_cast<std::int64_t>(j)).bind(4, list.codes[j].toString());
      t.bind(5, j < list.file_codes.size() ? list.file_codes[j] : list.codes[j].toString());
      t.run();
    }
  }
  return id;
}

bool ObservationStore::insertEpoch(std::int64_t satellite_id, std::int64_t file_id, std::int64_t type_set_id,
                                   const ObservationEpoch& ep) {
  if (!ep.hasObservations()) {
    throw Error(ErrorCode::kInvalidArgument, "only epochs with observations (flags 0/1) are stored",
                {.field = "flag", .got = std::to_string(ep.flag)});
  }
  if (!insert_.prepared()) {
    insert_ = db_.prepare(
        "INSERT INTO obs_epochs(satellite_id, file_id, type_set_id, t_gps, flag, rcv_clock_offset_s, satellites, data) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(satellite_id, t_gps) DO NOTHING");
  }
  packObservationEpoch(ep, buf_);
  insert_.reset();
  insert_.bind(1, satellite_id)
      .bind(2, file_id)
      .bind(3, type_set_id)
      .bind(4, ep.t.gpsSeconds())
      .bind(5, ep.flag)
      .bind(6, ep.rcv_clock_offset_s)
      .bind(7, static_cast<std::int64_t>(ep.satellites.size()))
      .bindBlob(8, buf_.data(), buf_.size());
  insert_.run();
  return db_.changes() == 1;
}

ObsTypeSet ObservationStore::typeSet(std::int64_t id) const {
  ObsTypeSet s;
  Statement q = db_.prepare("SELECT id, file_id, stride FROM obs_type_sets WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) throw Error(ErrorCode::kNotFound, "no observation type set " + std::to_string(id));
  s.id = q.int64(0);
  s.file_id = q.int64(1);
  s.stride = static_cast<int>(q.int64(2));
  Statement t = db_.prepare("SELECT system, slot, code, file_code FROM obs_types WHERE set_id = ? ORDER BY system, slot");
  t.bind(1, id);
  while (t.step()) {
    const auto sys = static_cast<GnssSystem>(t.text(0).at(0));
    if (s.types.empty() || s.types.back().system != sys) {
      s.types.emplace_back();
      s.types.back().system = sys;
    }
    ObsTypeList& list = s.types.back();
    // Stored as the three characters of the ObsCode (a RINEX 2 code without
    // attribute keeps its blank), so it reads back equal.
    const std::string text = t.text(2);
    if (text.size() != 3) throw Error(ErrorCode::kDatabase, "stored observation code '" + text + "' is not 3 characters");
    list.codes.emplace_back(text[0], text[1], text[2]);
    list.file_codes.push_back(t.text(3));
    list.scale.push_back(1.0);
  }
  return s;
}

void ObservationStore::forEachEpoch(
    std::int64_t satellite_id, const Instant& t0, const Instant& t1,
    const std::function<void(const ObservationEpoch&, const ObsTypeSet&, std::int64_t)>& f) const {
  Statement q = db_.prepare(queries::kObservationsOfSatelliteInWindow);
  q.bind(1, satellite_id).bind(2, t0.gpsSeconds()).bind(3, t1.gpsSeconds());
  std::map<std::int64_t, ObsTypeSet> sets;
  ObservationEpoch ep;
  while (q.step()) {
    const std::int64_t set_id = q.int64(1);
    auto it = sets.find(set_id);
    if (it == sets.end()) it = sets.emplace(set_id, typeSet(set_id)).first;
    const std::span<const unsigned char> bytes = q.blobView(4);
    const unsigned char* p = bytes.data();
    const std::size_t n = bytes.size();
    unpackObservationEpoch(p, n, ep);
    ep.flag = static_cast<int>(q.int64(2));
    ep.rcv_clock_offset_s = q.optReal(3);
    f(ep, it->second, q.int64(0));
  }
}

ObservationWindow ObservationStore::readWindow(std::int64_t satellite_id, const Instant& t0, const Instant& t1) const {
  ObservationWindow w;
  std::map<std::int64_t, std::size_t> index;
  forEachEpoch(satellite_id, t0, t1, [&](const ObservationEpoch& ep, const ObsTypeSet& set, std::int64_t file_id) {
    auto it = index.find(set.id);
    if (it == index.end()) {
      it = index.emplace(set.id, w.type_sets.size()).first;
      w.type_sets.push_back(set);
    }
    w.epochs.push_back(ep);
    w.type_set_index.push_back(it->second);
    w.file_ids.insert(file_id);
  });
  return w;
}

std::int64_t ObservationStore::countEpochs(std::int64_t satellite_id) const {
  Statement q = db_.prepare("SELECT count(*) FROM obs_epochs WHERE satellite_id = ?");
  q.bind(1, satellite_id);
  q.step();
  return q.int64(0);
}

std::int64_t ObservationStore::countEpochs(std::int64_t satellite_id, const Instant& t0, const Instant& t1) const {
  Statement q = db_.prepare("SELECT count(*) FROM obs_epochs WHERE satellite_id = ? AND t_gps >= ? AND t_gps < ?");
  q.bind(1, satellite_id).bind(2, t0.gpsSeconds()).bind(3, t1.gpsSeconds());
  q.step();
  return q.int64(0);
}

}  // namespace ogns::storage
