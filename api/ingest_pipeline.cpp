#include "api/ingest_pipeline.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "core/gnss/observation.h"
#include "ingest/common/line_source.h"
#include "ingest/format_detect.h"
#include "ingest/grace_l1b_reader.h"
#include "ingest/iers_eop.h"
#include "ingest/rinex_clock.h"
#include "ingest/rinex_nav.h"
#include "ingest/rinex_obs_reader.h"
#include "ingest/sp3.h"
#include "ingest/omm.h"
#include "ingest/tle.h"
#include "ingest/truth_csv_reader.h"
#include "ingest/attitude_telemetry_csv.h"
#include "ingest/rwa_step_csv.h"
#include "ingest/ccsds_aem.h"
#include "api/omm_json.h"
#include "storage/element_set_store.h"
#include "storage/eop_store.h"
#include "storage/ephemeris_store.h"
#include "storage/observation_store.h"
#include "storage/precise_store.h"
#include "storage/paging.h"
#include "storage/satellite_store.h"
#include "storage/sha256.h"

namespace ogns::api {

namespace {

using storage::Database;
using storage::FileCounts;

// --- satellites -------------------------------------------------------------------

// Upper-case letters and digits only: "GRACE A", "grace-a" and "GRACE_A" are one name.
std::string normalisedName(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return out;
}

std::vector<storage::SatelliteRecord> allSatellites(Database& db) {
  storage::SatelliteStore store(db);
  return storage::listAll(store);
}

std::optional<storage::SatelliteRecord> matchByName(Database& db, const std::string& name, std::string* ambiguity) {
  if (auto exact = storage::SatelliteStore(db).findByName(name)) return exact;
  const std::string key = normalisedName(name);
  if (key.empty()) return std::nullopt;
  std::optional<storage::SatelliteRecord> found;
  for (const auto& s : allSatellites(db)) {
    if (normalisedName(s.name) != key) continue;
    if (found) {
      *ambiguity = "'" + found->name + "' and '" + s.name + "'";
      return std::nullopt;
    }
    found = s;
  }
  return found;
}

constexpr const char* kHowToTell =
    "pass --satellite NAME to 'ogns ingest', or ?satellite=NAME to POST /v1/files, or register the satellite under "
    "the file's name (POST /v1/satellites)";

// The satellite the data belongs to, or Error(kUnprocessable) saying how to tell it.
storage::SatelliteRecord resolveSatellite(Database& db, const IngestOptions& o, const std::string& name_in_file,
                                          const char* what_in_file, const std::string& source) {
  std::string ambiguity;
  if (o.satellite) {
    const std::string& want = *o.satellite;
    const bool digits = !want.empty() && want.size() <= 9 &&
                        std::all_of(want.begin(), want.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (digits) {
      if (auto s = storage::SatelliteStore(db).findByNorad(std::stoll(want))) return *s;
    }
    if (auto s = matchByName(db, want, &ambiguity)) return *s;
    throw Error(ErrorCode::kUnprocessable,
                ambiguity.empty()
                    ? "no registered satellite is called '" + want + "' (nor has it as NORAD id); register it first "
                      "(POST /v1/satellites) or pass the name of a registered satellite"
                    : "satellite name '" + want + "' matches " + ambiguity + "; pass the exact name",
                {.file = source, .field = "satellite", .got = want});
  }
  if (!name_in_file.empty()) {
    if (auto s = matchByName(db, name_in_file, &ambiguity)) return *s;
    throw Error(ErrorCode::kUnprocessable,
                ambiguity.empty()
                    ? std::string("which satellite this file belongs to is unknown: its ") + what_in_file + " is '" +
                          name_in_file + "' and no registered satellite has that name; " + kHowToTell
                    : std::string("the file's ") + what_in_file + " '" + name_in_file + "' matches " + ambiguity +
                          "; pass the exact name with --satellite / ?satellite=",
                {.file = source, .field = "satellite", .got = name_in_file});
  }
  throw Error(ErrorCode::kUnprocessable,
              std::string("which satellite this file belongs to is unknown: the file does not name it (no ") +
                  what_in_file + "); " + kHowToTell,
              {.file = source, .field = "satellite"});
}

// --- loading ----------------------------------------------------------------------

// What a loader tells the pipeline.
struct Loaded {
  FileCounts counts;
  std::int64_t records = 0;  // rows stored
  std::optional<double> first, last;
  void span(const Instant& t) {
    const double s = t.gpsSeconds();
    if (!first || s < *first) first = s;
    if (!last || s > *last) last = s;
  }
  void count(const char* name, std::int64_t v) { counts.emplace_back(name, v); }
};

class Context {
 public:
  Context(Database& d, const std::string& p, storage::NewInputFile& f, const IngestOptions& o)
      : db(d), path(p), nf(f), options(o) {}
  // Inserts the input_files row (after the loader knows the satellite).
  std::int64_t begin(std::optional<std::int64_t> satellite_id) {
    nf.satellite_id = satellite_id;
    file_id = storage::FileStore(db).beginIngested(nf);
    return file_id;
  }
  void tick(std::int64_t records, std::uint64_t bytes) {
    if (options.progress && options.progress_every > 0 && records % options.progress_every == 0) {
      options.progress(records, bytes);
    }
  }
  const std::string& source() const { return nf.original_name; }

  Database& db;
  const std::string& path;
  storage::NewInputFile& nf;
  const IngestOptions& options;
  std::int64_t file_id = 0;
};

bool sameTypes(const std::vector<ObsTypeList>& a, const std::vector<ObsTypeList>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].system != b[i].system || a[i].codes != b[i].codes) return false;
  }
  return true;
}

// Observation epochs from any reader with header()/next() (RINEX obs, CRINEX, GPS1B).
template <class Reader>
void storeEpochs(Context& cx, Reader& reader, const std::function<const ObservationHeader&()>& header,
                 std::int64_t satellite_id, Loaded& out) {
  storage::ObservationStore obs(cx.db);
  std::vector<ObsTypeList> types = header().types;
  int stride = header().maxTypes();
  std::int64_t set_id = obs.addTypeSet(cx.file_id, types, stride);
  std::int64_t sets = 1, epochs = 0, stored = 0, duplicates = 0, no_obs = 0;
  ObservationEpoch ep;
  while (reader.next(ep)) {
    ++epochs;
    cx.tick(epochs, reader.source().bytesRead());
    if (!ep.hasObservations()) {
      ++no_obs;
      continue;
    }
    // In-file header records (flags 3/4) may change the type lists.
    if (ep.stride != stride || !sameTypes(types, header().types)) {
      types = header().types;
      stride = ep.stride;
      set_id = obs.addTypeSet(cx.file_id, types, stride);
      ++sets;
    }
    if (obs.insertEpoch(satellite_id, cx.file_id, set_id, ep)) {
      ++stored;
      out.span(ep.t);
    } else {
      ++duplicates;
    }
  }
  out.records += stored;
  out.count("epochs_read", epochs);
  out.count("epochs_stored", stored);
  out.count("epochs_duplicate", duplicates);
  out.count("epochs_without_observations", no_obs);
  out.count("type_sets", sets);
}

void loadRinexObs(Context& cx, Loaded& out) {
  auto reader = ingest::RinexObsReader::open(cx.path);
  const auto sat = resolveSatellite(cx.db, cx.options, reader.header().marker_name, "MARKER NAME", cx.source());
  cx.begin(sat.id);
  storeEpochs(cx, reader, [&]() -> const ObservationHeader& { return reader.header(); }, sat.id, out);
  const ingest::RinexObsStats& st = reader.stats();
  for (int f = 2; f <= 6; ++f) {
    if (st.epochs_by_flag[static_cast<std::size_t>(f)] > 0) {
      out.counts.emplace_back("event_records_flag_" + std::to_string(f), st.epochs_by_flag[static_cast<std::size_t>(f)]);
    }
  }
  out.count("observations", st.observations);
  out.count("empty_lines", st.empty_lines);
  out.count("lines", reader.source().lineNumber());
}

void loadGps1b(Context& cx, Loaded& out) {
  auto reader = ingest::Gps1bReader::open(cx.path);
  const auto sat = resolveSatellite(cx.db, cx.options, reader.header().satellite, "SATELLITE", cx.source());
  cx.begin(sat.id);
  storeEpochs(cx, reader, [&]() -> const ObservationHeader& { return reader.observationHeader(); }, sat.id, out);
  const ingest::Gps1bStats& st = reader.stats();
  out.count("gps1b_records", st.records);
  out.count("other_antenna_records", st.other_antenna_records);
  out.count("incomplete_records", st.incomplete_records);
  out.count("lines", reader.source().lineNumber());
}

void storeTruth(Context& cx, std::int64_t satellite_id, const TimedStateItrf& s, storage::TruthStore& truth,
                Loaded& out, std::int64_t& stored, std::int64_t& duplicates) {
  if (truth.insert(satellite_id, cx.file_id, s)) {
    ++stored;
    out.span(s.t);
  } else {
    ++duplicates;
  }
}

void loadTruthCsv(Context& cx, Loaded& out) {
  auto reader = ingest::TruthCsvReader::open(cx.path);
  const auto sat = resolveSatellite(cx.db, cx.options, "", "satellite name", cx.source());
  cx.begin(sat.id);
  storage::TruthStore truth(cx.db);
  TimedStateItrf s;
  std::int64_t read = 0, stored = 0, duplicates = 0;
  while (reader.next(s)) {
    cx.tick(++read, reader.source().bytesRead());
    storeTruth(cx, sat.id, s, truth, out, stored, duplicates);
  }
  out.records += stored;
  out.count("states_read", read);
  out.count("states_stored", stored);
  out.count("states_duplicate", duplicates);
}

void loadGnv1b(Context& cx, Loaded& out) {
  // readGnv1b holds the file's records (a day is 17,280-86,400); the ingest
  // reader offers no per-record interface for GNV1B.
  const ingest::Gnv1bFile file = ingest::readGnv1b(cx.path);
  const auto sat = resolveSatellite(cx.db, cx.options, file.header.satellite, "SATELLITE", cx.source());
  cx.begin(sat.id);
  storage::TruthStore truth(cx.db);
  std::int64_t stored = 0, duplicates = 0, read = 0;
  for (const TimedStateItrf& s : ingest::gnv1bToItrf(file)) {
    cx.tick(++read, 0);
    storeTruth(cx, sat.id, s, truth, out, stored, duplicates);
  }
  out.records += stored;
  out.count("states_read", read);
  out.count("states_stored", stored);
  out.count("states_duplicate", duplicates);
}

void loadRinexNav(Context& cx, Loaded& out) {
  auto src = ingest::TextLineSource::openFile(cx.path);
  ingest::RinexNavReader reader(*src);
  cx.begin(std::nullopt);
  storage::EphemerisStore store(cx.db);
  GpsEphemeris eph;
  std::int64_t read = 0;
  while (reader.next(eph)) {
    cx.tick(++read, src->bytesRead());
    if (store.insert(cx.file_id, eph)) out.span(eph.toe);
  }
  store.finishFile();
  // GPS Klobuchar: the header's, else the first RINEX 4 GPS ION record (as ingest::readNavigation does).
  std::optional<KlobucharCoefficients> k = reader.header().gps_klobuchar;
  if (!k) {
    for (const IonoCorrection& ic : reader.ionoRecords()) {
      if (ic.system == GnssSystem::kGps && ic.count == 8) {
        KlobucharCoefficients c;
        for (std::size_t i = 0; i < 4; ++i) {
          c.alpha[i] = ic.values[i];
          c.beta[i] = ic.values[4 + i];
        }
        k = c;
        break;
      }
    }
  }
  store.setNavInfo(cx.file_id, reader.header(), k);
  const auto& sc = store.counts();
  const ingest::NavRecordCounts& rc = reader.counts();
  out.records += sc.inserted;
  out.count("records", static_cast<std::int64_t>(rc.records));
  out.count("gps_lnav_read", sc.offered);
  out.count("gps_lnav_stored", sc.inserted);
  out.count("gps_lnav_duplicate", sc.duplicates);
  out.count("gps_lnav_duplicate_conflicting", sc.conflicting_duplicates);
  out.count("records_not_stored_other_systems_or_messages", static_cast<std::int64_t>(rc.eph_skipped));
  out.count("ion_records", static_cast<std::int64_t>(rc.ion));
  out.count("sto_records", static_cast<std::int64_t>(rc.sto));
  out.count("eop_records", static_cast<std::int64_t>(rc.eop));
  out.count("blank_lines", static_cast<std::int64_t>(rc.blank_lines));
  out.count("lines", src->lineNumber());
}

void loadSp3(Context& cx, Loaded& out) {
  auto src = ingest::TextLineSource::openFile(cx.path);
  ingest::Sp3Reader reader(*src);
  const ingest::Sp3Header& h = reader.header();
  const bool has_leo = std::any_of(h.satellites.begin(), h.satellites.end(),
                                   [](const SatelliteId& s) { return s.system == GnssSystem::kLeo; });
  std::optional<std::int64_t> leo_satellite;
  if (has_leo) leo_satellite = resolveSatellite(cx.db, cx.options, "", "satellite name (SP3 LEO id)", cx.source()).id;
  cx.begin(leo_satellite);
  storage::PreciseStore precise(cx.db);
  storage::TruthStore truth(cx.db);
  ingest::Sp3Epoch ep;
  std::int64_t epochs = 0, orbit = 0, orbit_dup = 0, clock = 0, clock_dup = 0, leo = 0, leo_dup = 0;
  while (reader.next(ep)) {
    cx.tick(++epochs, src->bytesRead());
    for (const ingest::Sp3Entry& e : ep.entries) {
      if (!e.has_position && !e.has_clock) continue;
      TimedStateItrf s;
      s.t = ep.t;
      s.s.r_m = e.r_itrf_m;
      s.has_velocity = e.has_velocity;
      if (e.has_velocity) s.s.v_mps = e.v_itrf_mps;
      if (e.sat.system == GnssSystem::kLeo) {
        if (e.has_position) storeTruth(cx, *leo_satellite, s, truth, out, leo, leo_dup);
        continue;
      }
      if (e.has_position) {
        if (precise.insertOrbit(cx.file_id, e.sat, s)) {
          ++orbit;
          out.span(ep.t);
        } else {
          ++orbit_dup;
        }
      }
      if (e.has_clock) {
        ClockSample c;
        c.t = ep.t;
        c.bias_s = e.clock_s;
        c.has_drift = e.has_clock_rate;
        c.drift_sps = e.clock_rate_sps;
        if (precise.insertClock(cx.file_id, storage::ClockSource::kSp3, e.sat, c)) ++clock; else ++clock_dup;
      }
    }
  }
  precise.setFileInfo(cx.file_id, {h.interval_s, h.coordinate_system, h.agency});
  const ingest::Sp3Counts& c = reader.counts();
  out.records += orbit + clock + leo;
  out.count("epochs", epochs);
  out.count("orbit_samples_stored", orbit);
  out.count("orbit_samples_duplicate", orbit_dup);
  out.count("clock_samples_stored", clock);
  out.count("clock_samples_duplicate", clock_dup);
  out.count("leo_reference_states_stored", leo);
  out.count("leo_reference_states_duplicate", leo_dup);
  out.count("bad_positions", static_cast<std::int64_t>(c.bad_positions));
  out.count("bad_clocks", static_cast<std::int64_t>(c.bad_clocks));
  out.count("missing_entries", static_cast<std::int64_t>(c.missing_entries));
  out.count("eof_missing", c.eof_missing ? 1 : 0);
  out.count("lines", c.lines);
}

void loadRinexClock(Context& cx, Loaded& out) {
  auto src = ingest::TextLineSource::openFile(cx.path);
  ingest::RinexClockReader reader(*src);
  cx.begin(std::nullopt);
  storage::PreciseStore precise(cx.db);
  ingest::ClockRecord rec;
  std::int64_t read = 0, stored = 0, dup = 0;
  std::map<int, Instant> last_by_sat;
  double min_spacing = 0.0;
  while (reader.next(rec)) {
    cx.tick(++read, src->bytesRead());
    if (!(rec.type[0] == 'A' && rec.type[1] == 'S') || !rec.is_satellite) continue;
    ClockSample c;
    c.t = rec.t;
    c.bias_s = rec.values[0];
    c.has_drift = rec.count >= 3;
    if (c.has_drift) c.drift_sps = rec.values[2];
    if (precise.insertClock(cx.file_id, storage::ClockSource::kClockFile, rec.sat, c)) {
      ++stored;
      out.span(rec.t);
    } else {
      ++dup;
    }
    auto it = last_by_sat.find(rec.sat.index());
    if (it != last_by_sat.end()) {
      const double d = (rec.t - it->second).toSeconds();
      if (d > 0 && (min_spacing == 0.0 || d < min_spacing)) min_spacing = d;
      it->second = rec.t;
    } else {
      last_by_sat.emplace(rec.sat.index(), rec.t);
    }
  }
  precise.setFileInfo(cx.file_id, {min_spacing, "", reader.header().analysis_center});
  const ingest::ClockCounts& c = reader.counts();
  out.records += stored;
  out.count("records", static_cast<std::int64_t>(c.records));
  out.count("as_stored", stored);
  out.count("as_duplicate", dup);
  out.count("ar_records_not_stored", static_cast<std::int64_t>(c.ar));
  out.count("cr_dr_ms_records_not_stored", static_cast<std::int64_t>(c.cr + c.dr + c.ms));
  out.count("lines", c.lines);
}

void storeElementSet(Context& cx, storage::ElementSetStore& store, const sgp4::MeanElements& e, const char* syntax,
                     const std::string* l1, const std::string* l2, Loaded& out, std::int64_t& stored,
                     std::int64_t& duplicates) {
  if (store.insert(cx.file_id, e, syntax, l1, l2)) {
    ++stored;
    out.span(e.epoch());
  } else {
    ++duplicates;
  }
}

void loadTle(Context& cx, Loaded& out) {
  auto src = ingest::TextLineSource::openFile(cx.path);
  ingest::TleReader reader(*src);
  cx.begin(std::nullopt);
  storage::ElementSetStore store(cx.db);
  ingest::TleRecord rec;
  std::int64_t read = 0, stored = 0, dup = 0;
  while (reader.next(rec)) {
    cx.tick(++read, src->bytesRead());
    storeElementSet(cx, store, rec.elements, "tle", &rec.line1, &rec.line2, out, stored, dup);
  }
  const ingest::TleStats& st = reader.stats();
  out.records += stored;
  out.count("element_sets_read", read);
  out.count("element_sets_stored", stored);
  out.count("element_sets_duplicate", dup);
  out.count("name_lines", st.name_lines);
  out.count("comment_lines", st.comment_lines);
  out.count("blank_lines", st.blank_lines);
}

// OMM: KVN and CSV come from the line readers; XML (libexpat) and JSON
// (nlohmann) parse the whole text, which is read line by line first (so
// gzip is transparent and the line-structure guard has applied).
void loadOmm(Context& cx, ingest::FileFormat format, Loaded& out) {
  std::vector<ingest::OmmRecord> recs;
  const char* syntax = "omm_kvn";
  if (format == ingest::FileFormat::kOmmKvn || format == ingest::FileFormat::kOmmCsv) {
    auto src = ingest::TextLineSource::openFile(cx.path);
    recs = format == ingest::FileFormat::kOmmKvn ? ingest::readOmmKvn(*src) : ingest::readOmmCsv(*src);
    syntax = format == ingest::FileFormat::kOmmKvn ? "omm_kvn" : "omm_csv";
  } else {
    std::string text;
    auto src = ingest::TextLineSource::openFile(cx.path);
    std::string_view line;
    while (src->next(line)) {
      text.append(line);
      text.push_back('\n');
    }
    if (format == ingest::FileFormat::kOmmXml) {
      recs = ingest::readOmmXml(cx.source(), text);
      syntax = "omm_xml";
    } else {
      recs = api::readOmmJson(cx.source(), text);
      syntax = "omm_json";
    }
  }
  cx.begin(std::nullopt);
  storage::ElementSetStore store(cx.db);
  std::int64_t stored = 0, dup = 0, read = 0;
  for (const ingest::OmmRecord& r : recs) {
    cx.tick(++read, 0);
    storeElementSet(cx, store, r.elements, syntax, nullptr, nullptr, out, stored, dup);
  }
  out.records += stored;
  out.count("element_sets_read", read);
  out.count("element_sets_stored", stored);
  out.count("element_sets_duplicate", dup);
}

// IERS Earth orientation (finals / EOP C04): read whole (a few thousand rows
// at most), then stored row by row; the newest such file is the one frame
// conversions use (storage/eop_store.h).
void loadEop(Context& cx, ingest::FileFormat format, Loaded& out) {
  auto src = ingest::TextLineSource::openFile(cx.path);
  const ingest::EopFile e =
      format == ingest::FileFormat::kIersFinals ? ingest::readIersFinals(*src) : ingest::readIersC04(*src);
  cx.begin(std::nullopt);
  storage::EopStore store(cx.db);
  std::int64_t read = 0;
  for (std::size_t i = 0; i < e.table.rows().size(); ++i) {
    cx.tick(++read, src->bytesRead());
    store.insert(cx.file_id, e.table.rows()[i], e.predicted[i]);
  }
  out.span(Instant::fromMjd(e.table.rows().front().mjd_utc, TimeScale::kUtc));
  out.span(Instant::fromMjd(e.table.rows().back().mjd_utc, TimeScale::kUtc));
  out.records += read;
  out.count("eop_rows", read);
  out.count("eop_predicted_rows", e.stats.predicted_rows);
  out.count("eop_rows_without_lod", e.stats.rows_without_lod);
  out.count("blank_rows", e.stats.blank_rows);
  out.count("header_lines", e.stats.header_lines);
  out.count("lines", e.stats.lines);
}

// Attitude telemetry and AEM truth attitudes: validated in full here (a bad
// file fails and leaves nothing), stored as the archived raw file with its
// counts and span; the attitude runs parse it again from the archive
// (api/attitude_run_service.h says why).
void loadAttitudeTelemetry(Context& cx, Loaded& out) {
  const ingest::AttitudeTelemetry t = ingest::readAttitudeTelemetryCsv(cx.path);
  const auto sat = resolveSatellite(cx.db, cx.options, t.config.satellite, "'# satellite:' line", cx.source());
  cx.begin(sat.id);
  for (const auto& x : t.samples) out.span(x.t);
  out.records += static_cast<std::int64_t>(t.samples.size());
  out.count("samples", static_cast<std::int64_t>(t.samples.size()));
  out.count("coarse_sun_sensors", static_cast<std::int64_t>(t.config.css.size()));
  for (int c = 0; c < ingest::kTelemetryChannels; ++c) {
    for (int r = 0; r < ingest::kRejectReasons; ++r) {
      const std::int64_t n = t.rejections.counts[static_cast<std::size_t>(c)][static_cast<std::size_t>(r)];
      if (n > 0)
        out.counts.emplace_back(std::string("rejected_") + ingest::telemetryChannelName(static_cast<ingest::TelemetryChannel>(c)) + "_" +
                                    ingest::rejectReasonName(static_cast<ingest::RejectReason>(r)),
                                n);
    }
  }
  out.count("gaps", static_cast<std::int64_t>(t.rejections.gaps.size()));
}

void loadAem(Context& cx, Loaded& out) {
  const ingest::AemFile a = ingest::readAem(cx.path);
  const auto sat = resolveSatellite(cx.db, cx.options, a.segments.front().meta.object_name, "OBJECT_NAME", cx.source());
  cx.begin(sat.id);
  const auto recs = a.records();
  for (const auto& r : recs) out.span(r.t);
  out.records += static_cast<std::int64_t>(recs.size());
  out.count("attitudes", static_cast<std::int64_t>(recs.size()));
  out.count("segments", static_cast<std::int64_t>(a.segments.size()));
}

// Reaction-wheel step records: validated in full, stored as the archived raw
// file with its sample count (no satellite, no absolute time); POST
// /v1/rwa-fits parses them again from the archive.
void loadRwaStep(Context& cx, Loaded& out) {
  const ingest::RwaStepRecord r = ingest::readRwaStepCsvFile(cx.path);
  cx.begin(std::nullopt);
  out.records += static_cast<std::int64_t>(r.rec.current_A.size());
  out.count("samples", static_cast<std::int64_t>(r.rec.current_A.size()));
}

void load(Context& cx, const ingest::DetectedFormat& fmt, Loaded& out) {
  switch (fmt.format) {
    case ingest::FileFormat::kRinexObs:
    case ingest::FileFormat::kCrinex: return loadRinexObs(cx, out);
    case ingest::FileFormat::kGraceGps1b: return loadGps1b(cx, out);
    case ingest::FileFormat::kGraceGnv1b: return loadGnv1b(cx, out);
    case ingest::FileFormat::kTruthCsv: return loadTruthCsv(cx, out);
    case ingest::FileFormat::kRinexNav: return loadRinexNav(cx, out);
    case ingest::FileFormat::kSp3: return loadSp3(cx, out);
    case ingest::FileFormat::kRinexClock: return loadRinexClock(cx, out);
    case ingest::FileFormat::kRinexMet:
      throwNotImplemented("RINEX meteorological files are not stored (ogns models the troposphere without them); "
                          "ingest observation, navigation, SP3, clock, GRACE L1B, truth CSV or TLE/OMM files");
    case ingest::FileFormat::kTle: return loadTle(cx, out);
    case ingest::FileFormat::kOmmKvn:
    case ingest::FileFormat::kOmmXml:
    case ingest::FileFormat::kOmmJson:
    case ingest::FileFormat::kOmmCsv: return loadOmm(cx, fmt.format, out);
    case ingest::FileFormat::kIersFinals:
    case ingest::FileFormat::kIersC04: return loadEop(cx, fmt.format, out);
    case ingest::FileFormat::kAttitudeTelemetryCsv: return loadAttitudeTelemetry(cx, out);
    case ingest::FileFormat::kAem: return loadAem(cx, out);
    case ingest::FileFormat::kRwaStepCsv: return loadRwaStep(cx, out);
  }
  throw Error(ErrorCode::kInternal, "unhandled file format");
}

// --- archive --------------------------------------------------------------------------

// Streams the raw file into the archive: gzip input as is, anything else
// through zlib's gzip encoder. Returns the encoding.
std::string archiveFile(Database& db, std::int64_t file_id, const std::string& path, bool gzip_input, int level,
                        storage::IngestCompletion& c) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw Error(ErrorCode::kIo, std::string("cannot reopen the file to archive it: ") + std::strerror(errno), {.file = path});
  storage::ArchiveWriter w(db, file_id);
  std::vector<unsigned char> in(1 << 20), outbuf(1 << 20);
  z_stream zs{};
  if (!gzip_input && deflateInit2(&zs, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw Error(ErrorCode::kInternal, "zlib deflateInit2 failed");
  }
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(gzip_input ? nullptr : &zs, &deflateEnd);
  bool eof = false;
  while (!eof) {
    const std::size_t n = std::fread(in.data(), 1, in.size(), f.get());
    if (n < in.size()) {
      if (std::ferror(f.get())) throw Error(ErrorCode::kIo, std::string("read error: ") + std::strerror(errno), {.file = path});
      eof = true;
    }
    if (gzip_input) {
      w.write(in.data(), n);
      continue;
    }
    zs.next_in = in.data();
    zs.avail_in = static_cast<uInt>(n);
    int rc = Z_OK;
    do {
      zs.next_out = outbuf.data();
      zs.avail_out = static_cast<uInt>(outbuf.size());
      rc = deflate(&zs, eof ? Z_FINISH : Z_NO_FLUSH);
      if (rc == Z_STREAM_ERROR) throw Error(ErrorCode::kInternal, "zlib deflate failed");
      w.write(outbuf.data(), outbuf.size() - zs.avail_out);
    } while (zs.avail_out == 0 || (eof && rc != Z_STREAM_END));
  }
  const auto [size, sha] = w.finish();
  c.archive_size = size;
  c.archive_sha256 = sha;
  c.archive_encoding = gzip_input ? "gzip-as-received" : "gzip";
  return c.archive_encoding;
}

struct AlreadyIngested {
  std::int64_t id;
};

// Every text format ogns reads has short lines. The line readers hold one
// line in memory, so a file without a line break in its first 64 KiB (a
// binary blob, a 500 MB single line) is refused here, before a reader would
// buffer it whole. JSON and XML element sets may be one long line; those
// are recognised by their first character and let through.
void requireLineStructure(const std::string& path, bool gzip, const std::string& name) {
  constexpr std::size_t kProbe = 64 * 1024;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw Error(ErrorCode::kIo, std::string("cannot open the file: ") + std::strerror(errno), {.file = name});
  std::vector<unsigned char> raw(kProbe), text(kProbe);
  std::size_t n = std::fread(raw.data(), 1, raw.size(), f.get());
  bool whole = n < raw.size();
  const unsigned char* head = raw.data();
  std::size_t head_size = n;
  if (gzip) {
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 32) != Z_OK) throw Error(ErrorCode::kInternal, "zlib inflateInit2 failed");
    std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&zs, &inflateEnd);
    zs.next_in = raw.data();
    zs.avail_in = static_cast<uInt>(n);
    bool input_done = n < raw.size();
    std::size_t out = 0;
    int rc = Z_OK;
    while (out < text.size()) {
      if (zs.avail_in == 0) {
        if (input_done) break;
        n = std::fread(raw.data(), 1, raw.size(), f.get());
        input_done = n < raw.size();
        if (n == 0) break;
        zs.next_in = raw.data();
        zs.avail_in = static_cast<uInt>(n);
      }
      zs.next_out = text.data() + out;
      zs.avail_out = static_cast<uInt>(text.size() - out);
      rc = inflate(&zs, Z_NO_FLUSH);
      out = text.size() - zs.avail_out;
      if (rc == Z_STREAM_END) break;
      if (rc != Z_OK && rc != Z_BUF_ERROR) return;  // corrupt gzip: the reader names the problem
    }
    whole = rc == Z_STREAM_END || out < text.size();
    head = text.data();
    head_size = out;
  }
  const std::string_view view(reinterpret_cast<const char*>(head), head_size);
  if (whole || view.find('\n') != std::string_view::npos) return;
  const std::size_t first = view.find_first_not_of(" \t\r\f\v");
  if (first != std::string_view::npos && (view[first] == '{' || view[first] == '[' || view[first] == '<')) return;
  throw Error(ErrorCode::kParse, "no line break in the first 64 KiB: not a text format ogns reads (RINEX, SP3, "
                                 "GRACE L1B, truth CSV, TLE/OMM)", {.file = name, .line = 1, .field = "format"});
}

}  // namespace

const char* ingestOutcomeName(IngestOutcome o) {
  switch (o) {
    case IngestOutcome::kIngested: return "ingested";
    case IngestOutcome::kAlreadyIngested: return "already_ingested";
    case IngestOutcome::kFailed: return "failed";
  }
  return "failed";
}

IngestResult ingestFile(Database& db, const std::string& path, const IngestOptions& options) {
  const storage::FileDigest digest = storage::sha256File(path);
  storage::NewInputFile nf;
  nf.sha256 = digest.sha256;
  nf.size_bytes = digest.size_bytes;
  nf.original_name = options.original_name.empty() ? path : options.original_name;
  nf.received_by = options.received_by;
  storage::FileStore files(db);
  IngestResult result;
  if (auto existing = files.findIngested(digest.sha256)) {
    result.outcome = IngestOutcome::kAlreadyIngested;
    result.file = *existing;
    return result;
  }
  try {
    {
      unsigned char magic[2] = {0, 0};
      std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
      const bool gz = f && std::fread(magic, 1, 2, f.get()) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
      requireLineStructure(path, gz, nf.original_name);
    }
    const ingest::DetectedFormat fmt = ingest::detectFormat(path);
    nf.format = ingest::fileFormatName(fmt.format);
    nf.format_version = fmt.version;
    nf.format_description = fmt.describe();
    nf.gzip_input = fmt.gzip;
    const std::int64_t id = db.transaction([&] {
      // Checked again under the write lock: a concurrent ingest of the same bytes may have committed.
      if (auto existing = files.findIngested(digest.sha256)) throw AlreadyIngested{existing->id};
      Context cx(db, path, nf, options);
      Loaded loaded;
      load(cx, fmt, loaded);
      storage::IngestCompletion c;
      archiveFile(db, cx.file_id, path, fmt.gzip, options.archive_gzip_level, c);
      c.record_count = loaded.records;
      c.first_time_gps = loaded.first;
      c.last_time_gps = loaded.last;
      c.counts = std::move(loaded.counts);
      files.completeIngested(cx.file_id, c);
      return cx.file_id;
    });
    result.outcome = IngestOutcome::kIngested;
    result.file = *files.get(id);
    return result;
  } catch (const AlreadyIngested& a) {
    result.outcome = IngestOutcome::kAlreadyIngested;
    result.file = *files.get(a.id);
    return result;
  } catch (const Error& e) {
    // Storage failures are not the file's fault and cannot be recorded
    // reliably (the disk is full, the lock is held): nothing was committed.
    if (e.code() == ErrorCode::kDatabase) throw;
    // Readers name the path they opened; an upload's path is a spool file,
    // the user knows the original name.
    ErrorContext ctx = e.context();
    if (ctx.file.empty() || ctx.file == path) ctx.file = nf.original_name;
    const Error named(e.code(), e.message(), ctx);
    const std::int64_t id = db.transaction([&] { return files.recordFailure(nf, named); });
    result.outcome = IngestOutcome::kFailed;
    result.file = *files.get(id);
    result.error = named;
    return result;
  }
}

}  // namespace ogns::api
