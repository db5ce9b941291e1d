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
// (within 1 %) inside a record and equal across records. The reader is
// ingest/rwa_step_csv.h, the fit report api/adcs_jobs.h (shared with POST /v1/rwa-fits).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "api/adcs_jobs.h"
#include "core/error.h"
#include "ingest/rwa_step_csv.h"
#include "server/command_registry.h"

namespace ogns::server {
namespace {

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

void runRwaFit(const RwaFitFlags& o) {
  if (o.files.empty()) throw Error(ErrorCode::kInvalidArgument, "rwa-fit: give at least one record CSV", {.field = "RECORD.csv"});
  if (!(o.inertia > 0.0)) throw Error(ErrorCode::kInvalidArgument, "rwa-fit: --inertia must be > 0", {.field = "--inertia", .expected = "> 0 kg m^2"});
  std::vector<ingest::RwaStepRecord> recs;
  for (const auto& f : o.files) recs.push_back(ingest::readRwaStepCsvFile(f));
  api::RwaFitOptions opt;
  opt.inertia_kgm2 = o.inertia;
  opt.fit_inertia = o.fit_inertia;
  opt.viscous_only = o.viscous_only;
  opt.w_delta_radps = o.w_delta;
  opt.k0 = o.k0;
  opt.b0 = o.b0;
  opt.c0 = o.c0;
  opt.each = o.each;
  const api::RwaFitReport rep = api::rwaFit(recs, opt);
  const std::string out = o.json ? rep.json.dump(2) + "\n" : rep.text;
  if (o.output.empty()) {
    std::fputs(out.c_str(), stdout);
  } else {
    std::ofstream f(o.output);
    if (!f) throw Error(ErrorCode::kIo, "rwa-fit: cannot write the output", {.file = o.output});
    f << out;
  }
  if (!rep.converged) throw CommandExit{2};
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
