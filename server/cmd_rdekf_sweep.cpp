// `ogns rdekf-sweep`: the thesis's RDEKF sensitivity analysis (Sec. 3.5.3,
// Appendix C.1 Tables 13 and 14) on our data in one command: position and
// velocity RMSE and maximum error against a truth orbit for every
// measurement interval dt_m (one epoch every dt_m, duty cycle by Eq. 3.17)
// and every force model, as CSV and as a markdown table next to the
// thesis's own columns. Reads the files once; runs in core/orbit.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/gnss/gnss_time_system.h"
#include "core/orbit/measurement_schedule.h"
#include "core/orbit/rdekf_evaluation.h"
#include "core/orbit/rdekf_run.h"
#include "core/orbit/rdekf_sps.h"
#include "server/cmd_rdekf_inputs.h"
#include "server/command_registry.h"
#include "server/eop_option.h"

namespace ogns::server {
namespace {

// Thesis Appendix C.1, Table 13 (3D position RMSE and maximum error [m]) and
// Table 14 (3D velocity RMSE and maximum error [m/s]) vs measurement time
// step, GRACE-FO 2018 day 226, 3 h, TB and TBJ2 ("-": not run, the TB
// configuration stopped at 450 s). Copied from the thesis text
// (../shared/seeds/000_42ab80e50d97d154.txt, Appendix C.1).
struct ThesisRow {
  int dt_s;
  double duty_pct;
  double tb_rmse_m, tbj2_rmse_m, tb_max_m, tbj2_max_m;            // Table 13
  double tb_vrmse_mps, tbj2_vrmse_mps, tb_vmax_mps, tbj2_vmax_mps;  // Table 14
};
constexpr double kNa = -1.0;
const ThesisRow kThesis[] = {
    {10, 100.0, 20.59, 19.75, 61.88, 60.93, 0.481, 0.286, 5.502, 5.503},
    {20, 100.0, 22.72, 20.12, 63.46, 58.80, 0.618, 0.238, 5.502, 5.503},
    {30, 100.0, 26.84, 20.45, 75.23, 62.20, 0.791, 0.228, 5.502, 5.503},
    {60, 100.0, 52.66, 21.05, 159.55, 67.26, 1.327, 0.187, 5.502, 5.503},
    {90, 100.0, 97.89, 22.18, 293.09, 91.64, 1.867, 0.174, 5.502, 5.503},
    {180, 100.0, 324.85, 25.41, 979.97, 164.75, 3.392, 0.173, 7.310, 5.503},
    {270, 66.7, 661.41, 33.06, 2016.08, 236.96, 4.714, 0.188, 10.455, 5.503},
    {360, 50.0, 1074.72, 43.68, 3367.70, 307.28, 5.815, 0.205, 13.222, 5.503},
    {450, 40.0, 1532.95, 55.00, 4907.03, 374.75, 6.705, 0.218, 15.507, 5.503},
    {540, 33.3, kNa, 70.06, kNa, 438.45, kNa, 0.232, kNa, 5.503},
    {630, 28.6, kNa, 86.59, kNa, 497.53, kNa, 0.245, kNa, 5.503},
    {720, 25.0, kNa, 99.46, kNa, 551.38, kNa, 0.253, kNa, 5.503},
    {810, 22.2, kNa, 116.45, kNa, 599.96, kNa, 0.262, kNa, 5.503},
    {900, 20.0, kNa, 134.13, kNa, 643.91, kNa, 0.270, kNa, 5.503},
    {990, 18.2, kNa, 154.85, kNa, 684.47, kNa, 0.283, kNa, 5.503},
    {1080, 16.7, kNa, 164.12, kNa, 723.58, kNa, 0.279, kNa, 5.503},
    {1170, 15.4, kNa, 199.73, kNa, 764.16, kNa, 0.313, kNa, 5.503},
    {1260, 14.3, kNa, 217.39, kNa, 810.19, kNa, 0.324, kNa, 5.503},
    {1350, 13.3, kNa, 245.79, kNa, 866.47, kNa, 0.348, kNa, 5.503},
    {1440, 12.5, kNa, 278.37, kNa, 937.96, kNa, 0.378, kNa, 5.503},
    {1530, 11.8, kNa, 342.13, kNa, 1029.01, kNa, 0.445, kNa, 5.503},
    {1620, 11.1, kNa, 383.86, kNa, 1142.51, kNa, 0.491, kNa, 5.503},
    {1710, 10.5, kNa, 478.47, kNa, 1280.30, kNa, 0.591, kNa, 5.503},
    {1800, 10.0, kNa, 566.61, kNa, 1443.46, kNa, 0.675, kNa, 5.503},
};

const ThesisRow* thesisRow(double dt) {
  for (const ThesisRow& r : kThesis) {
    if (std::abs(r.dt_s - dt) < 1e-9) return &r;
  }
  return nullptr;
}

struct SweepOptions {
  std::string obs;
  rdekf::EphemerisFiles eph;
  rdekf::FilterFlags filter;
  std::vector<std::string> models{"tb", "tbj2", "best"};
  std::vector<double> intervals;
  std::string truth, truth_sat;
  std::vector<double> ic_error{10.0, 0.1};
  std::string ic = "sps-tdcp";
  double span_h = 0.0;  // 0 = the whole file
  std::string start;
  double ttff = 180.0;
  std::string csv, markdown;
  std::string title;
  int threads = 1;
  std::string eop_file;  // IERS finals / EOP C04 for the arc frame
  bool quiet = false;
};

struct Cell {
  std::string model;
  std::string model_name;
  double dt = 0.0;
  double duty = 0.0;
  orbit::ErrorSummary error;
  orbit::RdekfCounters counters;
  std::int64_t scheduled = 0;
  double run_s = 0.0;
  bool done = false;
};

std::string num(double v, int decimals) {
  if (v < 0.0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

void runSweep(const SweepOptions& o) {
  auto say = [&](const std::string& s) {
    if (!o.quiet) std::fprintf(stderr, "rdekf-sweep: %s\n", s.c_str());
  };
  std::vector<double> intervals = o.intervals;
  if (intervals.empty()) {
    for (const ThesisRow& r : kThesis) intervals.push_back(r.dt_s);
  }
  // The measurement set-up from the file's header (recommended, or --thesis).
  const orbit::RdekfMeasurementSetup setup =
      rdekf::measurementSetup(o.filter, orbit::observationContent(rdekf::readObservationHeader(o.obs)));
  say("measurements " + setup.describe());
  std::vector<orbit::RdekfConfig> configs;
  for (const std::string& m : o.models) {
    rdekf::FilterFlags f = o.filter;
    f.model = m;
    configs.push_back(rdekf::buildConfig(f, setup));
  }
  std::string eph_text;
  say("reading ephemeris");
  const std::unique_ptr<EphemerisSource> eph = rdekf::loadEphemeris(o.eph, &eph_text);
  say("reading observations " + o.obs);
  const rdekf::Observations obs =
      rdekf::loadObservations(o.obs, *eph, setup.observable);
  if (obs.epochs.empty()) {
    throw Error(ErrorCode::kUnprocessable, "the observation file has no observation epochs",
                ErrorContext{o.obs, 0, 0, "epochs", ">= 1", "0"});
  }
  say("reading truth " + o.truth);
  const rdekf::Truth truth = rdekf::loadTruth(o.truth, o.truth_sat);
  const Instant start = o.start.empty() ? obs.epochs.front().t : Instant::parseIso8601(o.start);
  const Instant stop = o.span_h > 0.0 ? start + Duration::hours(o.span_h) : obs.epochs.back().t;
  std::vector<orbit::MeasurementEpoch> epochs;
  std::vector<SpsEpoch> sps_epochs;  // parallel to epochs
  for (std::size_t k = 0; k < obs.epochs.size(); ++k) {
    const orbit::MeasurementEpoch& e = obs.epochs[k];
    if (!(e.t < start) && !(stop < e.t)) {
      epochs.push_back(e);
      sps_epochs.push_back(obs.sps_epochs[k]);
    }
  }
  if (epochs.empty()) {
    throw Error(ErrorCode::kUnprocessable, "no observation epoch between the start and the end of the span",
                ErrorContext{o.obs, 0, 0, "start/span", "epochs inside", start.toIso8601(0)});
  }
  const api::EopUse eop = commandEop(o.eop_file, 0.0, start);
  say(eop.describe());
  const orbit::ArcFrame frame(start, eop.eop);
  // One initial condition for every run (every schedule starts with the
  // first epoch): SPS position + carrier-phase velocity of the first epochs,
  // or the truth with a stated perturbation.
  orbit::InitialCondition ic;
  if (o.ic == "truth") {
    ic = rdekf::truthInitialCondition(truth, epochs.front().t, o.ic_error.size() > 0 ? o.ic_error[0] : 0.0,
                                      o.ic_error.size() > 1 ? o.ic_error[1] : 0.0);
  } else {
    orbit::SpsFixOptions so;
    so.antenna_up_m = configs.front().antenna_up_m;
    ic = orbit::spsInitialCondition(sps_epochs, 0, obs.sps_availability, *eph, so,
                                    orbit::InitialConditionKind::kSpsCarrierPhase);
  }
  const orbit::TruthFunction tf = truth.function();
  const std::optional<orbit::CarrierSmoothingConfig> smoothing = setup.carrierSmoothing();

  std::vector<Cell> cells;
  for (std::size_t m = 0; m < configs.size(); ++m) {
    for (double dt : intervals) {
      Cell c;
      c.model = o.models[m];
      c.model_name = configs[m].force_model.name();
      c.dt = dt;
      cells.push_back(c);
    }
  }
  say(std::to_string(cells.size()) + " runs (" + std::to_string(configs.size()) + " models x " +
      std::to_string(intervals.size()) + " intervals) over " + formatGpsTime(start) + " .. " + formatGpsTime(stop) +
      "; IC " + ic.description);
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::size_t finished = 0;
  auto worker = [&]() {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= cells.size()) return;
      Cell& c = cells[i];
      const std::size_t mi = i / intervals.size();
      const orbit::MeasurementSchedule schedule = orbit::MeasurementSchedule::thesisInterval(c.dt, start, o.ttff);
      orbit::RdekfRunOptions ro;
      ro.start = start;
      ro.stop = stop;
      ro.output_step_s = configs[mi].step_s;
      ro.carrier_smoothing = smoothing;
      const auto t0 = std::chrono::steady_clock::now();
      const orbit::RdekfRunResult r = orbit::runRdekf(configs[mi], frame, epochs, schedule, ic, ro);
      c.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      c.error = orbit::summarizeErrors(r.states, tf);
      c.counters = r.counters;
      c.duty = r.duty_cycle;
      c.scheduled = r.epochs_scheduled;
      c.done = true;
      std::lock_guard<std::mutex> lock(mu);
      ++finished;
      char line[200];
      std::snprintf(line, sizeof line, "[%zu/%zu] %-5s dt_m %5.0f s: %9.2f m / %8.4f m/s (%.2f s)", finished,
                    cells.size(), c.model.c_str(), c.dt, c.error.pos_rmse_m, c.error.vel_rmse_mps, c.run_s);
      say(line);
    }
  };
  const int nt = std::max(1, o.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  // CSV: one row per model and interval.
  std::ostringstream csv;
  csv << "model,model_name,meas_interval_s,duty_cycle_pct,span_h,pos_rmse_m,pos_max_m,vel_rmse_mps,vel_max_mps,"
         "radial_rms_m,along_rms_m,cross_rms_m,samples,epochs_scheduled,epochs_updated,epochs_rejected,"
         "pseudoranges_gated,pseudoranges_excluded,prior_inflations,divergences,reinitialisations,run_s\n";
  const double span_h = (stop - start).toSeconds() / 3600.0;
  for (const Cell& c : cells) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s,%s,%.0f,%.1f,%.3f,%.3f,%.3f,%.5f,%.5f,%.3f,%.3f,%.3f,%d,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,"
                  "%.3f\n",
                  c.model.c_str(), c.model_name.c_str(), c.dt, 100.0 * c.duty, span_h, c.error.pos_rmse_m,
                  c.error.pos_max_m, c.error.vel_rmse_mps, c.error.vel_max_mps, c.error.radial_rms_m,
                  c.error.along_rms_m, c.error.cross_rms_m, c.error.samples, static_cast<long long>(c.scheduled),
                  static_cast<long long>(c.counters.epochs_updated), static_cast<long long>(c.counters.epochs_rejected),
                  static_cast<long long>(c.counters.pseudoranges_gated),
                  static_cast<long long>(c.counters.pseudoranges_excluded),
                  static_cast<long long>(c.counters.prior_inflations), static_cast<long long>(c.counters.divergences),
                  static_cast<long long>(c.counters.reinitialisations), c.run_s);
    csv << line;
  }

  // Markdown: Table 13 (position) and Table 14 (velocity) layouts with the
  // thesis's columns next to ours.
  auto cellAt = [&](std::size_t m, double dt) -> const Cell* {
    for (const Cell& c : cells) {
      if (c.model == o.models[m] && std::abs(c.dt - dt) < 1e-9) return &c;
    }
    return nullptr;
  };
  std::ostringstream md;
  md << "### " << (o.title.empty() ? "RDEKF sensitivity to the measurement interval" : o.title) << "\n\n";
  md << "Data: `" << o.obs << "` (" << obs.observable << "), " << eph_text << "; truth `" << o.truth << "` ("
     << truth.kind << "); " << formatGpsTime(start) << " .. " << formatGpsTime(stop) << " (" << num(span_h, 2)
     << " h), 1 s filter step, errors at every step. IC: " << ic.description << ". Filter: "
     << configs.front().describe() << " (model column varies)"
     << (smoothing ? "; carrier smoothing " + num(smoothing->window_s, 0) + " s while the receiver tracks" : "")
     << ". Thesis columns: GRACE-FO 2018 day 226, 3 h, thesis Appendix C.1 Tables 13 and 14.\n\n";
  md << "Position (thesis Table 13 layout): 3D RMSE and maximum error [m]\n\n| dt_m [s] | duty [%] | thesis TB | "
        "thesis TBJ2 |";
  for (std::size_t m = 0; m < configs.size(); ++m) md << " " << configs[m].force_model.name() << " |";
  md << " thesis TB max | thesis TBJ2 max |";
  for (std::size_t m = 0; m < configs.size(); ++m) md << " " << configs[m].force_model.name() << " max |";
  md << "\n|---:|---:|---:|---:|";
  for (std::size_t m = 0; m < 2 * configs.size() + 2; ++m) md << "---:|";
  md << "\n";
  for (double dt : intervals) {
    const ThesisRow* t = thesisRow(dt);
    md << "| " << num(dt, 0) << " | " << num(100.0 * orbit::thesisDutyCycle(dt, o.ttff), 1) << " | "
       << (t ? num(t->tb_rmse_m, 2) : "") << " | " << (t ? num(t->tbj2_rmse_m, 2) : "") << " |";
    for (std::size_t m = 0; m < configs.size(); ++m) {
      const Cell* c = cellAt(m, dt);
      md << " " << (c ? num(c->error.pos_rmse_m, 2) : "") << " |";
    }
    md << " " << (t ? num(t->tb_max_m, 2) : "") << " | " << (t ? num(t->tbj2_max_m, 2) : "") << " |";
    for (std::size_t m = 0; m < configs.size(); ++m) {
      const Cell* c = cellAt(m, dt);
      md << " " << (c ? num(c->error.pos_max_m, 2) : "") << " |";
    }
    md << "\n";
  }
  md << "\nVelocity (thesis Table 14 layout): 3D RMSE and maximum error [m/s]\n\n| dt_m [s] | duty [%] | thesis TB | "
        "thesis TBJ2 |";
  for (std::size_t m = 0; m < configs.size(); ++m) md << " " << configs[m].force_model.name() << " |";
  md << " thesis TB max | thesis TBJ2 max |";
  for (std::size_t m = 0; m < configs.size(); ++m) md << " " << configs[m].force_model.name() << " max |";
  md << "\n|---:|---:|---:|---:|";
  for (std::size_t m = 0; m < 2 * configs.size() + 2; ++m) md << "---:|";
  md << "\n";
  for (double dt : intervals) {
    const ThesisRow* t = thesisRow(dt);
    md << "| " << num(dt, 0) << " | " << num(100.0 * orbit::thesisDutyCycle(dt, o.ttff), 1) << " | "
       << (t ? num(t->tb_vrmse_mps, 3) : "") << " | " << (t ? num(t->tbj2_vrmse_mps, 3) : "") << " |";
    for (std::size_t m = 0; m < configs.size(); ++m) {
      const Cell* c = cellAt(m, dt);
      md << " " << (c ? num(c->error.vel_rmse_mps, 4) : "") << " |";
    }
    md << " " << (t ? num(t->tb_vmax_mps, 3) : "") << " | " << (t ? num(t->tbj2_vmax_mps, 3) : "") << " |";
    for (std::size_t m = 0; m < configs.size(); ++m) {
      const Cell* c = cellAt(m, dt);
      md << " " << (c ? num(c->error.vel_max_mps, 4) : "") << " |";
    }
    md << "\n";
  }
  long long rejected = 0, inflations = 0, divergences = 0;
  for (const Cell& c : cells) {
    rejected += c.counters.epochs_rejected;
    inflations += c.counters.prior_inflations;
    divergences += c.counters.divergences;
  }
  md << "\nRobustness over all " << cells.size() << " runs: " << rejected << " epochs rejected, " << inflations
     << " prior inflations, " << divergences << " divergences (per run in the CSV).\n";

  if (o.csv.empty()) {
    std::cout << csv.str();
  } else {
    std::ofstream f(o.csv);
    if (!f) throw Error(ErrorCode::kIo, "cannot write the CSV file", ErrorContext{o.csv, 0, 0, "csv", "", ""});
    f << csv.str();
  }
  if (!o.markdown.empty()) {
    std::ofstream f(o.markdown);
    if (!f) throw Error(ErrorCode::kIo, "cannot write the markdown file", ErrorContext{o.markdown, 0, 0, "", "", ""});
    f << md.str();
  } else if (!o.csv.empty()) {
    std::cout << md.str();
  }
}

void setupSweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "rdekf-sweep",
      "The thesis's RDEKF sensitivity analysis (Appendix C.1, Tables 13-14) on our data: position/velocity RMSE\n"
      "and maximum error against a truth orbit for each measurement interval and force model, as CSV and as a\n"
      "markdown table next to the thesis's columns. Example (GRACE-A, whole day):\n"
      "  ogns rdekf-sweep --obs ../shared/data/grace-a-2007-080/graa0800.07o.gz \\\n"
      "      --nav ../shared/data/grace-a-2007-080/brdc0800.07n.gz \\\n"
      "      --truth ../shared/data/grace-a-2007-080/GRAA_07_080.sp3.gz \\\n"
      "      --models tb,tbj2,best --csv sweep.csv --markdown sweep.md\n"
      "Default intervals: the thesis's 24 (10 s .. 1800 s). --span 3 for the thesis's 3 h.");
  cmd->add_option("--obs", o->obs, "receiver observations (RINEX 2/3/4, .gz, Hatanaka)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--nav", o->eph.nav, "broadcast GPS navigation")->check(CLI::ExistingFile);
  cmd->add_option("--sp3", o->eph.sp3, "precise GPS orbits instead of --nav")->check(CLI::ExistingFile);
  cmd->add_option("--clk", o->eph.clk, "precise GPS clocks with --sp3")->check(CLI::ExistingFile);
  cmd->add_option("--truth", o->truth, "truth orbit (SP3 of the LEO or truth CSV)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--truth-sat", o->truth_sat, "satellite id in the truth SP3");
  rdekf::addFilterOptions(cmd, o->filter);
  cmd->add_option("--models", o->models, "force models, comma-separated (see --model)")->delimiter(',')->capture_default_str();
  cmd->add_option("--intervals", o->intervals, "measurement intervals [s], comma-separated (default: the thesis's 24)")
      ->delimiter(',');
  cmd->add_option("--ic", o->ic, "initial condition of every run: sps-tdcp (SPS position + carrier-phase velocity) or "
                               "truth (perturbed by --ic-error)")
      ->check(CLI::IsMember({"sps-tdcp", "truth"}))
      ->capture_default_str();
  cmd->add_option("--ic-error", o->ic_error, "truth IC offsets: 3D position [m] and velocity [m/s]")
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--eop", o->eop_file, kEopOptionHelp);
  cmd->add_option("--start", o->start, "start (ISO 8601 UTC); default: the first epoch");
  cmd->add_option("--span", o->span_h, "span [h]; default: the whole file")->check(CLI::Range(0.0, 240.0));
  cmd->add_option("--ttff", o->ttff, "time to first fix [s] (Eq. 3.17)")->capture_default_str();
  cmd->add_option("--csv", o->csv, "CSV output file (default: stdout)");
  cmd->add_option("--markdown", o->markdown, "markdown table file (default: stdout after the CSV file)");
  cmd->add_option("--title", o->title, "markdown section title");
  cmd->add_option("--threads", o->threads, "runs in parallel")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "no progress lines on stderr");
  cmd->callback([o] { runSweep(*o); });
}

const CommandRegistrar kRegistrar{"rdekf-sweep", 61, &setupSweep};

}  // namespace
}  // namespace ogns::server
