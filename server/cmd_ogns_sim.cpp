// `ogns ogns-sim`: the OGNS switching run of thesis Sec. 4.2 on a real day
// (core/ogns/ogns_simulation.h): the coarse navigator SGP4 (a TLE given, or
// fitted here to the SPS fixes of a span of the same file: the GRACE-A day
// has no NORAD TLE), the fine navigator the RDEKF initialised at each
// window's first SPS fix (core/ogns/rdekf_fine_navigator.h), the receiver
// schedule from the predicted flybys (core/ogns/duty_cycle_schedule.h), and
// the scoring against the truth orbit in the layout of thesis Tables 2-3 and
// 15-17. Runs one schedule per target (the thesis's single-target tables)
// and/or one for all targets together, for each elevation mask asked for.
// Reading, formatting and progress only; no algorithm lives here.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/gnss/gnss_time_system.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "core/ogns/ogns_simulation.h"
#include "core/ogns/rdekf_fine_navigator.h"
#include "core/orbit/rdekf_measurements.h"
#include "core/orbit/tle_fit.h"
#include "ingest/rinex_obs_reader.h"
#include "ingest/tle.h"
#include "server/cmd_rdekf_inputs.h"
#include "server/command_registry.h"
#include "server/flyby_inputs.h"

namespace ogns::server {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct SimFlags {
  std::string obs, truth, truth_sat, tle;
  std::vector<std::string> nav, sp3, clk;
  std::string fit_from, fit_to;
  std::string write_tle;
  std::string targets_file;
  std::vector<std::string> targets;
  std::vector<double> masks{0.0};
  std::string runs = "both";
  std::string predictor = "exact";
  std::string start, stop;
  double buffer_s = 60.0, ttff_s = 180.0, min_off_gap_s = 600.0, power_w = 1.0;
  double sigma0_s = 0.1, rate_s_per_day = 0.5, k_sigma = 3.0;
  double meas_interval_s = 10.0, output_step_s = 1.0;
  double sps_separability_sigmas = SpsOptions{}.raim.separability_sigmas;  // first-fix SPS (0 = no separability check)
  double exclusion_memory_s = RdekfFineNavigatorConfig{}.exclusion_memory_s;
  rdekf::FilterFlags filter;
  bool flybys = false, json = false, quiet = false;
  std::string output;
};

struct DayData {
  std::unique_ptr<EphemerisSource> gps;
  std::string gps_description;
  std::vector<SpsEpoch> sps;
  SpsAvailability availability;
  std::vector<orbit::MeasurementEpoch> epochs;
  orbit::MeasurementBuildStats stats;
};

// The receiver file once, into both the SPS epochs (first fixes, TLE fit)
// and the RDEKF measurement epochs.
DayData loadDay(const SimFlags& o, const orbit::PseudorangeObservable observable,
                const std::function<void(const std::string&)>& progress) {
  DayData d;
  progress("reading GPS ephemerides");
  d.gps = rdekf::loadEphemeris({o.nav, o.sp3, o.clk}, &d.gps_description);
  progress("reading observations " + o.obs);
  ingest::RinexObsReader reader = ingest::RinexObsReader::open(o.obs);
  const SpsMeasurementExtractor extractor(reader.header());
  d.availability = extractor.availability();
  orbit::MeasurementBuildOptions mo;
  mo.observable = observable;
  orbit::MeasurementBuilder builder(reader.header(), *d.gps, mo);
  ObservationEpoch ep;
  SpsEpoch se;
  orbit::MeasurementEpoch me;
  while (reader.next(ep)) {
    extractor.extract(ep, se);
    if (!se.sats.empty()) d.sps.push_back(se);
    if (builder.build(ep, me)) d.epochs.push_back(me);
  }
  d.stats = builder.stats();
  if (d.sps.empty() || d.epochs.empty()) {
    throw Error(ErrorCode::kUnprocessable, "the observation file has no GPS epochs", {.file = o.obs});
  }
  return d;
}

struct Coarse {
  sgp4::MeanElements elements;
  std::string description;  // for every report
  std::array<std::string, 2> tle;
};

// A TLE fitted to the SPS fixes of [from, to] (a fresh best-mode solver over
// that span only; validated fixes; B* fixed at 0 for arcs under 12 h, as
// `ogns tle-fit` does), rounded to the TLE's columns.
Coarse fitCoarse(const DayData& d, const Instant& from, const Instant& to,
                 const std::function<void(const std::string&)>& progress) {
  SpsSolver solver(*d.gps, SpsOptions{}, d.availability);
  SpsSolution sol;
  std::vector<orbit::TleFitSample> samples;
  for (const SpsEpoch& e : d.sps) {
    if (e.t_tag < from) continue;
    if (to < e.t_tag) break;
    if (!solver.solve(e, sol)) continue;
    if (sol.quality != SpsQuality::kValidated && sol.quality != SpsQuality::kValidatedAfterExclusion) continue;
    samples.push_back({sol.t_gps, sol.r_itrf_m,
                       sol.has_velocity ? std::optional<Eigen::Vector3d>(sol.v_itrf_mps) : std::nullopt});
  }
  if (samples.size() < 4) {
    throw Error(ErrorCode::kUnprocessable, "fewer than 4 validated SPS fixes in the TLE fit span",
                {.field = "fit-from", .expected = ">= 4 fixes", .got = std::to_string(samples.size())});
  }
  const double span_h = (samples.back().t - samples.front().t).toSeconds() / 3600.0;
  orbit::TleFitOptions fo;
  fo.fit_bstar = span_h >= 12.0;
  fo.identity.catalog_number = 99999;
  fo.identity.classification = 'U';
  progress("fitting a TLE to " + std::to_string(samples.size()) + " SPS fixes " + formatGpsTime(samples.front().t) +
           " .. " + formatGpsTime(samples.back().t));
  const orbit::TleFitResult r = orbit::fitTle(samples, fo);
  Coarse c;
  c.tle = ingest::formatTle(r.elements);
  c.elements = ingest::parseTle(c.tle[0], c.tle[1]).elements;
  const orbit::TleFitResiduals res = orbit::tleResiduals(c.elements, samples, fo.eop, &r.rejected);
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "SGP4 from a TLE fitted to %zu SPS fixes of %s .. %s (no NORAD TLE for this day): RMS %.0f m, "
                "max %.0f m, %zu outliers, B* %s",
                res.used, formatGpsTime(samples.front().t).c_str(), formatGpsTime(samples.back().t).c_str(),
                res.rms_position_m, res.max_position_m, r.rejected_count, fo.fit_bstar ? "fitted" : "fixed at 0");
  c.description = buf;
  return c;
}

FlybyPredictorKind predictorKind(const std::string& s) {
  if (s == "exact") return FlybyPredictorKind::kExact;
  if (s == "thesis") return FlybyPredictorKind::kThesis;
  if (s == "thesis-spherical") return FlybyPredictorKind::kThesisSpherical;
  throw Error(ErrorCode::kInvalidArgument, "unknown --predictor",
              {.field = "predictor", .expected = "exact, thesis or thesis-spherical", .got = s});
}

struct Run {
  double mask_deg = 0.0;
  std::string kind;  // "single" or "all"
  std::vector<Target> targets;
  OgnsRunResult result;
  std::vector<RdekfFineNavigator::WindowRecord> windows;
};

nlohmann::ordered_json runJson(const Run& r, bool with_flybys, const ItrfEphemeris& truth) {
  const OgnsRunResult& x = r.result;
  nlohmann::ordered_json j;
  j["mask_deg"] = r.mask_deg;
  j["schedule"] = r.kind;
  j["flybys"] = x.flyby_count;
  j["covered"] = x.covered_count;
  j["missed"] = x.flyby_count - x.covered_count;
  j["unscored"] = x.unscored.size();
  j["windows"] = x.schedule.windows.size();
  j["on_min"] = x.schedule.on_seconds / 60.0;
  j["duty_cycle_pct"] = 100.0 * x.schedule.duty_cycle;
  j["energy_wh"] = x.schedule.energy_wh;
  j["pooled_pos_rmse_m"] = x.pooled_pos_rmse_m;
  j["pooled_vel_rmse_mps"] = x.pooled_vel_rmse_mps;
  j["max_pos_m"] = x.max_pos_m;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const TargetSummary& t : x.targets) {
    rows.push_back({{"target", t.name},
                    {"flybys", t.flybys},
                    {"covered", t.covered},
                    {"missed", t.missed},
                    {"on_min", t.on_min},
                    {"off_min", t.off_min},
                    {"duty_cycle_pct", 100.0 * t.duty_cycle},
                    {"mean_duration_min", t.mean_duration_min},
                    {"mean_pos_rmse_m", t.mean_pos_rmse_m},
                    {"mean_pos_max_m", t.mean_pos_max_m},
                    {"worst_pos_max_m", t.worst_pos_max_m},
                    {"mean_vel_rmse_mps", t.mean_vel_rmse_mps},
                    {"mean_vel_max_mps", t.mean_vel_max_mps}});
  }
  j["targets"] = rows;
  if (with_flybys) {
    nlohmann::ordered_json fl = nlohmann::ordered_json::array();
    for (const FlybyResult& f : x.flybys) {
      fl.push_back({{"target", r.targets[f.target].name},
                    {"rise_utc", f.truth.rise.toIso8601(1)},
                    {"set_utc", f.truth.set.toIso8601(1)},
                    {"duration_min", f.truth.durationSeconds() / 60.0},
                    {"max_elevation_deg", f.truth.max_elevation_rad / kDeg},
                    {"predicted", f.predicted},
                    {"rise_error_s", f.rise_error_s},
                    {"set_error_s", f.set_error_s},
                    {"covered", f.covered},
                    {"window", f.window},
                    {"fine_lead_s", f.fine_lead_s},
                    {"samples", f.samples},
                    {"fine_samples", f.fine_samples},
                    {"pos_rmse_m", f.pos_rmse_m},
                    {"pos_max_m", f.pos_max_m},
                    {"vel_rmse_mps", f.vel_rmse_mps},
                    {"vel_max_mps", f.vel_max_mps}});
    }
    j["flyby_list"] = fl;
    nlohmann::ordered_json ws = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < x.schedule.windows.size(); ++k) {
      const ReceiverWindow& w = x.schedule.windows[k];
      nlohmann::ordered_json jw{{"gps_on_utc", w.gps_on.toIso8601(0)},
                                {"ods_fine_utc", w.fine_start.toIso8601(0)},
                                {"ods_coarse_utc", w.fine_end.toIso8601(0)},
                                {"gps_off_utc", w.gps_off.toIso8601(0)},
                                {"on_min", w.onSeconds() / 60.0},
                                {"fine", k < x.arcs.size() ? x.arcs[k].note : ""}};
      // The fix the RDEKF started from, against the truth (diagnostics of the IC).
      // (The navigator keeps a record per run() call; windows shorter than the TTFF have none.)
      const auto rec = std::find_if(r.windows.begin(), r.windows.end(),
                                    [&](const RdekfFineNavigator::WindowRecord& c) { return c.gps_on == w.gps_on; });
      if (rec != r.windows.end() && rec->ic_satellites > 0) {
        const RdekfFineNavigator::WindowRecord& wr = *rec;
        jw["ic_rejected"] = wr.ic_rejected;
        const StateItrf t = truth.stateAt(wr.ic_t);
        jw["ic_utc"] = wr.ic_t.toIso8601(0);
        jw["ic_satellites"] = wr.ic_satellites;
        jw["ic_pdop"] = wr.ic_pdop;
        jw["suspects_in"] = wr.suspects_in;
        jw["suspects_out"] = wr.suspects_out;
        jw["ic_residual_rms_m"] = wr.ic_residual_rms_m;
        jw["ic_velocity_rms"] = wr.ic_velocity_rms;
        jw["ic_pos_err_m"] = (wr.ic_r_itrf_m - t.r_m).norm();
        jw["ic_vel_err_mps"] = (wr.ic_v_itrf_mps - t.v_mps).norm();
      }
      ws.push_back(jw);
    }
    j["window_list"] = ws;
  }
  return j;
}

void printRun(FILE* out, const Run& r, bool with_flybys) {
  const OgnsRunResult& x = r.result;
  std::fprintf(out, "\n== mask %.0f deg, %s ==\n", r.mask_deg,
               r.kind == "single" ? "one schedule per target (thesis Tables 2-3)"
                                  : "one schedule for all targets together");
  std::fprintf(out, "%-16s %6s %7s %6s %9s %9s %7s %9s %9s %9s %9s %9s\n", "target", "flybys", "covered", "missed",
               "on [min]", "off [min]", "duty %", "dur [min]", "rmse [m]", "max [m]", "vrmse m/s", "vmax m/s");
  for (const TargetSummary& t : x.targets) {
    std::fprintf(out, "%-16s %6zu %7zu %6zu %9.1f %9.1f %7.2f %9.2f %9.2f %9.2f %9.4f %9.4f\n", t.name.c_str(),
                 t.flybys, t.covered, t.missed, t.on_min, t.off_min, 100.0 * t.duty_cycle, t.mean_duration_min,
                 t.mean_pos_rmse_m, t.mean_pos_max_m, t.mean_vel_rmse_mps, t.mean_vel_max_mps);
  }
  std::fprintf(out,
               "total: %zu of %zu flybys covered (%zu not scored: rise within TTFF + buffer of the start or cut by the "
               "stop); flyby position RMSE %.2f m (pooled), max %.2f m; velocity RMSE %.4f m/s\n",
               x.covered_count, x.flyby_count, x.unscored.size(), x.pooled_pos_rmse_m, x.max_pos_m,
               x.pooled_vel_rmse_mps);
  if (r.kind == "all") {
    std::fprintf(out, "schedule: %zu windows, receiver on %.1f min (duty cycle %.2f %%, GPS_ON to GPS_OFF)\n",
                 x.schedule.windows.size(), x.schedule.on_seconds / 60.0, 100.0 * x.schedule.duty_cycle);
  }
  if (!with_flybys) return;
  std::fprintf(out, "  %-16s %-21s %8s %8s %7s %7s %5s %9s %9s\n", "target", "true rise (UTC)", "dur min", "max el",
               "rise e", "set e", "cov", "rmse [m]", "max [m]");
  for (const FlybyResult& f : x.flybys) {
    std::fprintf(out, "  %-16s %-21s %8.2f %8.1f %7.2f %7.2f %5s %9.2f %9.2f\n", r.targets[f.target].name.c_str(),
                 f.truth.rise.toIso8601(1).c_str(), f.truth.durationSeconds() / 60.0,
                 f.truth.max_elevation_rad / kDeg, f.rise_error_s, f.set_error_s, f.covered ? "yes" : "NO",
                 f.pos_rmse_m, f.pos_max_m);
  }
}

void runSim(SimFlags o) {
  auto progress = [&](const std::string& s) {
    if (!o.quiet) std::fprintf(stderr, "ogns-sim: %s\n", s.c_str());
  };
  if (o.obs.empty() || o.truth.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "give the day: --obs RINEX_OBS --nav RINEX_NAV --truth SP3",
                {.field = "obs", .expected = "--obs and --truth"});
  }
  if (o.runs != "single" && o.runs != "all" && o.runs != "both") {
    throw Error(ErrorCode::kInvalidArgument, "unknown --runs",
                {.field = "runs", .expected = "single, all or both", .got = o.runs});
  }
  const FlybyPredictorKind predictor = predictorKind(o.predictor);
  std::vector<Target> base;
  if (!o.targets_file.empty()) base = flyby::readTargets(o.targets_file, 0.0);
  for (const std::string& t : o.targets) base.push_back(flyby::parseTargetArgument(t, 0.0));
  if (base.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "no targets: give --targets FILE or --target Name:lat,lon",
                {.field = "targets"});
  }
  // The measurement set-up of the fine navigator: the recommended one for
  // the file (core/orbit/rdekf_recommended.h), --thesis, or the flags.
  const orbit::RdekfMeasurementSetup setup =
      rdekf::measurementSetup(o.filter, orbit::observationContent(rdekf::readObservationHeader(o.obs)));
  progress("measurements " + setup.describe());
  const orbit::RdekfConfig filter = rdekf::buildConfig(o.filter, setup);
  const DayData d = loadDay(o, setup.observable, progress);

  const auto truth = flyby::readOrbitFile(o.truth, o.truth_sat);
  const Instant day0 = d.epochs.front().t, day1 = d.epochs.back().t;
  Instant start = o.start.empty() ? std::max(day0, truth->begin()) : flyby::parseTimeArgument(o.start, "--start");
  Instant stop = o.stop.empty() ? std::min(day1, truth->end()) : flyby::parseTimeArgument(o.stop, "--stop");
  if (!(start < stop)) {
    throw Error(ErrorCode::kInvalidArgument, "the run needs --start before --stop inside the observations and truth",
                {.field = "start", .got = start.toIso8601(0) + " .. " + stop.toIso8601(0)});
  }

  // --- coarse navigator ---------------------------------------------------------
  Coarse coarse;
  if (!o.tle.empty()) {
    std::vector<sgp4::MeanElements> sets = flyby::readElementSets(o.tle);
    if (sets.size() != 1) {
      throw Error(ErrorCode::kInvalidArgument, "--tle must hold exactly one element set",
                  {.file = o.tle, .field = "tle", .got = std::to_string(sets.size()) + " sets"});
    }
    coarse.elements = sets.front();
    coarse.tle = ingest::formatTle(coarse.elements);
    coarse.description = "SGP4 from " + o.tle;
  } else {
    const Instant from = o.fit_from.empty() ? day0 : flyby::parseTimeArgument(o.fit_from, "--fit-from");
    const Instant to = o.fit_to.empty() ? from + Duration::hours(3.0) : flyby::parseTimeArgument(o.fit_to, "--fit-to");
    coarse = fitCoarse(d, from, to, progress);
  }
  progress("coarse navigator: " + coarse.description);
  if (!o.write_tle.empty()) {
    FILE* f = std::fopen(o.write_tle.c_str(), "w");
    if (!f) throw Error(ErrorCode::kIo, "cannot write the TLE file", {.file = o.write_tle});
    std::fprintf(f, "%s\n%s\n", coarse.tle[0].c_str(), coarse.tle[1].c_str());
    std::fclose(f);
  }
  const double lead_s = o.buffer_s + o.ttff_s + 600.0;
  const Sgp4Ephemeris sgp4(coarse.elements, start - Duration::seconds(lead_s), stop + Duration::seconds(lead_s));

  // --- the runs -------------------------------------------------------------------
  OgnsConfig cfg;
  cfg.start = start;
  cfg.stop = stop;
  cfg.predictor = predictor;
  cfg.output_step_s = o.output_step_s;
  cfg.coarse_period_s = sgp4.periodSeconds();
  cfg.schedule.buffer_s = o.buffer_s;
  cfg.schedule.ttff_s = o.ttff_s;
  cfg.schedule.min_off_gap_s = o.min_off_gap_s;
  cfg.schedule.receiver_power_w = o.power_w;
  cfg.schedule.timing = {o.sigma0_s, o.rate_s_per_day, 0.0, o.k_sigma};
  cfg.schedule.ephemeris_epoch = coarse.elements.epoch();
  cfg.schedule.ephemeris_source = sgp4.describe();
  RdekfFineNavigatorConfig fc;
  fc.filter = filter;
  fc.smoothing = setup.carrierSmoothing();
  fc.measurement_interval_s = o.meas_interval_s;
  fc.grid_start = start;
  fc.sps.raim.separability = o.sps_separability_sigmas > 0.0;
  if (fc.sps.raim.separability) fc.sps.raim.separability_sigmas = o.sps_separability_sigmas;
  fc.exclusion_memory_s = o.exclusion_memory_s;

  std::vector<Run> runs;
  for (double mask : o.masks) {
    std::vector<Target> targets = base;
    for (Target& t : targets) t.min_elevation_rad = mask * kDeg;
    std::vector<std::vector<Target>> sets;
    std::vector<std::string> kinds;
    if (o.runs != "all")
      for (const Target& t : targets) {
        sets.push_back({t});
        kinds.push_back("single");
      }
    if (o.runs != "single" && (targets.size() > 1 || o.runs == "all")) {
      sets.push_back(targets);
      kinds.push_back("all");
    }
    for (std::size_t k = 0; k < sets.size(); ++k) {
      progress("mask " + std::to_string(static_cast<int>(mask)) + " deg: " +
               (kinds[k] == "single" ? sets[k].front().name : "all " + std::to_string(sets[k].size()) + " targets"));
      RdekfFineNavigator fine(*d.gps, d.sps, d.availability, d.epochs, fc);
      Run r;
      r.mask_deg = mask;
      r.kind = kinds[k];
      r.targets = sets[k];
      r.result = runOgns(sgp4, fine, *truth, r.targets, cfg, sgp4.describe());
      r.windows = fine.windows();
      runs.push_back(std::move(r));
    }
  }

  // --- report -----------------------------------------------------------------------
  FILE* out = stdout;
  std::unique_ptr<FILE, int (*)(FILE*)> file(nullptr, std::fclose);
  if (!o.output.empty() && o.output != "-") {
    file.reset(std::fopen(o.output.c_str(), "w"));
    if (!file) throw Error(ErrorCode::kIo, "cannot write the output file", {.file = o.output});
    out = file.get();
  }
  const std::string fine_desc = runs.empty() ? "" : runs.front().result.fine;
  if (o.json) {
    nlohmann::ordered_json j;
    j["start_utc"] = start.toIso8601(0);
    j["stop_utc"] = stop.toIso8601(0);
    j["coarse"] = coarse.description;
    j["coarse_tle"] = {coarse.tle[0], coarse.tle[1]};
    j["fine"] = fine_desc;
    j["gps_ephemeris"] = d.gps_description;
    j["truth"] = truth->name();
    j["predictor"] = o.predictor;
    j["settings"] = {{"buffer_s", o.buffer_s},
                     {"ttff_s", o.ttff_s},
                     {"min_off_gap_s", o.min_off_gap_s},
                     {"measurement_interval_s", o.meas_interval_s},
                     {"output_step_s", o.output_step_s},
                     {"on_time", "GPS_ON to GPS_OFF, TTFF included"}};
    nlohmann::ordered_json jr = nlohmann::ordered_json::array();
    for (const Run& r : runs) jr.push_back(runJson(r, o.flybys, *truth));
    j["runs"] = jr;
    std::fprintf(out, "%s\n", j.dump(2).c_str());
    return;
  }
  std::fprintf(out, "OGNS run %s .. %s UTC (thesis Sec. 4.2)\n", start.toIso8601(0).c_str(), stop.toIso8601(0).c_str());
  std::fprintf(out, "coarse navigator: %s\n", coarse.description.c_str());
  std::fprintf(out, "fine navigator:   %s\n", fine_desc.c_str());
  std::fprintf(out, "GPS ephemerides:  %s\ntruth: %s\n", d.gps_description.c_str(), truth->name().c_str());
  std::fprintf(out,
               "predictor %s; receiver on from predicted rise - margin - %.0f s buffer - %.0f s TTFF to set + margin + "
               "%.0f s (on time GPS_ON to GPS_OFF, TTFF included); min off gap %.0f s\n",
               o.predictor.c_str(), o.buffer_s, o.ttff_s, o.buffer_s, o.min_off_gap_s);
  // Single-target runs together in one table per mask, then the joint runs.
  for (double mask : o.masks) {
    Run merged;
    merged.mask_deg = mask;
    merged.kind = "single";
    double sr = 0.0, sv = 0.0, n = 0.0;
    for (const Run& r : runs) {
      if (r.mask_deg != mask || r.kind != "single") continue;
      for (const TargetSummary& t : r.result.targets) merged.result.targets.push_back(t);
      for (FlybyResult f : r.result.flybys) {
        f.target = merged.targets.size();
        merged.result.flybys.push_back(f);
      }
      merged.targets.push_back(r.targets.front());
      merged.result.flyby_count += r.result.flyby_count;
      merged.result.covered_count += r.result.covered_count;
      for (const Pass& p : r.result.unscored) merged.result.unscored.push_back(p);
      merged.result.max_pos_m = std::max(merged.result.max_pos_m, r.result.max_pos_m);
      for (const FlybyResult& f : r.result.flybys) {
        if (!f.covered) continue;
        sr += f.pos_rmse_m * f.pos_rmse_m * f.samples;
        sv += f.vel_rmse_mps * f.vel_rmse_mps * f.samples;
        n += f.samples;
      }
    }
    if (n > 0.0) {
      merged.result.pooled_pos_rmse_m = std::sqrt(sr / n);
      merged.result.pooled_vel_rmse_mps = std::sqrt(sv / n);
    }
    if (!merged.targets.empty()) printRun(out, merged, o.flybys);
    for (const Run& r : runs)
      if (r.mask_deg == mask && r.kind == "all") printRun(out, r, o.flybys);
  }
}

void setupOgnsSim(CLI::App& app) {
  auto o = std::make_shared<SimFlags>();
  CLI::App* cmd = app.add_subcommand("ogns-sim", "the OGNS GPS duty-cycle run (thesis 4.2) on a real day, scored vs truth");
  cmd->footer(
      "Example (the GRACE-A day; the coarse TLE is fitted to the SPS fixes of the first 3 h):\n"
      "  D=../shared/data/grace-a-2007-080\n"
      "  ogns ogns-sim --obs $D/graa0800.07o.gz --nav $D/brdc0800.07n.gz --truth $D/GRAA_07_080.sp3.gz \\\n"
      "      --targets tests/data/targets/cities23.csv --mask 0 --mask 30 --flybys\n"
      "What happens: flybys are predicted from the coarse navigator (SGP4) from the first instant; the receiver is\n"
      "on from predicted rise - margin - buffer - TTFF to set + margin + buffer; in each window the RDEKF starts at\n"
      "the first validated SPS fix with a carrier-phase velocity and runs at --filter step with one measurement\n"
      "every --meas-interval s; the OGNS state is the RDEKF's in fine windows, SGP4's otherwise. Flybys are the\n"
      "exact predictor's on --truth; a flyby is covered when the RDEKF spans all of it. Errors are 3D vs truth\n"
      "at every --output-step in the flyby. --runs single: one schedule per target (thesis Tables 2-3), all: one\n"
      "for all targets together, both (default).");
  cmd->add_option("--obs", o->obs, "receiver observations: RINEX 2/3/4 or Hatanaka (.gz ok)");
  cmd->add_option("--nav", o->nav, "broadcast RINEX navigation file(s)");
  cmd->add_option("--sp3", o->sp3, "GPS precise orbits instead of --nav");
  cmd->add_option("--clk", o->clk, "RINEX clocks for --sp3");
  cmd->add_option("--truth", o->truth, "truth orbit of the receiver: SP3, GNV1B or truth CSV");
  cmd->add_option("--truth-sat", o->truth_sat, "satellite in the truth SP3 (default: its LEO)");
  cmd->add_option("--tle", o->tle, "coarse navigator TLE/OMM (default: fit one to the SPS fixes of --fit-from..--fit-to)");
  cmd->add_option("--fit-from", o->fit_from, "TLE fit span start (default: the first epoch)");
  cmd->add_option("--fit-to", o->fit_to, "TLE fit span end (default: 3 h after --fit-from)");
  cmd->add_option("--write-tle", o->write_tle, "write the coarse TLE to this file");
  cmd->add_option("--targets", o->targets_file, "target list (name,lat_deg,lon_deg[,height_m,...])");
  cmd->add_option("--target", o->targets, "a target Name:lat,lon[,height] (repeatable)");
  cmd->add_option("--mask", o->masks, "elevation mask(s) [deg], repeatable (default 0 = thesis)");
  cmd->add_option("--runs", o->runs, "single | all | both (default both)");
  cmd->add_option("--predictor", o->predictor, "exact (default), thesis or thesis-spherical");
  cmd->add_option("--start", o->start, "run start (default: first epoch; ISO 8601 UTC or '... GPST')");
  cmd->add_option("--stop", o->stop, "run stop (default: last epoch)");
  cmd->add_option("--buffer", o->buffer_s, "buffer before rise and after set [s] (default 60)");
  cmd->add_option("--ttff", o->ttff_s, "time to first fix [s] (default 180)");
  cmd->add_option("--min-off-gap", o->min_off_gap_s, "merge windows closer than this [s] (default 600)");
  cmd->add_option("--power", o->power_w, "receiver power [W] (default 1)");
  cmd->add_option("--timing-sigma0", o->sigma0_s, "coarse timing sigma at the TLE epoch [s] (default 0.1)");
  cmd->add_option("--timing-rate", o->rate_s_per_day, "its growth [s/day] (default 0.5)");
  cmd->add_option("--k-sigma", o->k_sigma, "margin = k x sigma (default 3)");
  cmd->add_option("--meas-interval", o->meas_interval_s, "one GPS measurement every [s] (default 10)");
  cmd->add_option("--sps-separability", o->sps_separability_sigmas,
                  "first-fix SPS: FDE identification margin [sigmas] (core/gnss/raim.h; 0 = no separability check)")
      ->capture_default_str();
  cmd->add_option("--exclusion-memory", o->exclusion_memory_s,
                  "carry the SPS exclusion memory to the next window when it starts within this [s] (0 = none)")
      ->capture_default_str();
  cmd->add_option("--output-step", o->output_step_s, "OGNS state rate [s] (default 1)");
  rdekf::addFilterOptions(cmd, o->filter);
  cmd->add_flag("--flybys", o->flybys, "also list every flyby (and, with --json, every window)");
  cmd->add_flag("--json", o->json, "everything as JSON");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress on standard error");
  cmd->add_option("-o,--output", o->output, "write to this file instead of standard output");
  cmd->callback([o] { runSim(*o); });
}

const CommandRegistrar reg{"ogns-sim", 44, &setupOgnsSim};

}  // namespace
}  // namespace ogns::server
