#include "server/flyby_inputs.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "api/omm_json.h"
#include "core/error.h"
#include "core/flyby/target_list.h"
#include "core/gnss/satellite_id.h"
#include "ingest/common/line_source.h"
#include "ingest/format_detect.h"
#include "ingest/grace_l1b_reader.h"
#include "ingest/omm.h"
#include "ingest/sp3.h"
#include "ingest/tle.h"
#include "ingest/truth_csv_reader.h"

namespace ogns::server::flyby {

std::string readTextFile(const std::string& path) {
  auto src = ingest::TextLineSource::openFile(path);  // plain or .gz
  std::string text;
  std::string_view line;
  while (src->next(line)) {
    text.append(line);
    text.push_back('\n');
  }
  return text;
}

std::vector<sgp4::MeanElements> readElementSets(const std::string& path) {
  const std::string text = readTextFile(path);
  const ingest::ElementFormat fmt = ingest::detectElementFormat(std::string_view(text).substr(0, 4096));
  std::vector<sgp4::MeanElements> out;
  auto take = [&](std::vector<ingest::OmmRecord>&& recs) {
    for (auto& r : recs) out.push_back(std::move(r.elements));
  };
  switch (fmt) {
    case ingest::ElementFormat::kTle:
      for (auto& r : ingest::readTleText(path, text)) out.push_back(std::move(r.elements));
      break;
    case ingest::ElementFormat::kOmmKvn: {
      auto src = ingest::TextLineSource::fromMemory(path, text);
      take(ingest::readOmmKvn(*src));
      break;
    }
    case ingest::ElementFormat::kOmmCsv: {
      auto src = ingest::TextLineSource::fromMemory(path, text);
      take(ingest::readOmmCsv(*src));
      break;
    }
    case ingest::ElementFormat::kOmmXml: take(ingest::readOmmXml(path, text)); break;
    case ingest::ElementFormat::kOmmJson: take(api::readOmmJson(path, text)); break;
  }
  if (out.empty()) {
    throw Error(ErrorCode::kUnprocessable, "no element sets in the file",
                {.file = path, .expected = "TLE (2- or 3-line) or OMM (KVN, XML, CSV, JSON) element sets"});
  }
  return out;
}

std::vector<Target> readTargets(const std::string& path, double mask_deg) {
  return parseTargetList(readTextFile(path), path, mask_deg * std::numbers::pi / 180.0);
}

Target parseTargetArgument(const std::string& text, double mask_deg) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    throw Error(ErrorCode::kInvalidArgument, "a --target is Name:lat,lon[,height] in degrees (and metres)",
                {.field = "target", .expected = "e.g. Halifax:44.6488,-63.5752", .got = text});
  }
  // Reuse the list parser: "name,lat,lon[,height]".
  std::string row = text.substr(0, colon) + "," + text.substr(colon + 1);
  std::vector<Target> t = parseTargetList(row, "--target", mask_deg * std::numbers::pi / 180.0);
  return t.front();
}

std::unique_ptr<SampledEphemeris> readOrbitFile(const std::string& path, const std::string& sat) {
  const ingest::DetectedFormat f = ingest::detectFormat(path);
  std::vector<TimedStateItrf> samples;
  std::string name;
  double interval = 0.0;
  if (f.format == ingest::FileFormat::kSp3) {
    const ingest::Sp3File sp3 = ingest::readSp3File(path);
    const std::vector<SatelliteId> sats = sp3.orbit.satellites();
    SatelliteId pick{};
    bool found = false;
    if (!sat.empty()) {
      if (!SatelliteId::parse(sat, &pick)) {
        throw Error(ErrorCode::kInvalidArgument, "bad SP3 satellite id (e.g. L09 for GRACE-A in JPL's SP3)",
                    {.file = path, .field = "sp3-sat", .got = sat});
      }
      found = std::find(sats.begin(), sats.end(), pick) != sats.end();
    } else {
      for (const SatelliteId& s : sats) {
        if (s.system == GnssSystem::kLeo || sats.size() == 1) {
          pick = s;
          found = true;
          break;
        }
      }
    }
    if (!found) {
      throw Error(ErrorCode::kUnprocessable,
                  sat.empty() ? "the SP3 file holds no LEO satellite: name one with --sp3-sat"
                              : "the SP3 file does not hold satellite " + sat,
                  {.file = path, .field = "sp3-sat", .expected = "a satellite of the file", .got = sat});
    }
    samples = sp3.orbit.samples(pick);
    interval = sp3.orbit.nominalInterval(pick);
    name = path + " " + pick.toString();
  } else if (f.format == ingest::FileFormat::kTruthCsv) {
    samples = ingest::readTruthCsv(path);
    interval = smallestSpacing(samples);
    name = path;
  } else if (f.format == ingest::FileFormat::kGraceGnv1b) {
    samples = ingest::gnv1bToItrf(ingest::readGnv1b(path));
    interval = smallestSpacing(samples);
    name = path;
  } else {
    throw Error(ErrorCode::kUnprocessable, "the orbit file is " + f.describe() + ", not SP3, GNV1B or a truth CSV",
                {.file = path, .expected = "SP3, GRACE GNV1B or d/m/yyyy,hh:mm:ss,X,Y,Z,Vx,Vy,Vz CSV",
                 .got = f.describe()});
  }
  return std::make_unique<SampledEphemeris>(std::move(samples), name, OrbitInterpolationOptions{}, interval);
}

FixFile readSpsFixes(const std::string& path, bool keep_unvalidated) {
  auto src = ingest::TextLineSource::openFile(path);
  FixFile out;
  std::string_view line;
  std::vector<std::string> cols;
  auto split = [](std::string_view l) {
    std::vector<std::pair<std::string_view, int>> f;  // field, 1-based column
    std::size_t a = 0;
    for (;;) {
      const std::size_t c = l.find(',', a);
      f.emplace_back(l.substr(a, c == std::string_view::npos ? l.npos : c - a), static_cast<int>(a) + 1);
      if (c == std::string_view::npos) break;
      a = c + 1;
    }
    return f;
  };
  int iw = -1, it = -1, ix = -1, ivx = -1, iq = -1;
  while (src->next(line)) {
    if (line.empty() || line.front() == '#') continue;
    const auto f = split(line);
    if (cols.empty()) {
      for (const auto& [name, col] : f) cols.emplace_back(name);
      auto find = [&](const char* n) {
        const auto p = std::find(cols.begin(), cols.end(), n);
        return p == cols.end() ? -1 : static_cast<int>(p - cols.begin());
      };
      iw = find("gps_week");
      it = find("gps_tow_s");
      ix = find("x_m");
      ivx = find("vx_mps");
      iq = find("quality");
      if (iw < 0 || it < 0 || ix < 0 || find("y_m") != ix + 1 || find("z_m") != ix + 2) {
        ingest::throwParse(*src, 1, "header", "not an ogns sps solution CSV",
                           "a header line with gps_week,gps_tow_s,x_m,y_m,z_m,...", line.substr(0, 60));
      }
      continue;
    }
    ++out.rows;
    if (f.size() != cols.size()) {
      ingest::throwParse(*src, 1, "columns", "row has a different number of fields than the header",
                         std::to_string(cols.size()) + " fields", std::to_string(f.size()) + " fields");
    }
    auto num = [&](int k, const char* field) {
      const auto [text, col] = f[static_cast<std::size_t>(k)];
      double v = 0.0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
        ingest::throwParse(*src, col, field, "not a number", "a decimal number", text);
      }
      return v;
    };
    if (f[static_cast<std::size_t>(ix)].first.empty()) {
      ++out.without_position;
      continue;
    }
    if (iq >= 0 && !keep_unvalidated) {
      const std::string_view q = f[static_cast<std::size_t>(iq)].first;
      if (q == "raim_failed" || q == "no_solution") {
        ++out.rejected_quality;
        continue;
      }
    }
    PositionFix p;
    p.t = Instant::fromGpsWeekTow(static_cast<int>(num(iw, "gps_week")), num(it, "gps_tow_s"));
    p.r_itrf_m = Eigen::Vector3d(num(ix, "x_m"), num(ix + 1, "y_m"), num(ix + 2, "z_m"));
    if (ivx >= 0 && !f[static_cast<std::size_t>(ivx)].first.empty()) {
      p.v_itrf_mps = Eigen::Vector3d(num(ivx, "vx_mps"), num(ivx + 1, "vy_mps"), num(ivx + 2, "vz_mps"));
    }
    if (!out.fixes.empty() && !(out.fixes.back().t < p.t)) {
      ingest::throwParse(*src, f[static_cast<std::size_t>(it)].second, "gps_tow_s", "fix times must increase",
                         "a time after the previous row", f[static_cast<std::size_t>(it)].first);
    }
    out.fixes.push_back(p);
  }
  if (cols.empty()) {
    throw Error(ErrorCode::kParse, "empty solution file", {.file = path, .expected = "an ogns sps solution CSV"});
  }
  return out;
}

Instant parseTimeArgument(const std::string& text, const std::string& option) {
  std::string s = text;
  while (!s.empty() && s.back() == ' ') s.pop_back();
  const bool gps = s.size() > 4 && s.compare(s.size() - 4, 4, "GPST") == 0;
  try {
    if (!gps) return Instant::parseIso8601(s);
    s.resize(s.size() - 4);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    // Read the calendar fields with the ISO parser (as if UTC), then take them as GPS.
    const CalendarTime c = Instant::parseIso8601(s + "Z").utc();
    return Instant::fromCalendar(c, TimeScale::kGps);
  } catch (const Error& e) {
    throw Error(ErrorCode::kInvalidArgument, "cannot read the time of " + option + ": " + e.message(),
                {.field = option,
                 .expected = "ISO 8601 UTC like 2007-03-21T00:00:00Z, or a GPS reading like 2007-03-21T00:00:00 GPST",
                 .got = text});
  }
}

}  // namespace ogns::server::flyby
