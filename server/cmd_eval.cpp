// `ogns eval`: the accuracy of a solution file against a truth orbit, the one
// way every accuracy figure of ogns is measured (core/eval/trajectory_error.h).
//
// Truth: SP3 (one satellite: --truth-sat, or the file's only / only LEO
// satellite), GRACE GNV1B, or the GRACE-B truth CSV, detected from the content.
// Solution: the CSV of `ogns sps` or an RTKLIB .pos file written with
// out-solformat=xyz and GPS time (week + seconds of week, or yyyy/mm/dd
// hh:mm:ss), so that ogns and its peer are evaluated by the same code.
// Both solution readers are strict: a malformed line is an error naming
// file:line:column and the field.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/eval/trajectory_error.h"
#include "core/gnss/gnss_time_system.h"
#include "ingest/common/line_source.h"
#include "ingest/format_detect.h"
#include "ingest/grace_l1b_reader.h"
#include "ingest/sp3.h"
#include "ingest/truth_csv_reader.h"
#include "server/command_registry.h"

namespace ogns::server {
namespace {

using json = nlohmann::ordered_json;

struct EvalFlags {
  std::string truth, solution, truth_sat, errors_out;
  double threshold_m = 30.0;
  double percentile = 99.95;
  int order = 9;
  bool json = false;
};

struct SolutionFile {
  std::string format;  // "ogns-sps-csv" or "rtklib-pos"
  std::vector<eval::SolutionSample> samples;
  std::vector<std::string> quality;  // per sample (ogns CSV); empty otherwise
};

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(b, i - b));
      b = i + 1;
    }
  }
  return out;
}

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

int columnOf(std::string_view line, std::string_view field) {
  const std::size_t p = line.find(field);
  return p == std::string_view::npos ? 1 : static_cast<int>(p) + 1;
}

double number(const ingest::LineSource& src, std::string_view line, std::string_view field, const char* name) {
  const std::string s(field);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
    ingest::throwParse(src, columnOf(line, field), name, "not a number", "a decimal number", field);
  }
  return v;
}

SolutionFile readOgnsCsv(ingest::LineSource& src, std::string_view first_header) {
  SolutionFile f;
  f.format = "ogns-sps-csv";
  const auto cols = split(first_header, ',');
  std::map<std::string, std::size_t, std::less<>> idx;
  for (std::size_t i = 0; i < cols.size(); ++i) idx[std::string(cols[i])] = i;
  for (const char* need : {"gps_week", "gps_tow_s", "x_m", "y_m", "z_m"}) {
    if (!idx.count(need)) ingest::throwParse(src, 1, "header", "column missing", need, first_header);
  }
  const auto col = [&](const char* n) -> std::ptrdiff_t {
    const auto it = idx.find(n);
    return it == idx.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
  };
  const std::ptrdiff_t cw = col("gps_week"), ct = col("gps_tow_s"), cx = col("x_m"), cy = col("y_m"), cz = col("z_m"),
                       cvx = col("vx_mps"), cvy = col("vy_mps"), cvz = col("vz_mps"), cq = col("quality");
  std::string_view line;
  while (src.next(line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto v = split(line, ',');
    if (v.size() != cols.size()) {
      ingest::throwParse(src, 1, "row", "wrong number of fields", std::to_string(cols.size()),
                         std::to_string(v.size()));
    }
    auto at = [&](std::ptrdiff_t c) { return v[static_cast<std::size_t>(c)]; };
    eval::SolutionSample s;
    const double week = number(src, line, at(cw), "gps_week");
    const double tow = number(src, line, at(ct), "gps_tow_s");
    s.t = Instant::fromGpsWeekTow(static_cast<int>(week), tow);
    if (!at(cx).empty()) {
      s.has_position = true;
      s.r_itrf_m = {number(src, line, at(cx), "x_m"), number(src, line, at(cy), "y_m"),
                    number(src, line, at(cz), "z_m")};
    }
    if (cvx >= 0 && !at(cvx).empty()) {
      s.has_velocity = true;
      s.v_itrf_mps = {number(src, line, at(cvx), "vx_mps"), number(src, line, at(cvy), "vy_mps"),
                      number(src, line, at(cvz), "vz_mps")};
    }
    f.samples.push_back(s);
    f.quality.emplace_back(cq >= 0 ? std::string(at(cq)) : std::string());
  }
  return f;
}

SolutionFile readRtklibPos(ingest::LineSource& src, std::string_view first_line) {
  SolutionFile f;
  f.format = "rtklib-pos";
  int vel_col = -1;  // index of vx-ecef among the data words
  bool time_checked = false;
  auto header = [&](std::string_view l) {
    if (l.find("x-ecef(m)") != std::string_view::npos) {
      const auto w = words(l.substr(1));
      for (std::size_t i = 0; i < w.size(); ++i) {
        if (w[i].starts_with("vx-ecef")) vel_col = static_cast<int>(i);
      }
      if (l.find("GPST") == std::string_view::npos) {
        ingest::throwParse(src, 1, "time system", "RTKLIB solution not in GPS time", "GPST (out-timesys=gpst)", l);
      }
      time_checked = true;
    }
    if (l.find("latitude(") != std::string_view::npos || l.find("lat(deg)") != std::string_view::npos ||
        l.find("e-baseline") != std::string_view::npos) {
      ingest::throwParse(src, 1, "format", "RTKLIB solution not in ECEF", "out-solformat=xyz", l);
    }
  };
  header(first_line);
  std::string_view line;
  while (src.next(line)) {
    if (line.empty()) continue;
    if (line[0] == '%') {
      header(line);
      continue;
    }
    if (!time_checked) ingest::throwParse(src, 1, "header", "no column header line before the data", "% GPST x-ecef(m) ...");
    const auto w = words(line);
    eval::SolutionSample s;
    std::size_t k = 0;
    if (w.size() >= 2 && w[0].find('/') != std::string_view::npos) {
      // yyyy/mm/dd hh:mm:ss.sss (GPST)
      int y = 0, mo = 0, d = 0, h = 0, mi = 0;
      double sec = 0.0;
      const std::string ts = std::string(w[0]) + " " + std::string(w[1]);
      if (std::sscanf(ts.c_str(), "%d/%d/%d %d:%d:%lf", &y, &mo, &d, &h, &mi, &sec) != 6) {
        ingest::throwParse(src, 1, "time", "bad epoch", "yyyy/mm/dd hh:mm:ss", ts);
      }
      s.t = instantFromCalendar({y, mo, d, h, mi, sec}, GnssTimeSystem::kGps);
      k = 2;
    } else if (w.size() >= 2) {
      s.t = Instant::fromGpsWeekTow(static_cast<int>(number(src, line, w[0], "gps_week")),
                                    number(src, line, w[1], "gps_tow"));
      k = 2;
    }
    if (w.size() < k + 3) ingest::throwParse(src, 1, "row", "too few fields", "time x y z ...", line);
    s.has_position = true;
    s.r_itrf_m = {number(src, line, w[k], "x-ecef"), number(src, line, w[k + 1], "y-ecef"),
                  number(src, line, w[k + 2], "z-ecef")};
    if (vel_col >= 0) {
      // Header words start with "GPST" (one word for tow format as well as "GPST" for hms).
      const std::size_t vc = static_cast<std::size_t>(vel_col) - 1 + k;
      if (w.size() >= vc + 3) {
        s.has_velocity = true;
        s.v_itrf_mps = {number(src, line, w[vc], "vx-ecef"), number(src, line, w[vc + 1], "vy-ecef"),
                        number(src, line, w[vc + 2], "vz-ecef")};
      }
    }
    f.samples.push_back(s);
  }
  return f;
}

SolutionFile readSolution(const std::string& path) {
  auto src = ingest::TextLineSource::openFile(path);
  std::string_view line;
  while (src->next(line)) {
    if (line.empty()) continue;
    if (line[0] == '%') return readRtklibPos(*src, line);
    if (line[0] == '#') continue;
    if (line.starts_with("gps_week,")) return readOgnsCsv(*src, std::string(line));
    ingest::throwParse(*src, 1, "solution",
                       "not an ogns sps CSV (header 'gps_week,gps_tow_s,x_m,...') nor an RTKLIB .pos file ('%' header)",
                       "ogns sps --out FILE, or rnx2rtkp with out-solformat=xyz", line);
  }
  throw Error(ErrorCode::kParse, "the solution file has no data", {.file = path});
}

struct Truth {
  std::string description;
  std::vector<TimedStateItrf> samples;
};

Truth readTruth(const std::string& path, const std::string& sat_text) {
  Truth t;
  const ingest::DetectedFormat d = ingest::detectFormat(path);
  switch (d.format) {
    case ingest::FileFormat::kSp3: {
      const ingest::Sp3File f = ingest::readSp3File(path);
      std::vector<SatelliteId> sats = f.orbit.satellites();
      SatelliteId sat{};
      if (!sat_text.empty()) {
        if (!SatelliteId::parse(sat_text, &sat)) {
          throw Error(ErrorCode::kInvalidArgument, "bad satellite id", {.field = "--truth-sat", .expected = "e.g. L09", .got = sat_text});
        }
      } else {
        std::vector<SatelliteId> leo;
        for (const SatelliteId& s : sats) {
          if (s.system == GnssSystem::kLeo) leo.push_back(s);
        }
        if (sats.size() == 1) sat = sats[0];
        else if (leo.size() == 1) sat = leo[0];
        else {
          std::string list;
          for (const SatelliteId& s : sats) list += (list.empty() ? "" : " ") + s.toString();
          throw Error(ErrorCode::kInvalidArgument, "the SP3 file holds several satellites: choose one with --truth-sat",
                      {.file = path, .field = "--truth-sat", .expected = list});
        }
      }
      t.samples = f.orbit.samples(sat);
      if (t.samples.empty()) {
        throw Error(ErrorCode::kInvalidArgument, "satellite " + sat.toString() + " is not in the SP3 file",
                    {.file = path, .field = "--truth-sat"});
      }
      t.description = "SP3 " + std::string(1, f.header.version) + ", satellite " + sat.toString();
      break;
    }
    case ingest::FileFormat::kGraceGnv1b:
      t.samples = ingest::gnv1bToItrf(ingest::readGnv1b(path));
      t.description = "GRACE GNV1B";
      break;
    case ingest::FileFormat::kTruthCsv:
      t.samples = ingest::readTruthCsv(path);
      t.description = "truth CSV";
      break;
    default:
      throw Error(ErrorCode::kInvalidArgument, "--truth must be an SP3, GNV1B or truth CSV file; this is " + d.describe(),
                  {.file = path, .field = "--truth"});
  }
  t.description += " (" + std::to_string(t.samples.size()) + " samples)";
  return t;
}

json statsJson(const eval::ErrorStatistics& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max},
          {"max_at", s.count ? formatGpsTime(s.max_at, 1) : ""}};
}

void runEval(const EvalFlags& o) {
  const Truth truth = readTruth(o.truth, o.truth_sat);
  const SolutionFile sol = readSolution(o.solution);
  eval::EvalOptions eo;
  eo.interpolation.order = o.order;
  eo.threshold_m = o.threshold_m;
  eo.outlier_percentile = o.percentile;
  const eval::EvalReport r = eval::evaluateTrajectory(truth.samples, sol.samples, eo);
  if (!o.errors_out.empty()) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(o.errors_out.c_str(), "w"), &std::fclose);
    if (!f) throw Error(ErrorCode::kIo, "cannot write the error file", {.file = o.errors_out, .field = "--errors-out"});
    std::fprintf(f.get(), "gps_week,gps_tow_s,pos_error_m,vel_error_mps,quality\n");
    for (std::size_t i = 0; i < sol.samples.size(); ++i) {
      const GpsWeekTow wt = sol.samples[i].t.gpsWeekTow();
      std::fprintf(f.get(), "%d,%.6f,", wt.week, wt.tow);
      if (!std::isnan(r.position_error_m[i])) std::fprintf(f.get(), "%.4f", r.position_error_m[i]);
      std::fprintf(f.get(), ",");
      if (!std::isnan(r.velocity_error_mps[i])) std::fprintf(f.get(), "%.5f", r.velocity_error_mps[i]);
      std::fprintf(f.get(), ",%s\n", sol.quality.empty() ? "" : sol.quality[i].c_str());
    }
  }

  // Breakdown by the quality flag of ogns CSV rows.
  json byq = json::object();
  if (!sol.quality.empty()) {
    std::map<std::string, std::vector<double>> groups;
    for (std::size_t i = 0; i < sol.samples.size(); ++i) {
      if (!std::isnan(r.position_error_m[i])) groups[sol.quality[i]].push_back(r.position_error_m[i]);
    }
    for (auto& [q, e] : groups) {
      const eval::ErrorStatistics s = eval::statistics(e, {});
      byq[q] = {{"epochs", s.count}, {"pos_rmse_m", s.rmse}, {"pos_max_m", s.max}};
    }
  }

  if (o.json) {
    json j;
    j["truth"] = o.truth;
    j["truth_description"] = truth.description;
    j["solution"] = o.solution;
    j["solution_format"] = sol.format;
    j["rows"] = r.epochs;
    j["with_position"] = r.with_position;
    j["with_velocity"] = r.with_velocity;
    j["outside_truth"] = r.outside_truth;
    j["epochs"] = r.position.count;
    j["pos_rmse_m"] = r.position.rmse;
    j["pos_mean_m"] = r.position.mean;
    j["pos_p95_m"] = r.position.p95;
    j["pos_max_m"] = r.position.max;
    j["pos_max_at"] = r.position.count ? formatGpsTime(r.position.max_at, 1) : "";
    j["vel_epochs"] = r.velocity.count;
    j["vel_rmse_mps"] = r.velocity.rmse;
    j["vel_mean_mps"] = r.velocity.mean;
    j["vel_p95_mps"] = r.velocity.p95;
    j["vel_max_mps"] = r.velocity.max;
    j["threshold_m"] = o.threshold_m;
    j["above_threshold"] = r.above_threshold;
    j["outlier_percentile"] = o.percentile;
    j["outliers"] = r.outliers;
    j["outliers_removed"] = {{"position", statsJson(r.position_outliers_removed)},
                             {"velocity", statsJson(r.velocity_outliers_removed)}};
    j["by_quality"] = byq;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("truth:    %s — %s\n", o.truth.c_str(), truth.description.c_str());
  std::printf("solution: %s — %s, %zu rows (%zu with position, %zu with velocity), %zu outside the truth span\n\n",
              o.solution.c_str(), sol.format.c_str(), r.epochs, r.with_position, r.with_velocity, r.outside_truth);
  std::printf("3D error          epochs      RMSE      mean       p95       max  (max at)\n");
  auto row = [](const char* name, const eval::ErrorStatistics& s) {
    if (!s.count) {
      std::printf("%-16s %7s\n", name, "-");
      return;
    }
    std::printf("%-16s %7zu %9.3f %9.3f %9.3f %9.3f  (%s)\n", name, s.count, s.rmse, s.mean, s.p95, s.max,
                formatGpsTime(s.max_at, 1).c_str());
  };
  row("position [m]", r.position);
  row("velocity [m/s]", r.velocity);
  std::printf("\nepochs with a position error above %.1f m: %zu\n", o.threshold_m, r.above_threshold);
  std::printf(
      "thesis-style outlier removal (epochs above the %.2fth percentile of the position (%.3f m) or velocity (%.4f "
      "m/s) error, MATLAB isoutlier): %zu removed\n",
      o.percentile, r.outlier_limit_position_m, r.outlier_limit_velocity_mps, r.outliers);
  row("  position [m]", r.position_outliers_removed);
  row("  velocity [m/s]", r.velocity_outliers_removed);
  if (!byq.empty()) {
    std::printf("\nby quality flag:\n");
    for (const auto& [q, v] : byq.items()) {
      std::printf("  %-26s %7d epochs, position RMSE %.3f m, max %.3f m\n", q.c_str(), v["epochs"].get<int>(),
                  v["pos_rmse_m"].get<double>(), v["pos_max_m"].get<double>());
    }
  }
  std::printf("\nraw figures are over every evaluated epoch; the outlier-removed ones are shown beside them only.\n");
}

void setupEval(CLI::App& app) {
  auto o = std::make_shared<EvalFlags>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Accuracy of a solution against a truth orbit: the truth (SP3, GNV1B or truth CSV) is interpolated to each\n"
      "solution epoch (Lagrange order 9; velocity from its derivative when the truth has none) and the 3D position\n"
      "and velocity errors are summarised (RMSE, mean, p95, max, outliers). The solution is an `ogns sps` CSV or an\n"
      "RTKLIB .pos file (out-solformat=xyz, GPS time), so both are evaluated the same way.\n"
      "Examples:\n"
      "  ogns eval --truth ../shared/data/grace-a-2007-080/GRAA_07_080.sp3.gz --solution sol.csv\n"
      "  ../shared/tools/rtklib-spp.sh graa0800.07o.gz brdc0800.07n.gz rtk.pos l1 && \\\n"
      "  ogns eval --truth GRAA_07_080.sp3.gz --solution rtk.pos --json\n"
      "  ogns eval --truth ../shared/data/grace-b-2010-208/grcb_truth.csv --solution b.csv");
  cmd->add_option("--truth", o->truth, "truth orbit: SP3 (a/b/c/d), GRACE GNV1B or truth CSV (.gz ok)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--solution", o->solution, "solution: ogns sps CSV or RTKLIB .pos (xyz, GPST)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--truth-sat", o->truth_sat, "SP3 satellite of the truth, e.g. L09 (default: the only / only LEO one)");
  cmd->add_option("--threshold", o->threshold_m, "count epochs with a position error above this [m]")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  cmd->add_option("--outlier-percentile", o->percentile, "thesis-style outlier cut [percentile]")
      ->check(CLI::Range(50.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--order", o->order, "truth interpolation order")->check(CLI::Range(3, 15))->capture_default_str();
  cmd->add_option("--errors-out", o->errors_out, "write the per-epoch 3D errors to this CSV");
  cmd->add_flag("--json", o->json, "print one JSON object (pos_rmse_m, pos_max_m, vel_rmse_mps, vel_max_mps, epochs, ...)");
  cmd->callback([o] { runEval(*o); });
}

const CommandRegistrar kRegistrar{"eval", 55, &setupEval};

}  // namespace
}  // namespace ogns::server
