#include "ingest/rinex_nav_writer.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "ingest/rinex_header_line.h"

namespace ogns::ingest {
namespace {

using rinex::headerLine;
using rinex::pad;

void d19(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%19.12E", v);
  s += buf;
}

}  // namespace

std::string formatRinexNavRecord(const GpsEphemeris& e) {
  if (e.sat.system != GnssSystem::kGps) {
    throw Error(ErrorCode::kInvalidArgument, "RINEX navigation writer: only GPS LNAV records are written",
                {.field = "satellite", .expected = "Gnn", .got = e.sat.toString()});
  }
  const Duration toc = e.toc.sinceGpsEpoch();
  if (toc.fraction() != 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "RINEX navigation writer: toc must be a whole second",
                {.field = "toc", .expected = "whole seconds", .got = e.toc.toIso8601(6)});
  }
  const CalendarTime c = e.toc.calendar(TimeScale::kGps);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s %4d %02d %02d %02d %02d %02d", e.sat.toString().c_str(), c.year, c.month, c.day,
                c.hour, c.minute, static_cast<int>(std::lround(c.second)));
  std::string s = buf;
  d19(s, e.af0_s);
  d19(s, e.af1_sps);
  d19(s, e.af2_sps2);
  s += '\n';
  auto orbit = [&s](double a, double b, double c2, double d) {
    s += "    ";
    d19(s, a);
    d19(s, b);
    d19(s, c2);
    d19(s, d);
    s += '\n';
  };
  orbit(e.iode, e.crs_m, e.delta_n_radps, e.m0_rad);
  orbit(e.cuc_rad, e.e, e.cus_rad, e.sqrt_a);
  orbit(e.toe_sow, e.cic_rad, e.omega0_rad, e.cis_rad);
  orbit(e.i0_rad, e.crc_m, e.omega_rad, e.omega_dot_radps);
  orbit(e.idot_radps, e.l2_codes, e.week, e.l2p_flag);
  orbit(e.ura_m, e.health, e.tgd_s, e.iodc);
  // Transmission time in seconds of the record's week.
  double ttm = 0.999999999999e9;
  if (e.has_transmission_time) {
    const Instant week_start = Instant::fromGpsWeekTow(e.week, 0.0);
    ttm = (e.transmission_time - week_start).toSeconds();
  }
  s += "    ";
  d19(s, ttm);
  d19(s, e.fit_interval_h);
  s += '\n';
  return s;
}

void writeRinexNav(std::ostream& out, const NavHeader& h, std::span<const GpsEphemeris> records, const NavWriteInfo& info) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%9.2f           N: GNSS NAV DATA    G: GPS", 3.04);
  out << headerLine(buf, "RINEX VERSION / TYPE");
  out << headerLine(pad(info.program, 20) + pad(info.run_by, 20) + pad(info.date, 20), "PGM / RUN BY / DATE");
  for (const std::string& cm : info.comments)
    for (std::size_t p = 0; p < cm.size() || (p == 0 && cm.empty()); p += 60) {
      out << headerLine(cm.substr(p, 60), "COMMENT");
      if (cm.empty()) break;
    }
  if (h.gps_klobuchar) {
    const KlobucharCoefficients& k = *h.gps_klobuchar;
    std::snprintf(buf, sizeof buf, "GPSA %12.4E%12.4E%12.4E%12.4E", k.alpha[0], k.alpha[1], k.alpha[2], k.alpha[3]);
    out << headerLine(buf, "IONOSPHERIC CORR");
    std::snprintf(buf, sizeof buf, "GPSB %12.4E%12.4E%12.4E%12.4E", k.beta[0], k.beta[1], k.beta[2], k.beta[3]);
    out << headerLine(buf, "IONOSPHERIC CORR");
  }
  for (const TimeSystemCorrection& tc : h.time_corrections) {
    if (tc.has_epoch || tc.type.size() != 4) continue;  // RINEX 4 STO records have no RINEX 3 header form
    std::snprintf(buf, sizeof buf, "%s %17.10E%16.9E%7d%5d %s %2s", tc.type.c_str(), tc.a0_s, tc.a1_sps,
                  static_cast<int>(std::lround(tc.ref_tow_s)), tc.ref_week, pad(tc.source, 5).c_str(), tc.utc_id.c_str());
    out << headerLine(buf, "TIME SYSTEM CORR");
  }
  if (h.leap_seconds) {
    const LeapSecondsInfo& ls = *h.leap_seconds;
    if (ls.has_future)
      std::snprintf(buf, sizeof buf, "%6d%6d%6d%6d%-3s", ls.current_s, ls.future_s, ls.week, ls.day, ls.system.c_str());
    else
      std::snprintf(buf, sizeof buf, "%6d%18s%-3s", ls.current_s, "", ls.system.c_str());
    out << headerLine(buf, "LEAP SECONDS");
  }
  out << headerLine("", "END OF HEADER");
  for (const GpsEphemeris& e : records) out << formatRinexNavRecord(e);
}

}  // namespace ogns::ingest
