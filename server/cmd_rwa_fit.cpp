// `ogns rwa-fit RECORD.csv [RECORD.csv ...]`: identifies the reaction-wheel
// motor model of seed 000 Sec. 5.2 (viscous Eq. 5.5 or viscous-Coulomb Eq.
// 5.14, discrete Eq. 5.15) from step-input current/speed telemetry by
// Nelder-Mead (core/adcs/reaction_wheel.h fitWheel), and prints the
// parameters with the % fit of Eq. 5.13 per record. With --each, every record
// is fitted on its own and the trend of the friction (b, c) across the
// records is printed (a wheel-health signal).
//
// CSV: a header naming the columns, then one sample per line; the column
// names carry the unit: time_s; current_A or current_mA; speed_radps or
// speed_rpm. Other columns are ignored. The sample time must be uniform
// (within 1 %) inside a record and equal across records.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/adcs/reaction_wheel.h"
#include "core/error.h"
#include "server/command_registry.h"

namespace ogns::server {
namespace {

constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;

struct RwaFitFlags {
  std::vector<std::string> files;
  double inertia = 8.238e-6;
  bool fit_inertia = false;
  bool viscous_only = false;
  double w_delta = 8.0;
  double k0 = 5.88e-3, b0 = 5.16e-6, c0 = 1.0e-3;
  bool each = false;
  bool json = false;
  std::string output;
};

struct Record {
  std::string file;
  adcs::WheelRecord rec;
  double ts = 0.0;
};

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

Record readRecord(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorCode::kIo, "rwa-fit: cannot open the record", {.file = path});
  std::string line;
  std::int64_t ln = 0;
  int it = -1, ii = -1, iw = -1;
  double si = 1.0, sw = 1.0;
  std::vector<double> t;
  Record r;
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
  r.ts = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(r.ts > 0.0)) throw Error(ErrorCode::kParse, "rwa-fit: time_s must increase", {.file = path, .field = "time_s"});
  for (std::size_t k = 1; k < t.size(); ++k)
    if (std::abs(t[k] - t[k - 1] - r.ts) > 0.01 * r.ts)
      throw Error(ErrorCode::kParse, "rwa-fit: the sample time is not uniform (resample first, as seed 000 did at 10 ms)",
                  {.file = path, .line = static_cast<std::int64_t>(k), .field = "time_s",
                   .expected = "steps of " + std::to_string(r.ts) + " s within 1 %", .got = std::to_string(t[k] - t[k - 1])});
  return r;
}

nlohmann::ordered_json paramsJson(const adcs::WheelParameters& p) {
  return {{"inertia_kgm2", p.inertia_kgm2}, {"torque_constant_NmpA", p.torque_constant_NmpA},
          {"viscous_Nms", p.viscous_Nms}, {"coulomb_Nm", p.coulomb_Nm}, {"speed_delta_radps", p.speed_delta_radps}};
}

void runRwaFit(const RwaFitFlags& o) {
  if (o.files.empty()) throw Error(ErrorCode::kInvalidArgument, "rwa-fit: give at least one record CSV", {.field = "RECORD.csv"});
  if (!(o.inertia > 0.0)) throw Error(ErrorCode::kInvalidArgument, "rwa-fit: --inertia must be > 0", {.field = "--inertia", .expected = "> 0 kg m^2"});
  std::vector<Record> recs;
  for (const auto& f : o.files) recs.push_back(readRecord(f));
  for (const auto& r : recs)
    if (std::abs(r.ts - recs.front().ts) > 0.01 * recs.front().ts)
      throw Error(ErrorCode::kInvalidArgument, "rwa-fit: records have different sample times",
                  {.file = r.file, .field = "time_s", .expected = std::to_string(recs.front().ts) + " s", .got = std::to_string(r.ts)});
  adcs::WheelParameters x0;
  x0.inertia_kgm2 = o.inertia;
  x0.torque_constant_NmpA = o.k0;
  x0.viscous_Nms = o.b0;
  x0.coulomb_Nm = o.viscous_only ? 0.0 : o.c0;
  x0.speed_delta_radps = o.w_delta;
  const double ts = recs.front().ts;

  auto fitSet = [&](const std::vector<const Record*>& set) {
    std::vector<adcs::WheelRecord> wr;
    for (const Record* r : set) wr.push_back(r->rec);
    return adcs::fitWheel(wr, ts, x0, !o.viscous_only, o.fit_inertia);
  };
  nlohmann::ordered_json j;
  j["model"] = o.viscous_only ? "viscous (seed 000 Eq. 5.5)" : "viscous-Coulomb (seed 000 Eq. 5.14, w_delta " + std::to_string(o.w_delta) + " rad/s)";
  j["sample_time_s"] = ts;
  j["inertia"] = o.fit_inertia ? "fitted (only K/J, b/J, c/J are identifiable from speed records)" : "fixed at --inertia";
  std::string text;
  char buf[512];
  std::vector<const Record*> all;
  for (const auto& r : recs) all.push_back(&r);
  const adcs::WheelFitResult fit = fitSet(all);
  j["joint_fit"] = paramsJson(fit.params);
  j["joint_fit"]["percent_fit"] = fit.percent_fit;
  j["joint_fit"]["converged"] = fit.converged;
  j["joint_fit"]["evaluations"] = fit.evaluations;
  std::snprintf(buf, sizeof buf,
                "joint fit of %zu record(s), Ts %.4g s: J %.4e kg m^2%s, K_tau %.4e N m/A, b %.4e N m s, c %.4e N m; "
                "%% fit (Eq. 5.13) %.2f%s\n",
                recs.size(), ts, fit.params.inertia_kgm2, o.fit_inertia ? "" : " (fixed)", fit.params.torque_constant_NmpA,
                fit.params.viscous_Nms, fit.params.coulomb_Nm, fit.percent_fit, fit.converged ? "" : " (NOT converged)");
  text += buf;
  auto& per = j["records"] = nlohmann::ordered_json::array();
  for (const auto& r : recs) {
    const auto yh = adcs::simulateWheelDiscrete(fit.params, r.rec.current_A, ts, r.rec.speed_radps.front());
    const double pf = adcs::percentFit(r.rec.speed_radps, yh);
    nlohmann::ordered_json e{{"file", r.file}, {"samples", r.rec.current_A.size()}, {"percent_fit_joint", pf}};
    std::snprintf(buf, sizeof buf, "  %s: %zu samples, %% fit of the joint model %.2f\n", r.file.c_str(), r.rec.current_A.size(), pf);
    text += buf;
    if (o.each) {
      const adcs::WheelFitResult f1 = fitSet({&r});
      e["fit"] = paramsJson(f1.params);
      e["fit"]["percent_fit"] = f1.percent_fit;
      std::snprintf(buf, sizeof buf, "    own fit: K_tau %.4e, b %.4e, c %.4e, %% fit %.2f\n", f1.params.torque_constant_NmpA,
                    f1.params.viscous_Nms, f1.params.coulomb_Nm, f1.percent_fit);
      text += buf;
    }
    per.push_back(e);
  }
  if (o.each && recs.size() >= 2) {
    // Least-squares slope of b and c against the record index (upload order).
    const double n = static_cast<double>(recs.size());
    double sx = 0, sxx = 0, sb = 0, sxb = 0, sc = 0, sxc = 0;
    for (std::size_t k = 0; k < recs.size(); ++k) {
      const double x = static_cast<double>(k);
      const double b = per[k]["fit"]["viscous_Nms"].get<double>(), c = per[k]["fit"]["coulomb_Nm"].get<double>();
      sx += x; sxx += x * x; sb += b; sxb += x * b; sc += c; sxc += x * c;
    }
    const double d = n * sxx - sx * sx;
    const double slope_b = (n * sxb - sx * sb) / d, slope_c = (n * sxc - sx * sc) / d;
    j["friction_trend"] = {{"viscous_Nms_per_record", slope_b}, {"coulomb_Nm_per_record", slope_c},
                           {"viscous_relative_per_record", slope_b / (sb / n)}, {"coulomb_relative_per_record", slope_c / (sc / n)}};
    std::snprintf(buf, sizeof buf, "friction trend over the records (in the order given): b %+.2f %%/record, c %+.2f %%/record\n",
                  100.0 * slope_b / (sb / n), 100.0 * slope_c / (sc / n));
    text += buf;
  }
  const std::string out = o.json ? j.dump(2) + "\n" : text;
  if (o.output.empty()) {
    std::fputs(out.c_str(), stdout);
  } else {
    std::ofstream f(o.output);
    if (!f) throw Error(ErrorCode::kIo, "rwa-fit: cannot write the output", {.file = o.output});
    f << out;
  }
  if (!fit.converged) throw CommandExit{2};
}

void setupRwaFit(CLI::App& app) {
  auto o = std::make_shared<RwaFitFlags>();
  CLI::App* cmd = app.add_subcommand("rwa-fit", "Identify a reaction wheel's motor model (J, K_tau, b, c) from step telemetry");
  cmd->footer(
      "Model (seed 000 Sec. 5.2): J dw/dt + b w + c (2/pi) atan(w / w_delta) = K_tau i, simulated as Eq. 5.15\n"
      "from the recorded current; fitted by Nelder-Mead (MATLAB fminsearch's start simplex) on the squared\n"
      "speed error; goodness of fit 100 (1 - ||y - y_hat|| / ||y||) (Eq. 5.13).\n"
      "Record CSV: header with time_s, current_A or current_mA, speed_radps or speed_rpm (units from the\n"
      "names), uniform sample time (resample first). One file per step test.\n"
      "Identifiability: from speed alone only K/J, b/J, c/J are determined; J is fixed at --inertia\n"
      "unless --fit-inertia (then J and the rest move together along that null direction).\n"
      "Examples:\n"
      "  ogns rwa-fit step_p500.csv step_p400.csv step_m300.csv step_m500.csv\n"
      "  ogns rwa-fit --inertia 1.011e-5 --viscous-only step_p500.csv\n"
      "  ogns rwa-fit --each --json week01.csv week02.csv week03.csv   # friction trend (wheel health)");
  cmd->add_option("records", o->files, "step-input record CSV file(s)")->required();
  cmd->add_option("--inertia", o->inertia, "wheel inertia J [kg m^2] (fixed unless --fit-inertia; default 8.238e-6, seed 000 Table 7)");
  cmd->add_flag("--fit-inertia", o->fit_inertia, "fit J too (only the ratios are meaningful)");
  cmd->add_flag("--viscous-only", o->viscous_only, "Eq. 5.5 viscous model (c = 0)");
  cmd->add_option("--w-delta", o->w_delta, "w_delta of Eq. 5.14 [rad/s] (default 8, the seed's)")->check(CLI::PositiveNumber);
  cmd->add_option("--k0", o->k0, "initial K_tau [N m/A] (default 5.88e-3, EC20 datasheet)")->check(CLI::PositiveNumber);
  cmd->add_option("--b0", o->b0, "initial b [N m s] (default 5.16e-6, Carrara 2010)")->check(CLI::PositiveNumber);
  cmd->add_option("--c0", o->c0, "initial c [N m] (default 1e-3)")->check(CLI::PositiveNumber);
  cmd->add_flag("--each", o->each, "also fit every record alone and print the friction trend across them");
  cmd->add_flag("--json", o->json, "JSON report");
  cmd->add_option("-o,--output", o->output, "write the report to this file instead of standard output");
  cmd->callback([o] { runRwaFit(*o); });
}

const CommandRegistrar reg{"rwa-fit", 62, &setupRwaFit};

}  // namespace
}  // namespace ogns::server
