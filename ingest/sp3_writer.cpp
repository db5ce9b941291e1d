#include "ingest/sp3_writer.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace ogns::ingest {
namespace {

constexpr double kBadClock = 999999.999999;

// Calendar fields of t on the GPS scale with the seconds rounded to
// `decimals` first (so a second never prints as 60.000...).
CalendarTime gpsCalendar(const Instant& t, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const Duration d = t.sinceGpsEpoch();
  const double frac = std::round(d.fraction() * scale) / scale;
  const Instant r = Instant::fromGpsSinceEpoch(Duration::fromParts(d.wholeSeconds(), frac));
  return r.calendar(TimeScale::kGps);
}

std::string fixed(std::string s, std::size_t width) {
  s.resize(width, ' ');
  return s;
}

}  // namespace

Sp3Writer::Sp3Writer(std::ostream& out, Sp3WriteHeader h) : out_(out), h_(std::move(h)) {
  auto bad = [](const char* field, const std::string& expected, const std::string& got) {
    throw Error(ErrorCode::kInvalidArgument, std::string("SP3 writer: bad ") + field,
                {.field = field, .expected = expected, .got = got});
  };
  if (h_.satellites.empty() || h_.satellites.size() > 85)
    bad("satellites", "1..85 satellites (five '+' lines of SP3-c)", std::to_string(h_.satellites.size()));
  if (h_.epochs < 1 || h_.epochs > 9'999'999) bad("epochs", "1..9999999", std::to_string(h_.epochs));
  if (!(h_.interval_s > 0.0) || h_.interval_s >= 100000.0) bad("interval", "0 < interval < 100000 s", std::to_string(h_.interval_s));
  if (!h_.accuracy_exponents.empty() && h_.accuracy_exponents.size() != h_.satellites.size())
    bad("accuracy_exponents", "one per satellite", std::to_string(h_.accuracy_exponents.size()));
  char buf[160];
  const CalendarTime c = gpsCalendar(h_.start, 8);
  std::snprintf(buf, sizeof buf, "#c%c%4d %2d %2d %2d %2d %11.8f %7d %s %s %s %s", h_.velocities ? 'V' : 'P', c.year,
                c.month, c.day, c.hour, c.minute, c.second, h_.epochs, fixed(h_.data_used, 5).c_str(),
                fixed(h_.coordinate_system, 5).c_str(), fixed(h_.orbit_type, 3).c_str(), fixed(h_.agency, 4).c_str());
  out_ << buf << '\n';
  const GpsWeekTow wt = h_.start.gpsWeekTow();
  const double mjd = h_.start.mjd(TimeScale::kGps);
  const double mjd_whole = std::floor(mjd);
  std::snprintf(buf, sizeof buf, "## %4d %15.8f %14.8f %5d %15.13f", wt.week, wt.tow, h_.interval_s,
                static_cast<int>(mjd_whole), mjd - mjd_whole);
  out_ << buf << '\n';
  const std::size_t n = h_.satellites.size();
  for (int line = 0; line < 5; ++line) {
    std::string s = line == 0 ? (std::snprintf(buf, sizeof buf, "+  %3zu   ", n), std::string(buf)) : std::string("+        ");
    for (std::size_t k = 0; k < 17; ++k) {
      const std::size_t i = static_cast<std::size_t>(line) * 17 + k;
      s += i < n ? h_.satellites[i].toString() : std::string("  0");
    }
    out_ << s << '\n';
  }
  for (int line = 0; line < 5; ++line) {
    std::string s = "++       ";
    for (std::size_t k = 0; k < 17; ++k) {
      const std::size_t i = static_cast<std::size_t>(line) * 17 + k;
      const int acc = i < n && !h_.accuracy_exponents.empty() ? h_.accuracy_exponents[i] : 0;
      std::snprintf(buf, sizeof buf, "%3d", acc);
      s += buf;
    }
    out_ << s << '\n';
  }
  std::snprintf(buf, sizeof buf, "%%c %c  cc GPS ccc cccc cccc cccc cccc ccccc ccccc ccccc ccccc", h_.file_type);
  out_ << buf << '\n';
  out_ << "%c cc cc ccc ccc cccc cccc cccc cccc ccccc ccccc ccccc ccccc\n";
  out_ << "%f  1.2500000  1.025000000  0.00000000000  0.000000000000000\n";
  out_ << "%f  0.0000000  0.000000000  0.00000000000  0.000000000000000\n";
  out_ << "%i    0    0    0    0      0      0      0      0         0\n";
  out_ << "%i    0    0    0    0      0      0      0      0         0\n";
  int comments = 0;
  for (const std::string& text : h_.comments) {
    for (std::size_t p = 0; p < text.size() || (p == 0 && text.empty()); p += 77) {
      out_ << "/* " << text.substr(p, 77) << '\n';
      ++comments;
      if (text.empty()) break;
    }
  }
  for (; comments < 4; ++comments) out_ << "/*\n";
}

void Sp3Writer::epoch(const Instant& t, std::span<const Sp3WriteRecord> records) {
  if (finished_) throw Error(ErrorCode::kInvalidArgument, "SP3 writer: epoch after finish()");
  if (written_ >= h_.epochs) {
    throw Error(ErrorCode::kInvalidArgument, "SP3 writer: more epochs than the header announces",
                {.field = "epochs", .expected = std::to_string(h_.epochs), .got = std::to_string(written_ + 1)});
  }
  if (has_last_ && !(t > last_)) {
    throw Error(ErrorCode::kInvalidArgument, "SP3 writer: epochs must increase",
                {.field = "epoch", .expected = "> " + last_.toIso8601(3), .got = t.toIso8601(3)});
  }
  has_last_ = true;
  last_ = t;
  char buf[160];
  const CalendarTime c = gpsCalendar(t, 8);
  std::snprintf(buf, sizeof buf, "*  %4d %2d %2d %2d %2d %11.8f", c.year, c.month, c.day, c.hour, c.minute, c.second);
  out_ << buf << '\n';
  for (const SatelliteId& sat : h_.satellites) {
    for (const Sp3WriteRecord& r : records) {
      if (!(r.sat == sat)) continue;
      const double clk = r.clock_s ? *r.clock_s * 1e6 : kBadClock;
      std::snprintf(buf, sizeof buf, "P%s%14.6f%14.6f%14.6f%14.6f", sat.toString().c_str(), r.r_m.x() * 1e-3,
                    r.r_m.y() * 1e-3, r.r_m.z() * 1e-3, std::abs(clk) >= kBadClock ? kBadClock : clk);
      out_ << buf << '\n';
      if (h_.velocities) {
        const double rate = r.clock_rate_sps ? *r.clock_rate_sps * 1e10 : kBadClock;  // 1e-4 us/s
        std::snprintf(buf, sizeof buf, "V%s%14.6f%14.6f%14.6f%14.6f", sat.toString().c_str(), r.v_mps.x() * 10.0,
                      r.v_mps.y() * 10.0, r.v_mps.z() * 10.0, std::abs(rate) >= kBadClock ? kBadClock : rate);
        out_ << buf << '\n';
      }
    }
  }
  ++written_;
}

void Sp3Writer::finish() {
  if (finished_) return;
  if (written_ != h_.epochs) {
    throw Error(ErrorCode::kInvalidArgument, "SP3 writer: fewer epochs written than the header announces",
                {.field = "epochs", .expected = std::to_string(h_.epochs), .got = std::to_string(written_)});
  }
  out_ << "EOF\n";
  finished_ = true;
}

}  // namespace ogns::ingest
