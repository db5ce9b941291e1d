#include "ingest/rinex_obs_writer.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "ingest/rinex_header_line.h"

namespace ogns::ingest {
namespace {

using rinex::headerLine;
using rinex::pad;

CalendarTime gpsCalendar(const Instant& t, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const Duration d = t.sinceGpsEpoch();
  const double frac = std::round(d.fraction() * scale) / scale;
  return Instant::fromGpsSinceEpoch(Duration::fromParts(d.wholeSeconds(), frac)).calendar(TimeScale::kGps);
}

const char* timeSystemCode(ObsTimeSystem ts) {
  switch (ts) {
    case ObsTimeSystem::kGps: return "GPS";
    case ObsTimeSystem::kGlonass: return "GLO";
    case ObsTimeSystem::kGalileo: return "GAL";
    case ObsTimeSystem::kBeidou: return "BDT";
    case ObsTimeSystem::kQzss: return "QZS";
    case ObsTimeSystem::kIrnss: return "IRN";
    case ObsTimeSystem::kUtc: return "UTC";
  }
  return "GPS";
}

std::string timeLine(const Instant& t, ObsTimeSystem ts) {
  if (ts != ObsTimeSystem::kGps) {
    throw Error(ErrorCode::kNotImplemented, "RINEX observation writer: only the GPS time system is written",
                {.field = "time system", .expected = "GPS", .got = timeSystemCode(ts)});
  }
  const CalendarTime c = gpsCalendar(t, 7);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%6d%6d%6d%6d%6d%13.7f     %s", c.year, c.month, c.day, c.hour, c.minute, c.second,
                timeSystemCode(ts));
  return buf;
}

}  // namespace

RinexObsWriter::RinexObsWriter(std::ostream& out, const ObservationHeader& header) : out_(out), h_(header) {
  if (h_.types.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: the header lists no observation types",
                {.field = "SYS / # / OBS TYPES", .expected = "at least one system with types"});
  }
  if (!h_.time_of_first_obs) {
    throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: TIME OF FIRST OBS is required",
                {.field = "TIME OF FIRST OBS"});
  }
  const char sys = h_.types.size() == 1 ? static_cast<char>(h_.types.front().system) : 'M';
  char buf[160];
  std::snprintf(buf, sizeof buf, "%9.2f           OBSERVATION DATA    %c", 3.04, sys);
  out_ << headerLine(buf, "RINEX VERSION / TYPE");
  out_ << headerLine(pad(h_.program, 20) + pad(h_.run_by, 20) + pad(h_.date, 20), "PGM / RUN BY / DATE");
  for (const std::string& cm : h_.comments)
    for (std::size_t p = 0; p < cm.size() || (p == 0 && cm.empty()); p += 60) {
      out_ << headerLine(cm.substr(p, 60), "COMMENT");
      if (cm.empty()) break;
    }
  out_ << headerLine(h_.marker_name, "MARKER NAME");
  if (!h_.marker_number.empty()) out_ << headerLine(pad(h_.marker_number, 20), "MARKER NUMBER");
  if (!h_.marker_type.empty()) out_ << headerLine(pad(h_.marker_type, 20), "MARKER TYPE");
  out_ << headerLine(pad(h_.observer, 20) + pad(h_.agency, 40), "OBSERVER / AGENCY");
  out_ << headerLine(pad(h_.receiver_number, 20) + pad(h_.receiver_type, 20) + pad(h_.receiver_version, 20),
                     "REC # / TYPE / VERS");
  out_ << headerLine(pad(h_.antenna_number, 20) + pad(h_.antenna_type, 20), "ANT # / TYPE");
  const Eigen::Vector3d xyz = h_.approx_position_itrf_m.value_or(Eigen::Vector3d::Zero());
  std::snprintf(buf, sizeof buf, "%14.4f%14.4f%14.4f", xyz.x(), xyz.y(), xyz.z());
  out_ << headerLine(buf, "APPROX POSITION XYZ");
  std::snprintf(buf, sizeof buf, "%14.4f%14.4f%14.4f", h_.antenna_delta_hen_m.x(), h_.antenna_delta_hen_m.y(),
                h_.antenna_delta_hen_m.z());
  out_ << headerLine(buf, "ANTENNA: DELTA H/E/N");
  bool has_snr = false;
  for (const ObsTypeList& tl : h_.types) {
    if (tl.codes.empty() || tl.codes.size() > 999) {
      throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: 1..999 types per system",
                  {.field = "SYS / # / OBS TYPES", .got = std::to_string(tl.codes.size())});
    }
    std::snprintf(buf, sizeof buf, "%c  %3zu", static_cast<char>(tl.system), tl.codes.size());
    std::string s = buf;
    for (std::size_t i = 0; i < tl.codes.size(); ++i) {
      if (i > 0 && i % 13 == 0) {
        out_ << headerLine(s, "SYS / # / OBS TYPES");
        s = "      ";
      }
      s += ' ' + tl.codes[i].toString();
      has_snr = has_snr || tl.codes[i].type == 'S';
    }
    out_ << headerLine(s, "SYS / # / OBS TYPES");
  }
  if (has_snr) out_ << headerLine(pad("DBHZ", 20), "SIGNAL STRENGTH UNIT");
  if (h_.interval_s) {
    std::snprintf(buf, sizeof buf, "%10.3f", *h_.interval_s);
    out_ << headerLine(buf, "INTERVAL");
  }
  out_ << headerLine(timeLine(*h_.time_of_first_obs, h_.time_system), "TIME OF FIRST OBS");
  if (h_.time_of_last_obs) out_ << headerLine(timeLine(*h_.time_of_last_obs, h_.time_system), "TIME OF LAST OBS");
  if (h_.rcv_clock_offset_applied) {
    std::snprintf(buf, sizeof buf, "%6d", *h_.rcv_clock_offset_applied ? 1 : 0);
    out_ << headerLine(buf, "RCV CLOCK OFFS APPL");
  }
  for (const ObsTypeList& tl : h_.types)
    for (const ObsCode& c : tl.codes)
      if (c.type == 'L') {
        std::snprintf(buf, sizeof buf, "%c %s %8.5f", static_cast<char>(tl.system), c.toString().c_str(), 0.0);
        out_ << headerLine(buf, "SYS / PHASE SHIFT");
      }
  if (h_.leap_seconds) {
    std::snprintf(buf, sizeof buf, "%6d", *h_.leap_seconds);
    out_ << headerLine(buf, "LEAP SECONDS");
  }
  out_ << headerLine("", "END OF HEADER");
}

void RinexObsWriter::write(const ObservationEpoch& ep) {
  if (!ep.hasObservations()) {
    throw Error(ErrorCode::kNotImplemented, "RINEX observation writer: only observation epochs (flags 0, 1) are written",
                {.field = "epoch flag", .expected = "0 or 1", .got = std::to_string(ep.flag)});
  }
  if (has_last_ && !(ep.t > last_)) {
    throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: epochs must increase",
                {.field = "epoch", .expected = "> " + last_.toIso8601(7), .got = ep.t.toIso8601(7)});
  }
  if (ep.size() > 999) {
    throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: at most 999 satellites per epoch",
                {.field = "epoch", .got = std::to_string(ep.size())});
  }
  has_last_ = true;
  last_ = ep.t;
  char buf[128];
  const CalendarTime c = gpsCalendar(ep.t, 7);
  int n = std::snprintf(buf, sizeof buf, "> %4d %02d %02d %02d %02d%11.7f  %1d%3zu", c.year, c.month, c.day, c.hour,
                        c.minute, c.second, ep.flag, ep.size());
  if (ep.rcv_clock_offset_s) std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "      %15.12f", *ep.rcv_clock_offset_s);
  out_ << buf << '\n';
  for (std::size_t i = 0; i < ep.size(); ++i) {
    const SatelliteId& sat = ep.satellites[i];
    const ObsTypeList* tl = h_.typesFor(sat.system);
    if (!tl) {
      throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: no observation types for this system",
                  {.field = "satellite", .expected = "a system of SYS / # / OBS TYPES", .got = sat.toString()});
    }
    line_ = sat.toString();
    const int ntypes = std::min(static_cast<int>(tl->codes.size()), ep.stride);
    for (int k = 0; k < ntypes; ++k) {
      const ObsValue& v = ep.at(i, k);
      if (!v.present()) {
        line_.append(16, ' ');
        continue;
      }
      if (!std::isfinite(v.value) || std::abs(v.value) >= 1e10 - 0.0005) {
        throw Error(ErrorCode::kInvalidArgument, "RINEX observation writer: value does not fit F14.3",
                    {.field = sat.toString() + " " + tl->codes[static_cast<std::size_t>(k)].toString(),
                     .expected = "|value| < 1e10", .got = std::to_string(v.value)});
      }
      std::snprintf(buf, sizeof buf, "%14.3f", v.value);
      line_ += buf;
      line_ += v.lli > 0 ? static_cast<char>('0' + std::min<int>(v.lli, 9)) : ' ';
      line_ += v.ssi > 0 ? static_cast<char>('0' + std::min<int>(v.ssi, 9)) : ' ';
    }
    while (!line_.empty() && line_.back() == ' ') line_.pop_back();
    out_ << line_ << '\n';
  }
  ++epochs_;
}

}  // namespace ogns::ingest
