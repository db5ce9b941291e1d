#include "core/flyby/target_list.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <set>

#include "core/error.h"

namespace ogns {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

struct Field {
  std::string_view text;  // trimmed
  int column = 1;         // 1-based column of the field's first character in the line
};

std::vector<Field> splitFields(std::string_view line) {
  std::vector<Field> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::string_view raw = line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    std::size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    out.push_back({trim(raw), static_cast<int>(start + lead) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::vector<Target> parseTargetList(std::string_view text, const std::string& source,
                                    double default_min_elevation_rad) {
  std::vector<Target> out;
  std::set<std::string> names;
  std::int64_t line_no = 0;
  std::size_t pos = 0;
  bool header_allowed = true;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<Field> f = splitFields(line);
    auto fail = [&](const Field& fld, const std::string& field, const std::string& msg, const std::string& expected) {
      throw Error(ErrorCode::kParse, msg,
                  {.file = source,
                   .line = line_no,
                   .column = fld.column,
                   .field = field,
                   .expected = expected,
                   .got = std::string(fld.text.substr(0, 40))});
    };
    if (header_allowed && f[0].text == "name") {  // the optional header row
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    if (f.size() < 3 || f.size() > 6) {
      fail(f[0], "columns", "a target line has name, lat_deg, lon_deg and up to three optional columns",
           "3 to 6 comma-separated fields");
    }
    auto number = [&](std::size_t k, const char* field, double lo, double hi, const char* unit) {
      const Field& fld = f[k];
      double v = 0.0;
      const auto r = std::from_chars(fld.text.data(), fld.text.data() + fld.text.size(), v);
      if (fld.text.empty() || r.ec != std::errc() || r.ptr != fld.text.data() + fld.text.size() || !std::isfinite(v)) {
        fail(fld, field, std::string("not a number: ") + field, std::string("a decimal number in ") + unit);
      }
      if (v < lo || v > hi) {
        fail(fld, field, std::string(field) + " out of range", shortest(lo) + " .. " + shortest(hi) + " " + unit);
      }
      return v;
    };
    Target tg;
    tg.name = std::string(f[0].text);
    if (tg.name.empty()) fail(f[0], "name", "target name is empty", "a non-empty name");
    if (!names.insert(tg.name).second) fail(f[0], "name", "duplicate target name", "a name not used before");
    const double lat = number(1, "lat_deg", -90.0, 90.0, "deg");
    double lon = number(2, "lon_deg", -180.0, 360.0, "deg");
    if (lon > 180.0) lon -= 360.0;
    double h = 0.0;
    if (f.size() > 3 && !f[3].text.empty()) h = number(3, "height_m", -1.0e4, 1.0e5, "m");
    tg.site = Geodetic::fromDegrees(lat, lon, h);
    tg.min_elevation_rad = default_min_elevation_rad;
    if (f.size() > 4 && !f[4].text.empty())
      tg.min_elevation_rad = number(4, "min_elevation_deg", 0.0, 90.0, "deg") * kDeg;
    if (f.size() > 5 && !f[5].text.empty()) {
      tg.min_sun_elevation_rad = number(5, "min_sun_elevation_deg", -90.0, 90.0, "deg") * kDeg;
    }
    out.push_back(std::move(tg));
  }
  if (out.empty()) {
    throw Error(ErrorCode::kParse, "the target list holds no target",
                {.file = source, .field = "targets", .expected = "at least one target line"});
  }
  return out;
}

std::string formatTargetList(const std::vector<Target>& targets) {
  std::string s = "name,lat_deg,lon_deg,height_m,min_elevation_deg,min_sun_elevation_deg\n";
  for (const Target& t : targets) {
    s += t.name + "," + shortest(t.site.latDeg()) + "," + shortest(t.site.lonDeg()) + "," + shortest(t.site.height_m) +
         "," + shortest(t.min_elevation_rad / kDeg) + ",";
    if (t.min_sun_elevation_rad) s += shortest(*t.min_sun_elevation_rad / kDeg);
    s += "\n";
  }
  return s;
}

}  // namespace ogns
