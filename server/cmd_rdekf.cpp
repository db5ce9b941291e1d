// `ogns rdekf`: reduced-dynamic EKF orbit determination (thesis Sec. 3.4) on
// files — observations (RINEX / Hatanaka), GPS ephemeris (broadcast or
// SP3 + clock), optional duty-cycle schedule, optional truth for the error
// report — with the states at every filter step as CSV and a summary (or
// JSON). The algorithms are in core/orbit; this file reads, wires and prints.

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/gnss/gnss_time_system.h"
#include "core/gnss/gps_constants.h"
#include "core/orbit/initial_conditions.h"
#include "core/orbit/measurement_schedule.h"
#include "core/orbit/rdekf_evaluation.h"
#include "core/orbit/rdekf_run.h"
#include "core/orbit/rdekf_sps.h"
#include "server/cmd_rdekf_inputs.h"
#include "server/command_registry.h"
#include "server/eop_option.h"

namespace ogns::server {
namespace {

using json = nlohmann::ordered_json;

struct RdekfOptions {
  std::string obs;
  rdekf::EphemerisFiles eph;
  rdekf::FilterFlags filter;
  double meas_interval = 0.0;  // 0 = every epoch
  std::string schedule;
  double ttff = 180.0;
  std::string ic = "sps-tdcp";
  std::string reinit = "sps";
  std::vector<double> ic_error{10.0, 0.1};  // truth IC: 3D position [m] and velocity [m/s] offsets
  std::string tle;
  std::int64_t norad = 0;
  std::string start, stop;
  double span_h = 0.0;
  bool smooth = false;
  std::string out;
  std::string residuals;
  std::string truth;
  std::string truth_sat;
  double convergence_m = 10.0;
  double convergence_hold_s = 3600.0;
  std::string eop_file;  // IERS finals / EOP C04 for the arc frame
  bool json = false;
  bool quiet = false;
};

// Progress on stderr when it is a terminal.
class Progress {
 public:
  explicit Progress(bool enabled) : on_(enabled && isatty(STDERR_FILENO) != 0) {}
  void line(const std::string& s) const {
    if (!quiet_) std::fprintf(stderr, "rdekf: %s\n", s.c_str());
  }
  void fraction(const char* what, double f) {
    if (!on_) return;
    std::fprintf(stderr, "\r  %s %5.1f %%", what, 100.0 * f);
    std::fflush(stderr);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r%40s\r", "");
    shown_ = false;
  }
  bool quiet_ = false;

 private:
  bool on_;
  bool shown_ = false;
};

orbit::InitialCondition makeInitialCondition(const RdekfOptions& o, const std::vector<SpsEpoch>& sps_epochs,
                                             std::size_t first, const rdekf::Observations& obs,
                                             const EphemerisSource& eph, const orbit::SpsFixOptions& sps,
                                             const rdekf::Truth* truth, const EarthOrientation& eop) {
  const Instant t0 = sps_epochs[first].t_tag;
  if (o.ic == "truth") {
    if (!truth) {
      throw Error(ErrorCode::kInvalidArgument, "--ic truth needs --truth FILE (the truth orbit to start from)",
                  ErrorContext{"", 0, 0, "ic", "--truth FILE", "none"});
    }
    return rdekf::truthInitialCondition(*truth, t0, o.ic_error.size() > 0 ? o.ic_error[0] : 0.0,
                                        o.ic_error.size() > 1 ? o.ic_error[1] : 0.0);
  }
  if ((o.ic == "sgp4" || o.ic == "sps-sgp4") && o.tle.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "--ic " + o.ic + " needs --tle FILE (the satellite's two-line elements)",
                ErrorContext{"", 0, 0, "tle", "--tle FILE", "none"});
  }
  if (o.ic == "sgp4") {
    const rdekf::Sgp4State s = rdekf::sgp4StateAt(o.tle, t0, o.norad, eop);
    orbit::InitialCondition ic = orbit::initialFromSgp4(t0, s.state);
    ic.description = s.description + "; " + ic.description;
    return ic;
  }
  orbit::Sgp4StateFunction sgp4;
  if (!o.tle.empty()) {
    sgp4 = [&o, eop](const Instant& t) -> std::optional<StateItrf> {
      return rdekf::sgp4StateAt(o.tle, t, o.norad, eop).state;
    };
  }
  const orbit::InitialConditionKind kind = o.ic == "sps"        ? orbit::InitialConditionKind::kSps
                                           : o.ic == "sps-sgp4" ? orbit::InitialConditionKind::kSpsSgp4
                                                                : orbit::InitialConditionKind::kSpsCarrierPhase;
  return orbit::spsInitialCondition(sps_epochs, first, obs.sps_availability, eph, sps, kind, sgp4);
}

// The column names shared with `ogns sps` come first (gps_week .. residual_rms_m,
// so `ogns eval` reads both files); the filter's own columns follow.
void writeStatesCsv(std::ostream& out, const std::vector<orbit::RdekfOutputState>& states,
                    const std::vector<orbit::RdekfEpochRecord>& epochs, const rdekf::Truth* truth,
                    const std::string& comment) {
  out << "# " << comment << "\n"
      << "# time: GPS week and seconds of week of the filter step (GPS time); frame ITRF; units in the column "
         "names; per-epoch columns empty between measurement epochs; residual_rms_m = post-fit RMS\n";
  out << "gps_week,gps_tow_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,clock_bias_m,clock_drift_mps,sats_tracked,sats_used,"
         "sats_excluded,residual_rms_m,sats_gated,prefit_rms_m,nis,epoch_outcome,updated,sigma_x_m,sigma_y_m,"
         "sigma_z_m,sigma_vx_mps,sigma_vy_mps,sigma_vz_mps,sigma_clock_m,drag_b_m2pkg,time_gps";
  if (truth) out << ",pos_error_m,vel_error_mps";
  out << "\n";
  std::size_t e = 0;
  char line[1024];
  for (const orbit::RdekfOutputState& s : states) {
    while (e < epochs.size() && epochs[e].t < s.t - Duration::seconds(1e-6)) ++e;
    const orbit::RdekfEpochRecord* rec = nullptr;
    if (e < epochs.size() && std::abs((epochs[e].t - s.t).toSeconds()) < 1e-6 && epochs[e].processed) rec = &epochs[e];
    const GpsWeekTow wt = s.t.gpsWeekTow();
    const CalendarTime c = s.t.calendar(TimeScale::kGps);
    int n = std::snprintf(line, sizeof line, "%d,%.3f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.4f,%.6f", wt.week, wt.tow,
                          s.s.r_m.x(), s.s.r_m.y(), s.s.r_m.z(), s.s.v_mps.x(), s.s.v_mps.y(), s.s.v_mps.z(),
                          s.clock_bias_m, s.clock_drift_mps);
    const std::size_t cap = sizeof line;
    if (rec) {
      n += std::snprintf(line + n, cap - static_cast<std::size_t>(n), ",%d,%d,%d,%.3f,%d,%.3f,%.3f,%s",
                         rec->result.tracked, rec->result.used, rec->result.excluded, rec->result.postfit_rms_m,
                         rec->result.gated, rec->result.prefit_rms_m, rec->result.nis,
                         orbit::epochOutcomeName(rec->result.outcome));
    } else {
      n += std::snprintf(line + n, cap - static_cast<std::size_t>(n), ",,,,,,,,");
    }
    n += std::snprintf(line + n, cap - static_cast<std::size_t>(n),
                       ",%d,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.4f,%.6g,%04d-%02d-%02dT%02d:%02d:%06.3f", s.updated ? 1 : 0,
                       s.sigma_r_m.x(), s.sigma_r_m.y(), s.sigma_r_m.z(), s.sigma_v_mps.x(), s.sigma_v_mps.y(),
                       s.sigma_v_mps.z(), s.sigma_clock_m, s.drag_b_m2pkg, c.year, c.month, c.day, c.hour, c.minute,
                       c.second);
    if (truth) {
      StateItrf t;
      if (truth->at(s.t, t)) {
        n += std::snprintf(line + n, cap - static_cast<std::size_t>(n), ",%.4f,%.6f", (s.s.r_m - t.r_m).norm(),
                           (s.s.v_mps - t.v_mps).norm());
      } else {
        n += std::snprintf(line + n, cap - static_cast<std::size_t>(n), ",,");
      }
    }
    out << line << "\n";
  }
}

void writeResidualsCsv(std::ostream& out, const std::vector<orbit::RdekfEpochRecord>& epochs) {
  out << "time_gps,sat,status,prefit_m,postfit_m,normalized,elevation_deg\n";
  char line[256];
  for (const orbit::RdekfEpochRecord& e : epochs) {
    if (!e.processed) continue;
    const CalendarTime c = e.t.calendar(TimeScale::kGps);
    for (const orbit::SatelliteResidual& r : e.result.residuals) {
      std::snprintf(line, sizeof line, "%04d-%02d-%02dT%02d:%02d:%06.3f,%s,%s,%.4f,%.4f,%.3f,%.2f", c.year, c.month,
                    c.day, c.hour, c.minute, c.second, r.sat.toString().c_str(), orbit::observationStatusName(r.status),
                    r.prefit_m, r.postfit_m, r.normalized, r.elevation_rad * 180.0 / 3.14159265358979323846);
      out << line << "\n";
    }
  }
}

json errorJson(const orbit::ErrorSummary& e) {
  return json{{"samples", e.samples},          {"pos_rmse_m", e.pos_rmse_m},     {"pos_max_m", e.pos_max_m},
              {"pos_max_at", e.pos_max_at.toIso8601(1)}, {"vel_rmse_mps", e.vel_rmse_mps}, {"vel_max_mps", e.vel_max_mps},
              {"radial_rms_m", e.radial_rms_m}, {"along_rms_m", e.along_rms_m}, {"cross_rms_m", e.cross_rms_m},
              {"radial_mean_m", e.radial_mean_m}, {"along_mean_m", e.along_mean_m}, {"cross_mean_m", e.cross_mean_m}};
}

json countersJson(const orbit::RdekfCounters& c) {
  return json{{"steps", c.steps},
              {"epochs_processed", c.epochs_processed},
              {"epochs_updated", c.epochs_updated},
              {"epochs_rejected", c.epochs_rejected},
              {"epochs_too_few_satellites", c.epochs_too_few},
              {"pseudoranges_used", c.pseudoranges_used},
              {"pseudoranges_gated", c.pseudoranges_gated},
              {"pseudoranges_excluded", c.pseudoranges_excluded},
              {"pseudoranges_masked", c.pseudoranges_masked},
              {"clock_resets", c.clock_resets},
              {"prior_inflations", c.prior_inflations},
              {"divergences", c.divergences},
              {"reinitialisations", c.reinitialisations}};
}

void runRdekfCommand(const RdekfOptions& o) {
  Progress progress(!o.quiet && !o.json);
  progress.quiet_ = o.quiet;
  // The measurement set-up: the recommended one for what the file holds
  // (core/orbit/rdekf_recommended.h), the thesis's with --thesis, the flags where given.
  const orbit::RdekfMeasurementSetup setup =
      rdekf::measurementSetup(o.filter, orbit::observationContent(rdekf::readObservationHeader(o.obs)));
  const orbit::RdekfConfig config = rdekf::buildConfig(o.filter, setup);
  progress.line("measurements " + setup.describe());
  std::string eph_text;
  progress.line("reading ephemeris");
  const std::unique_ptr<EphemerisSource> eph = rdekf::loadEphemeris(o.eph, &eph_text);
  progress.line("reading observations " + o.obs);
  const rdekf::Observations obs = rdekf::loadObservations(o.obs, *eph, setup.observable);
  if (obs.epochs.empty()) {
    throw Error(ErrorCode::kUnprocessable, "the observation file has no observation epochs",
                ErrorContext{o.obs, 0, 0, "epochs", ">= 1", "0"});
  }
  std::unique_ptr<rdekf::Truth> truth;
  if (!o.truth.empty()) {
    progress.line("reading truth " + o.truth);
    truth = std::make_unique<rdekf::Truth>(rdekf::loadTruth(o.truth, o.truth_sat));
  }
  const Instant first = obs.epochs.front().t;
  const Instant start = o.start.empty() ? first : Instant::parseIso8601(o.start);
  Instant stop = o.stop.empty() ? obs.epochs.back().t : Instant::parseIso8601(o.stop);
  if (o.span_h > 0.0) stop = start + Duration::hours(o.span_h);
  // The arc frame at the start: Earth orientation from --eop (none: UT1 = UTC, no polar motion).
  const api::EopUse eop = commandEop(o.eop_file, 0.0, start);
  progress.line(eop.describe());
  const orbit::ArcFrame frame(start, eop.eop);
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
    throw Error(ErrorCode::kUnprocessable, "no observation epoch between --start and --stop",
                ErrorContext{o.obs, 0, 0, "start/stop", first.toIso8601(0) + " .. " + obs.epochs.back().t.toIso8601(0),
                             start.toIso8601(0) + " .. " + stop.toIso8601(0)});
  }
  orbit::MeasurementSchedule schedule;
  if (!o.schedule.empty()) {
    schedule = orbit::MeasurementSchedule::windows(rdekf::readScheduleCsv(o.schedule), o.ttff);
  } else if (o.meas_interval > 0.0) {
    schedule = orbit::MeasurementSchedule::thesisInterval(o.meas_interval, start, o.ttff);
  }
  // The first usable epoch for the initial condition: the schedule's first.
  std::vector<Instant> times;
  for (const auto& e : epochs) times.push_back(e.t);
  const std::vector<bool> sel = schedule.select(times);
  std::size_t i0 = 0;
  while (i0 < epochs.size() && !sel[i0]) ++i0;
  if (i0 == epochs.size()) {
    throw Error(ErrorCode::kUnprocessable, "the schedule allows no observation epoch in the span",
                ErrorContext{o.schedule, 0, 0, "schedule", "a window after the first fix", schedule.describe()});
  }
  orbit::SpsFixOptions sps_options;
  sps_options.antenna_up_m = config.antenna_up_m;
  // GRAPHIC: the initial and restart fixes use C1 too (so that `--observable
  // graphic` on a dual-frequency file uses L1 only; c1 keeps the auto SPS
  // of the thesis runs and their figures).
  if (setup.observable == orbit::PseudorangeObservable::kGraphicC1) {
    sps_options.sps.observable = SpsObservable::kC1;
  }
  const orbit::InitialCondition ic = makeInitialCondition(o, sps_epochs, i0, obs, *eph, sps_options, truth.get(), eop.eop);
  // SPS fixes where the receiver tracks or a fix is scheduled, to restart
  // from after a divergence (about 0.1 s for a day of 10 s epochs).
  orbit::SpsFixSeries reinit_fixes;
  if (o.reinit == "sps") {
    progress.line("SPS fixes for re-initialisation");
    std::size_t k = 0;
    reinit_fixes = orbit::computeSpsFixes(sps_epochs, obs.sps_availability, *eph, sps_options, [&](const Instant& t) {
      while (k < times.size() && times[k] < t) ++k;
      const bool scheduled = k < times.size() && times[k] == t && sel[k];
      return scheduled || schedule.receiverTracking(t);
    });
  }
  const orbit::SpsFixReinit reinit(reinit_fixes);

  orbit::RdekfRunOptions ro;
  ro.start = start;
  ro.stop = stop;
  ro.output_step_s = config.step_s;
  ro.smooth = o.smooth;
  ro.store_residuals = !o.residuals.empty();
  ro.carrier_smoothing = setup.carrierSmoothing();
  ro.progress = [&](double f) { progress.fraction("filtering", f); };
  progress.line(config.describe() + "; " + schedule.describe() + "; IC " + ic.description);
  const auto t0 = std::chrono::steady_clock::now();
  const orbit::RdekfRunResult run = orbit::runRdekf(config, frame, epochs, schedule, ic, ro,
                                                        o.reinit == "sps" ? &reinit : nullptr);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.done();

  if (!o.out.empty()) {
    std::ofstream f(o.out);
    if (!f) throw Error(ErrorCode::kIo, "cannot write the states file", ErrorContext{o.out, 0, 0, "out", "", ""});
    writeStatesCsv(f, o.smooth ? run.smoothed : run.states, run.epochs, truth.get(),
                   std::string(o.smooth ? "RTS smoother" : "RDEKF") + ": " + run.config + "; " + run.schedule + "; IC " +
                       ic.description + "; observations " + o.obs + " (" + obs.observable + "); " + eph_text);
  }
  if (!o.residuals.empty()) {
    std::ofstream f(o.residuals);
    if (!f) throw Error(ErrorCode::kIo, "cannot write the residuals file", ErrorContext{o.residuals, 0, 0, "", "", ""});
    writeResidualsCsv(f, run.epochs);
  }

  json j;
  j["observations"] = o.obs;
  j["ephemeris"] = eph_text;
  j["observable"] = obs.observable;
  j["measurement_setup"] = {{"preset", orbit::rdekfPresetName(setup.preset)},
                            {"observable", orbit::pseudorangeObservableName(setup.observable)},
                            {"observable_reason", setup.observable_reason},
                            {"antenna_up_m", setup.antenna_up_m},
                            {"antenna_source", setup.antenna_source},
                            {"carrier_smoothing_s", setup.carrier_smoothing_s},
                            {"sigma_pseudorange_m", setup.sigma_pseudorange_m},
                            {"description", setup.describe()}};
  j["config"] = run.config;
  j["schedule"] = run.schedule;
  j["duty_cycle"] = run.duty_cycle;
  j["initial_condition"] = ic.description;
  j["initial_condition_kind"] = orbit::initialConditionKindName(ic.kind);
  j["initial_condition_gpst"] = formatGpsTime(ic.t, 3);
  if (o.reinit == "sps") j["reinit_fixes"] = reinit_fixes.description;
  j["start_gpst"] = formatGpsTime(start, 3);
  j["stop_gpst"] = formatGpsTime(stop, 3);
  j["eop"] = eop.toJson();
  j["states"] = run.states.size();
  j["epochs_available"] = run.epochs_available;
  j["epochs_scheduled"] = run.epochs_scheduled;
  j["counters"] = countersJson(run.counters);
  j["measurement_building"] = {{"satellites_seen", obs.stats.satellites_seen},
                               {"missing_observable", obs.stats.missing_observable},
                               {"bad_pseudorange", obs.stats.bad_pseudorange},
                               {"usable", obs.stats.usable}};
  j["run_seconds"] = run_s;
  if (ro.carrier_smoothing) {
    j["carrier_smoothing"] = {{"window_s", ro.carrier_smoothing->window_s},
                              {"smoothed", run.smoothing.smoothed},
                              {"raw", run.smoothing.raw},
                              {"arcs", run.smoothing.arcs_started},
                              {"slips_lli", run.smoothing.slips_lli},
                              {"slips_code", run.smoothing.slips_code},
                              {"slips_geometry_free", run.smoothing.slips_gf},
                              {"gaps", run.smoothing.gaps}};
  }
  if (!o.out.empty()) j["states_file"] = o.out;
  if (truth) {
    const orbit::TruthFunction tf = truth->function();
    j["truth"] = truth->path + " (" + truth->kind + ")";
    j["filter_error"] = errorJson(orbit::summarizeErrors(run.states, tf));
    if (o.smooth) j["smoother_error"] = errorJson(orbit::summarizeErrors(run.smoothed, tf));
    const orbit::ConvergenceTime c = orbit::convergenceTime(run.states, tf, o.convergence_m, o.convergence_hold_s);
    StateItrf t_ic;
    if (truth->at(ic.t, t_ic)) {
      j["initial_error"] = {{"pos_m", (ic.x.segment<3>(orbit::kIdxPos) - t_ic.r_m).norm()},
                            {"vel_mps", (ic.x.segment<3>(orbit::kIdxVel) - t_ic.v_mps).norm()}};
    }
    j["convergence"] = {{"threshold_m", c.threshold_m},
                        {"hold_s", c.hold_s},
                        {"converged", c.converged},
                        {"first_below_s", c.first_below_s},
                        {"stays_below_s", c.stays_below_s}};
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("RDEKF  %s\n", run.config.c_str());
  std::printf("data   %s, %s, %s\n", o.obs.c_str(), obs.observable.c_str(), eph_text.c_str());
  std::printf("set-up %s\n", setup.describe().c_str());
  std::printf("span   %s .. %s, %zu states; %s (duty cycle %.1f %%)\n", formatGpsTime(start).c_str(),
              formatGpsTime(stop).c_str(), run.states.size(), run.schedule.c_str(), 100.0 * run.duty_cycle);
  std::printf("IC     %s\n", ic.description.c_str());
  const orbit::RdekfCounters& c = run.counters;
  std::printf("epochs %lld available, %lld scheduled, %lld updated, %lld rejected, %lld too few satellites\n",
              static_cast<long long>(run.epochs_available), static_cast<long long>(run.epochs_scheduled),
              static_cast<long long>(c.epochs_updated), static_cast<long long>(c.epochs_rejected),
              static_cast<long long>(c.epochs_too_few));
  std::printf("pseudoranges %lld used, %lld gated, %lld excluded (w-test), %lld masked; %lld clock resets, %lld prior inflations, %lld "
              "divergences, %lld re-initialisations\n",
              static_cast<long long>(c.pseudoranges_used), static_cast<long long>(c.pseudoranges_gated),
              static_cast<long long>(c.pseudoranges_excluded), static_cast<long long>(c.pseudoranges_masked),
              static_cast<long long>(c.clock_resets), static_cast<long long>(c.prior_inflations), static_cast<long long>(c.divergences),
              static_cast<long long>(c.reinitialisations));
  std::printf("run    %.3f s\n", run_s);
  if (ro.carrier_smoothing) {
    const orbit::CarrierSmoothingStats& cs = run.smoothing;
    std::printf("carrier smoothing %.0f s: %lld smoothed, %lld raw; %lld arcs (%lld LLI, %lld code, %lld geometry-free "
                "slips, %lld gaps)\n",
                ro.carrier_smoothing->window_s, cs.smoothed, cs.raw, cs.arcs_started, cs.slips_lli, cs.slips_code,
                cs.slips_gf, cs.gaps);
  }
  if (truth) {
    auto row = [](const char* name, const json& e) {
      std::printf("%-9s 3D position RMSE %8.3f m (max %9.3f m at %s), velocity RMSE %8.5f m/s (max %8.4f m/s); "
                  "R/A/C RMS %.2f/%.2f/%.2f m, mean %.2f/%.2f/%.2f m\n",
                  name, e["pos_rmse_m"].get<double>(), e["pos_max_m"].get<double>(),
                  e["pos_max_at"].get<std::string>().c_str(), e["vel_rmse_mps"].get<double>(),
                  e["vel_max_mps"].get<double>(), e["radial_rms_m"].get<double>(), e["along_rms_m"].get<double>(),
                  e["cross_rms_m"].get<double>(), e["radial_mean_m"].get<double>(), e["along_mean_m"].get<double>(),
                  e["cross_mean_m"].get<double>());
    };
    std::printf("truth  %s\n", j["truth"].get<std::string>().c_str());
    row("filter", j["filter_error"]);
    if (o.smooth) row("smoother", j["smoother_error"]);
    if (j.contains("initial_error")) {
      std::printf("IC error %.3f m, %.4f m/s\n", j["initial_error"]["pos_m"].get<double>(),
                  j["initial_error"]["vel_mps"].get<double>());
    }
    const json& cv = j["convergence"];
    if (cv["converged"].get<bool>()) {
      std::printf("convergence: below %.1f m after %.0f s, staying below (for %.0f s) from %.0f s\n",
                  cv["threshold_m"].get<double>(), cv["first_below_s"].get<double>(), cv["hold_s"].get<double>(),
                  cv["stays_below_s"].get<double>());
    } else {
      std::printf("convergence: never below %.1f m for %.0f s\n", cv["threshold_m"].get<double>(),
                  cv["hold_s"].get<double>());
    }
  }
}

void setupRdekf(CLI::App& app) {
  auto o = std::make_shared<RdekfOptions>();
  CLI::App* cmd = app.add_subcommand(
      "rdekf",
      "Reduced-dynamic EKF orbit determination from GPS pseudoranges (thesis Sec. 3.4, Algorithms 3.3-3.4):\n"
      "Cowell/RK4 prediction at 1 s, pseudorange updates at the scheduled epochs, Joseph covariance update,\n"
      "innovation gating, post-fit exclusion, clock-jump and divergence handling; optional RTS smoother.\n"
      "Defaults: the recommended measurement set-up for the file (P1/P2 ionosphere-free when present, else\n"
      "GRAPHIC (C1 + L1 phase)/2 with a float ambiguity per tracking arc when C1 and L1 exist (single-frequency\n"
      "receivers; --observable graphic), else C1; antenna offset from the header or the satellite, GRACE A/B\n"
      "0.45 m; carrier smoothing 300 s for the code observables); --thesis gives the thesis's raw C1 without\n"
      "antenna offset or smoothing.\n"
      "Example (GRACE-A, whole day, 10 s measurements, thesis TBJ2 model, error against the truth orbit):\n"
      "  ogns rdekf --obs ../shared/data/grace-a-2007-080/graa0800.07o.gz \\\n"
      "             --nav ../shared/data/grace-a-2007-080/brdc0800.07n.gz --model tbj2 --meas-interval 10 \\\n"
      "             --truth ../shared/data/grace-a-2007-080/GRAA_07_080.sp3.gz --ic sps-tdcp --out states.csv\n"
      "Duty cycling: --meas-interval 810 (one epoch every 810 s, thesis Eq. 3.17) or --schedule windows.csv\n"
      "(lines 'gps_on,gps_off' in ISO 8601 UTC; first fix --ttff seconds after switch-on).");
  cmd->add_option("--obs", o->obs, "receiver observations: RINEX 2/3/4, .gz or Hatanaka (.d / .crx)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--nav", o->eph.nav, "broadcast GPS navigation (RINEX nav)")->check(CLI::ExistingFile);
  cmd->add_option("--sp3", o->eph.sp3, "precise GPS orbits instead of --nav (SP3; several files merge)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--clk", o->eph.clk, "precise GPS clocks with --sp3 (RINEX clock)")->check(CLI::ExistingFile);
  rdekf::addFilterOptions(cmd, o->filter);
  cmd->add_option("--meas-interval", o->meas_interval,
                  "use one measurement epoch every N seconds (thesis duty cycle, Eq. 3.17); 0 = every epoch")
      ->check(CLI::Range(0.0, 86400.0));
  cmd->add_option("--schedule", o->schedule, "receiver on/off windows CSV (gps_on,gps_off in ISO 8601 UTC)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--ttff", o->ttff, "time to first fix after switch-on [s]")->capture_default_str();
  cmd->add_option("--ic", o->ic,
                  "initial condition: sps-tdcp (SPS position + carrier-phase velocity), sps (two SPS fixes), sps-sgp4\n"
                  "(SPS position + SGP4 velocity, needs --tle), sgp4 (--tle), truth (from --truth, perturbed by --ic-error)")
      ->check(CLI::IsMember({"truth", "sps", "sps-sgp4", "sps-tdcp", "sgp4"}))
      ->capture_default_str();
  cmd->add_option("--reinit", o->reinit,
                  "after a divergence restart from the SPS fix of the epoch (sps) or only reset the covariance (none)")
      ->check(CLI::IsMember({"sps", "none"}))
      ->capture_default_str();
  cmd->add_option("--ic-error", o->ic_error, "truth IC offsets: 3D position [m] and velocity [m/s]")
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--tle", o->tle, "TLE file for --ic sgp4 / sps-sgp4 (the set closest to the start is used)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--norad", o->norad, "NORAD id of the satellite in --tle (default: the file's first)");
  cmd->add_option("--start", o->start, "first output time (ISO 8601 UTC); default: the first epoch");
  cmd->add_option("--stop", o->stop, "last output time (ISO 8601 UTC); default: the last epoch");
  cmd->add_option("--span", o->span_h, "span from the start [h] (instead of --stop)")->check(CLI::Range(0.0, 240.0));
  cmd->add_flag("--smooth", o->smooth, "run the RTS smoother too; --out then holds the smoothed states");
  cmd->add_option("--out", o->out, "states CSV at every filter step (with per-epoch statistics)");
  cmd->add_option("--residuals", o->residuals, "per-satellite residuals CSV");
  cmd->add_option("--eop", o->eop_file, kEopOptionHelp);
  cmd->add_option("--truth", o->truth, "truth orbit: SP3 of the LEO or the GRACE-B truth CSV")->check(CLI::ExistingFile);
  cmd->add_option("--truth-sat", o->truth_sat, "satellite id in the truth SP3 (default: its first LEO, e.g. L09)");
  cmd->add_option("--convergence", o->convergence_m, "convergence threshold of the 3D error [m]")->capture_default_str();
  cmd->add_option("--convergence-hold", o->convergence_hold_s, "how long the error must stay below it [s]")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print a JSON summary instead of the text summary");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress lines on stderr");
  cmd->callback([o] { runRdekfCommand(*o); });
}

const CommandRegistrar kRegistrar{"rdekf", 60, &setupRdekf};

}  // namespace
}  // namespace ogns::server
