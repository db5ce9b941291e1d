// Reaction-wheel step-input record CSV (ingest/rwa_step_csv.h); moved from
// server/cmd_rwa_fit.cpp unchanged in behaviour and messages.
#include "ingest/rwa_step_csv.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace ogns::ingest {
namespace {

constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;  // rpm -> rad/s

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

}  // namespace

RwaStepRecord readRwaStepCsv(std::istream& f, const std::string& path) {
  std::string line;
  std::int64_t ln = 0;
  int it = -1, ii = -1, iw = -1;
  double si = 1.0, sw = 1.0;
  std::vector<double> t;
  RwaStepRecord r;
  r.file = path;
  while (std::getline(f, line)) {
    ++ln;
    if (line.empty() || line[0] == '#') continue;
    const auto c = splitCsv(line);
    if (it < 0 && ii < 0 && iw < 0) {
      for (int k = 0; k < static_cast<int>(c.size()); ++k) {
        const std::string& n = c[static_cast<std::size_t>(k)];
        if (n == "time_s") it = k;
        if (n == "current_A") { ii = k; si = 1.0; }
        if (n == "current_mA") { ii = k; si = 1e-3; }
        if (n == "speed_radps") { iw = k; sw = 1.0; }
        if (n == "speed_rpm") { iw = k; sw = kRpm; }
      }
      const char* missing = it < 0 ? "time_s" : ii < 0 ? "current_A|current_mA" : iw < 0 ? "speed_radps|speed_rpm" : nullptr;
      if (missing)
        throw Error(ErrorCode::kParse, "rwa-fit: the header lacks a column",
                    {.file = path, .line = ln, .field = missing, .expected = "header with time_s, current_A|current_mA, speed_radps|speed_rpm", .got = line.substr(0, 80)});
      continue;
    }
    auto num = [&](int k, const char* field) {
      if (k >= static_cast<int>(c.size()))
        throw Error(ErrorCode::kParse, "rwa-fit: short line", {.file = path, .line = ln, .field = field, .expected = "a number", .got = "(missing)"});
      const std::string& s = c[static_cast<std::size_t>(k)];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end == nullptr || *end != '\0' || !std::isfinite(v))
        throw Error(ErrorCode::kParse, "rwa-fit: not a number", {.file = path, .line = ln, .field = field, .expected = "a finite number", .got = s.substr(0, 40)});
      return v;
    };
    t.push_back(num(it, "time_s"));
    r.rec.current_A.push_back(si * num(ii, "current"));
    r.rec.speed_radps.push_back(sw * num(iw, "speed"));
  }
  if (t.size() < 3) throw Error(ErrorCode::kParse, "rwa-fit: a record needs at least 3 samples", {.file = path, .expected = ">= 3 samples", .got = std::to_string(t.size())});
  r.sample_time_s = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(r.sample_time_s > 0.0)) throw Error(ErrorCode::kParse, "rwa-fit: time_s must increase", {.file = path, .field = "time_s"});
  for (std::size_t k = 1; k < t.size(); ++k)
    if (std::abs(t[k] - t[k - 1] - r.sample_time_s) > 0.01 * r.sample_time_s)
      throw Error(ErrorCode::kParse, "rwa-fit: the sample time is not uniform (resample first, as seed 000 did at 10 ms)",
                  {.file = path, .line = static_cast<std::int64_t>(k), .field = "time_s",
                   .expected = "steps of " + std::to_string(r.sample_time_s) + " s within 1 %", .got = std::to_string(t[k] - t[k - 1])});
  return r;
}

RwaStepRecord readRwaStepCsvFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorCode::kIo, "rwa-fit: cannot open the record", {.file = path});
  return readRwaStepCsv(f, path);
}

}  // namespace ogns::ingest
