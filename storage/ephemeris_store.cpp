#include "storage/ephemeris_store.h"

#include <algorithm>
#include <optional>

#include "core/error.h"
#include "storage/queries.h"
#include "storage/span_limits.h"

namespace ogns::storage {

namespace {

// Columns 0..33 of queries::kEphemeridesValidInWindow (file_id first).
GpsEphemeris readEphemeris(const Statement& q, int c0) {
  GpsEphemeris e;
  int c = c0;
  e.sat = SatelliteId{GnssSystem::kGps, static_cast<int>(q.int64(c++))};
  e.toe = Instant::fromGpsSeconds(q.real(c++));
  e.iode = static_cast<int>(q.int64(c++));
  e.toc = Instant::fromGpsSeconds(q.real(c++));
  e.af0_s = q.real(c++);
  e.af1_sps = q.real(c++);
  e.af2_sps2 = q.real(c++);
  e.iodc = static_cast<int>(q.int64(c++));
  e.tgd_s = q.real(c++);
  e.ura_m = q.real(c++);
  e.health = static_cast<int>(q.int64(c++));
  e.week = static_cast<int>(q.int64(c++));
  e.l2_codes = static_cast<int>(q.int64(c++));
  e.l2p_flag = static_cast<int>(q.int64(c++));
  e.toe_sow = q.real(c++);
  e.sqrt_a = q.real(c++);
  e.e = q.real(c++);
  e.m0_rad = q.real(c++);
  e.delta_n_radps = q.real(c++);
  e.omega0_rad = q.real(c++);
  e.i0_rad = q.real(c++);
  e.omega_rad = q.real(c++);
  e.omega_dot_radps = q.real(c++);
  e.idot_radps = q.real(c++);
  e.cuc_rad = q.real(c++);
  e.cus_rad = q.real(c++);
  e.crc_m = q.real(c++);
  e.crs_m = q.real(c++);
  e.cic_rad = q.real(c++);
  e.cis_rad = q.real(c++);
  if (q.isNull(c)) {
    e.has_transmission_time = false;
  } else {
    e.has_transmission_time = true;
    e.transmission_time = Instant::fromGpsSeconds(q.real(c));
  }
  ++c;
  e.fit_interval_h = q.real(c++);
  e.source_line = q.int64(c++);
  return e;
}

bool sameContent(const GpsEphemeris& a, const GpsEphemeris& b) {
  return a.toc == b.toc && a.af0_s == b.af0_s && a.af1_sps == b.af1_sps && a.af2_sps2 == b.af2_sps2 &&
         a.sqrt_a == b.sqrt_a && a.e == b.e && a.m0_rad == b.m0_rad && a.delta_n_radps == b.delta_n_radps &&
         a.omega0_rad == b.omega0_rad && a.i0_rad == b.i0_rad && a.omega_rad == b.omega_rad &&
         a.omega_dot_radps == b.omega_dot_radps && a.idot_radps == b.idot_radps && a.cuc_rad == b.cuc_rad &&
         a.cus_rad == b.cus_rad && a.crc_m == b.crc_m && a.crs_m == b.crs_m && a.cic_rad == b.cic_rad &&
         a.cis_rad == b.cis_rad && a.tgd_s == b.tgd_s && a.iodc == b.iodc && a.health == b.health;
}

}  // namespace

bool EphemerisStore::insert(std::int64_t file_id, const GpsEphemeris& e) {
  if (e.sat.system != GnssSystem::kGps) {
    throw Error(ErrorCode::kInvalidArgument, "only GPS LNAV records are stored", {.got = e.sat.toString()});
  }
  ++counts_.offered;
  if (!insert_.prepared()) {
    insert_ = db_.prepare(
        "INSERT INTO gps_ephemerides(file_id, prn, toe_gps, iode, toc_gps, valid_from_gps, valid_to_gps, af0_s, "
        "af1_sps, af2_sps2, iodc, tgd_s, ura_m, health, week, l2_codes, l2p_flag, toe_sow, sqrt_a, e, m0_rad, "
        "delta_n_radps, omega0_rad, i0_rad, omega_rad, omega_dot_radps, idot_radps, cuc_rad, cus_rad, crc_m, crs_m, "
        "cic_rad, cis_rad, transmission_gps, fit_interval_h, source_line) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
        "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
        "ON CONFLICT(prn, toe_gps, iode) DO NOTHING");
  }
  const double half_fit = 0.5 * e.fitIntervalSeconds();
  const double toe = e.toe.gpsSeconds();
  insert_.reset();
  // Parameters in column order; the counter lives in the lambda, not in the arguments.
  int c = 0;
  auto b = [&](auto v) { insert_.bind(++c, v); };
  b(file_id), b(e.sat.prn), b(toe), b(e.iode), b(e.toc.gpsSeconds()), b(toe - half_fit), b(toe + half_fit);
  b(e.af0_s), b(e.af1_sps), b(e.af2_sps2), b(e.iodc), b(e.tgd_s), b(e.ura_m), b(e.health), b(e.week);
  b(e.l2_codes), b(e.l2p_flag), b(e.toe_sow), b(e.sqrt_a), b(e.e), b(e.m0_rad), b(e.delta_n_radps);
  b(e.omega0_rad), b(e.i0_rad), b(e.omega_rad), b(e.omega_dot_radps), b(e.idot_radps), b(e.cuc_rad);
  b(e.cus_rad), b(e.crc_m), b(e.crs_m), b(e.cic_rad), b(e.cis_rad);
  b(e.has_transmission_time ? std::optional<double>(e.transmission_time.gpsSeconds()) : std::nullopt);
  b(e.fit_interval_h), b(e.source_line);
  insert_.run();
  if (db_.changes() == 1) {
    ++counts_.inserted;
    max_span_s_ = std::max(max_span_s_, 2.0 * half_fit);
    return true;
  }
  ++counts_.duplicates;
  if (!held_.prepared()) {
    held_ = db_.prepare(
        "SELECT prn, toe_gps, iode, toc_gps, af0_s, af1_sps, af2_sps2, iodc, tgd_s, ura_m, health, week, l2_codes, "
        "l2p_flag, toe_sow, sqrt_a, e, m0_rad, delta_n_radps, omega0_rad, i0_rad, omega_rad, omega_dot_radps, "
        "idot_radps, cuc_rad, cus_rad, crc_m, crs_m, cic_rad, cis_rad, transmission_gps, fit_interval_h, "
        "source_line FROM gps_ephemerides WHERE prn = ? AND toe_gps = ? AND iode = ?");
  }
  held_.reset();
  held_.bind(1, e.sat.prn).bind(2, toe).bind(3, e.iode);
  if (held_.step() && !sameContent(readEphemeris(held_, 0), e)) ++counts_.conflicting_duplicates;
  held_.reset();
  return false;
}

void EphemerisStore::finishFile() {
  if (max_span_s_ > 0) raiseSpanLimit(db_, kSpanGpsEphemerides, max_span_s_);
}

void EphemerisStore::setNavInfo(std::int64_t file_id, const NavHeader& header,
                                const std::optional<KlobucharCoefficients>& k) {
  Statement q = db_.prepare(
      "INSERT INTO nav_file_info(file_id, leap_seconds, klobuchar_alpha0, klobuchar_alpha1, klobuchar_alpha2, "
      "klobuchar_alpha3, klobuchar_beta0, klobuchar_beta1, klobuchar_beta2, klobuchar_beta3) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  q.bind(1, file_id);
  if (header.leap_seconds) q.bind(2, header.leap_seconds->current_s); else q.bindNull(2);
  for (int i = 0; i < 4; ++i) {
    if (k) {
      q.bind(3 + i, k->alpha[static_cast<std::size_t>(i)]).bind(7 + i, k->beta[static_cast<std::size_t>(i)]);
    } else {
      q.bindNull(3 + i).bindNull(7 + i);
    }
  }
  q.run();
}

std::vector<StoredEphemeris> EphemerisStore::validInWindow(const Instant& t0, const Instant& t1) const {
  Statement q = db_.prepare(queries::kEphemeridesValidInWindow);
  q.bind(1, t0.gpsSeconds()).bind(2, t1.gpsSeconds()).bind(3, spanLimit(db_, kSpanGpsEphemerides));
  std::vector<StoredEphemeris> out;
  while (q.step()) out.push_back({readEphemeris(q, 1), q.int64(0)});
  std::sort(out.begin(), out.end(), [](const StoredEphemeris& a, const StoredEphemeris& b) {
    if (a.eph.sat.prn != b.eph.sat.prn) return a.eph.sat.prn < b.eph.sat.prn;
    if (a.eph.toe != b.eph.toe) return a.eph.toe < b.eph.toe;
    return a.eph.iode < b.eph.iode;
  });
  return out;
}

std::vector<StoredEphemeris> EphemerisStore::validAt(const Instant& t) const { return validInWindow(t, t); }

BroadcastWindow EphemerisStore::loadWindow(const Instant& t0, const Instant& t1,
                                           const BroadcastStoreOptions& options) const {
  BroadcastWindow w{BroadcastEphemerisStore(options), {}, std::nullopt};
  for (const StoredEphemeris& s : validInWindow(t0, t1)) {
    w.store.add(s.eph);
    w.file_ids.insert(s.file_id);
  }
  w.klobuchar = klobucharOfFiles(w.file_ids);
  return w;
}

std::optional<KlobucharCoefficients> EphemerisStore::klobucharOfFiles(const std::set<std::int64_t>& file_ids) const {
  Statement q = db_.prepare(
      "SELECT klobuchar_alpha0, klobuchar_alpha1, klobuchar_alpha2, klobuchar_alpha3, klobuchar_beta0, "
      "klobuchar_beta1, klobuchar_beta2, klobuchar_beta3 FROM nav_file_info "
      "WHERE file_id = ? AND klobuchar_alpha0 IS NOT NULL");
  // The latest file (highest id) that has coefficients.
  for (auto it = file_ids.rbegin(); it != file_ids.rend(); ++it) {
    q.reset();
    q.bind(1, *it);
    if (q.step()) {
      KlobucharCoefficients k;
      for (int i = 0; i < 4; ++i) {
        k.alpha[static_cast<std::size_t>(i)] = q.real(i);
        k.beta[static_cast<std::size_t>(i)] = q.real(4 + i);
      }
      return k;
    }
  }
  return std::nullopt;
}

std::int64_t EphemerisStore::count() const {
  Statement q = db_.prepare("SELECT count(*) FROM gps_ephemerides");
  q.step();
  return q.int64(0);
}

}  // namespace ogns::storage
