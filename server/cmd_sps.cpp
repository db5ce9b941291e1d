// `ogns sps`: GPS single-point positioning on an observation file.
// Reads the observations (RINEX 2/3/4, Hatanaka, GRACE GPS1B) one epoch at a
// time, the ephemeris (RINEX navigation, or SP3 + RINEX clock), runs
// core/gnss/sps (thesis Algorithm 3.2 or the best mode), writes one CSV row
// per epoch and prints a summary (or --json). No algorithm lives here.

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstring>
#include <string_view>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/gnss_time_system.h"
#include "core/gnss/precise_ephemeris.h"
#include "core/gnss/sps.h"
#include "core/gnss/sps_measurement.h"
#include "ingest/format_detect.h"
#include "ingest/grace_l1b_reader.h"
#include "ingest/rinex_clock.h"
#include "ingest/rinex_nav.h"
#include "ingest/rinex_obs_reader.h"
#include "ingest/sp3.h"
#include "ogns_version.h"
#include "server/command_registry.h"

namespace ogns::server {
namespace {

using json = nlohmann::ordered_json;

struct SpsFlags {
  std::string obs;
  std::vector<std::string> nav, sp3, clk;
  std::string mode = "best", observable = "auto", receiver = "auto", smoothing = "auto", velocity = "auto";
  std::string weighting = "elevation", tdcp_phase = "auto";
  std::string out;
  int window = 0;
  double mask_deg = std::nan("");
  double pfa = 1e-3;
  double sigma_code = 0.0, sigma_floor = 1.0;
  double fit_margin_s = 60.0;
  bool no_raim = false, no_memory = false, no_klobuchar = false, no_troposphere = false, json = false,
       quiet = false;
  double max_gdop = 30.0;
  bool no_separability = false;
  double separability_sigmas = 1.0;
};

template <class E>
E pick(const std::string& value, const char* option, std::initializer_list<std::pair<const char*, E>> table) {
  std::string valid;
  for (const auto& [name, e] : table) {
    if (value == name) return e;
    valid += (valid.empty() ? "" : "|") + std::string(name);
  }
  throw Error(ErrorCode::kInvalidArgument, std::string("unknown value for ") + option,
              {.field = option, .expected = valid, .got = value});
}

// Streams observation epochs from any observation format ogns reads.
class ObsStream {
 public:
  explicit ObsStream(const std::string& path) {
    const ingest::DetectedFormat d = ingest::detectFormat(path);
    if (d.format == ingest::FileFormat::kRinexObs || d.format == ingest::FileFormat::kCrinex) {
      rinex_.emplace(ingest::RinexObsReader::open(path));
    } else if (d.format == ingest::FileFormat::kGraceGps1b) {
      gps1b_.emplace(ingest::Gps1bReader::open(path));
    } else {
      throw Error(ErrorCode::kInvalidArgument,
                  "--obs must be an observation file (RINEX obs, Hatanaka CRINEX or GRACE GPS1B); this is " +
                      d.describe(),
                  {.file = path, .field = "--obs"});
    }
    description_ = d.describe();
  }
  const ObservationHeader& header() const { return rinex_ ? rinex_->header() : gps1b_->observationHeader(); }
  bool next(ObservationEpoch& ep) { return rinex_ ? rinex_->next(ep) : gps1b_->next(ep); }
  std::uint64_t bytes() const { return rinex_ ? rinex_->source().bytesRead() : gps1b_->source().bytesRead(); }
  const std::string& description() const { return description_; }

 private:
  std::optional<ingest::RinexObsReader> rinex_;
  std::optional<ingest::Gps1bReader> gps1b_;
  std::string description_;
};

void writeSolutionHeader(std::FILE* f, const SpsFlags& o, const SpsSolver& s, const std::string& eph_kind) {
  std::fprintf(f, "# ogns sps %s (%s): GPS single-point solution\n", OGNS_VERSION, OGNS_GIT_COMMIT);
  std::fprintf(f, "# obs %s; ephemeris %s\n", o.obs.c_str(), eph_kind.c_str());
  std::string vel = velocityMethodName(s.velocityMethod());
  if (s.velocityMethod() == VelocityMethod::kCarrierPhase) vel += std::string(" (") + tdcpPhaseName(s.tdcpPhase()) + ")";
  std::fprintf(f, "# mode %s, observable %s, smoothing %s (window %d), velocity %s, weighting %s, RAIM %s (P_fa %g)\n",
               o.mode.c_str(), spsObservableName(s.observable()), smoothingModeName(s.smoothing()),
               s.smoothingWindow(), vel.c_str(), spsWeightingName(s.options().weighting),
               s.options().raim.enabled ? "on" : "off", s.options().raim.p_false_alarm);
  std::fprintf(f,
               "# time: GPS week and seconds of week of the fix (receiver time tag minus the estimated clock bias); "
               "frame ITRF (WGS-84); units in the column names; empty fields = no value\n");
  std::fprintf(f,
               "gps_week,gps_tow_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,clock_bias_m,clock_drift_mps,sats_tracked,"
               "sats_used,sats_excluded,gdop,pdop,hdop,vdop,tdop,residual_rms_m,quality,velocity_method,"
               "used,excluded,tag_tow_s,hpl_m,vpl_m,pl3d_m,mdb_max_m,fde_ambiguous\n");
}

// One CSV row. Numbers go through std::to_chars (shortest-exact fixed
// formatting, several times faster than printf for a day of rows).
class RowWriter {
 public:
  void num(double v, int decimals) {
    const auto r = std::to_chars(p_, end_, v, std::chars_format::fixed, decimals);
    p_ = r.ptr;
  }
  void num(long long v) {
    const auto r = std::to_chars(p_, end_, v);
    p_ = r.ptr;
  }
  void text(std::string_view t) {
    const std::size_t n = std::min<std::size_t>(t.size(), static_cast<std::size_t>(end_ - p_));
    std::memcpy(p_, t.data(), n);
    p_ += n;
  }
  void sep() { *p_++ = ','; }
  void flush(std::FILE* f) {
    *p_++ = '\n';
    std::fwrite(buf_, 1, static_cast<std::size_t>(p_ - buf_), f);
    p_ = buf_;
  }

 private:
  char buf_[1024];
  char* p_ = buf_;
  char* end_ = buf_ + sizeof buf_ - 8;
};

void writeSolutionRow(std::FILE* f, const SpsSolution& s) {
  RowWriter w;
  const GpsWeekTow wt = (s.has_position ? s.t_gps : s.t_tag).gpsWeekTow();
  w.num(static_cast<long long>(wt.week));
  w.sep();
  w.num(wt.tow, 6);
  w.sep();
  for (int k = 0; k < 3; ++k) {
    if (s.has_position) w.num(s.r_itrf_m[k], 4);
    w.sep();
  }
  for (int k = 0; k < 3; ++k) {
    if (s.has_velocity) w.num(s.v_itrf_mps[k], 5);
    w.sep();
  }
  if (s.has_position) w.num(s.clock_bias_m, 4);
  w.sep();
  if (s.has_velocity) w.num(s.clock_drift_mps, 5);
  w.sep();
  w.num(static_cast<long long>(s.tracked));
  w.sep();
  w.num(static_cast<long long>(s.used));
  w.sep();
  w.num(static_cast<long long>(s.excluded));
  w.sep();
  const bool dop = s.has_position && s.dops.valid;
  for (double d : {s.dops.gdop, s.dops.pdop, s.dops.hdop, s.dops.vdop, s.dops.tdop}) {
    if (dop) w.num(d, 3);
    w.sep();
  }
  if (s.has_position) w.num(s.residual_rms_m, 3);
  w.sep();
  w.text(spsQualityName(s.quality));
  w.sep();
  w.text(s.has_velocity ? velocityMethodName(s.velocity_method) : "none");
  w.sep();
  bool first = true;
  for (const SpsSatelliteResult& r : s.sats) {
    if (r.status != SpsSatelliteStatus::kUsed) continue;
    if (!first) w.text(" ");
    w.text(r.sat.toString());
    first = false;
  }
  w.sep();
  first = true;
  for (const SpsSatelliteResult& r : s.sats) {
    if (r.status != SpsSatelliteStatus::kExcluded) continue;
    if (!first) w.text(" ");
    w.text(r.sat.toString());
    first = false;
  }
  w.sep();
  w.num(s.t_tag.gpsWeekTow().tow, 6);
  // Protection levels (core/gnss/raim.h raimProtection): empty when no fault can be bounded.
  for (double v : {s.hpl_m, s.vpl_m, s.pl3d_m, s.mdb_max_m}) {
    w.sep();
    if (s.has_position && std::isfinite(v)) w.num(v, 2);
  }
  w.sep();
  w.num(static_cast<long long>(s.fde_ambiguous ? 1 : 0));
  w.flush(f);
}

void runSps(const SpsFlags& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0 && !o.quiet;
  auto note = [&](const std::string& s) {
    if (!o.quiet && !o.json) std::cerr << "sps: " << s << "\n";
  };
  if (o.nav.empty() && o.sp3.empty()) {
    throw Error(ErrorCode::kInvalidArgument,
                "no ephemeris: give --nav FILE (RINEX navigation) or --sp3 FILE [--clk FILE] (precise products)",
                {.field = "--nav/--sp3"});
  }
  SpsOptions opt;
  opt.mode = pick<SpsMode>(o.mode, "--mode", {{"thesis", SpsMode::kThesis}, {"best", SpsMode::kBest}});
  opt.observable = pick<SpsObservable>(o.observable, "--observable",
                                       {{"auto", SpsObservable::kAuto},
                                        {"c1", SpsObservable::kC1},
                                        {"p1", SpsObservable::kP1},
                                        {"p2", SpsObservable::kP2},
                                        {"if-p1p2", SpsObservable::kIonoFreeP1P2},
                                        {"if-c1p2", SpsObservable::kIonoFreeC1P2}});
  opt.receiver = pick<ReceiverClass>(
      o.receiver, "--receiver",
      {{"auto", ReceiverClass::kAuto}, {"space", ReceiverClass::kSpace}, {"ground", ReceiverClass::kGround}});
  opt.smoothing = pick<SmoothingMode>(o.smoothing, "--smoothing",
                                      {{"auto", SmoothingMode::kAuto},
                                       {"none", SmoothingMode::kNone},
                                       {"hatch", SmoothingMode::kHatch},
                                       {"divergence-free", SmoothingMode::kDivergenceFree},
                                       {"iono-free", SmoothingMode::kIonoFree},
                                       {"graphic", SmoothingMode::kGraphic}});
  opt.velocity = pick<VelocityMethod>(o.velocity, "--velocity",
                                      {{"auto", VelocityMethod::kAuto},
                                       {"none", VelocityMethod::kNone},
                                       {"fd", VelocityMethod::kFiniteDifference},
                                       {"doppler", VelocityMethod::kDoppler},
                                       {"tdcp", VelocityMethod::kCarrierPhase}});
  opt.weighting = pick<SpsWeighting>(
      o.weighting, "--weighting",
      {{"elevation", SpsWeighting::kElevation}, {"snr", SpsWeighting::kSnr}, {"equal", SpsWeighting::kEqual}});
  opt.smoothing_window = o.window;
  opt.raim.enabled = !o.no_raim;
  opt.exclusion_memory = !o.no_memory;
  opt.raim.separability = !o.no_separability;
  opt.raim.separability_sigmas = o.separability_sigmas;
  opt.raim.p_false_alarm = o.pfa;
  opt.sigma_code_m = o.sigma_code;
  opt.sigma_floor_m = o.sigma_floor;
  opt.tdcp_phase = pick<TdcpPhase>(
      o.tdcp_phase, "--tdcp-phase",
      {{"auto", TdcpPhase::kAuto}, {"l1", TdcpPhase::kL1}, {"iono-free", TdcpPhase::kIonoFree}});
  opt.apply_klobuchar = !o.no_klobuchar;
  opt.apply_troposphere = !o.no_troposphere;
  opt.max_gdop = o.max_gdop;
  if (!std::isnan(o.mask_deg)) {
    opt.elevation_mask_ground_rad = o.mask_deg * M_PI / 180.0;
    opt.elevation_mask_space_rad = o.mask_deg * M_PI / 180.0;
  }

  // Ephemeris.
  std::unique_ptr<EphemerisSource> eph;
  std::optional<KlobucharCoefficients> klob;
  std::vector<GpsEphemeris> nav_records;
  for (const std::string& path : o.nav) {
    note("reading navigation " + path);
    ingest::NavFile f = ingest::readNavigationFile(path);
    if (!klob && f.gps_klobuchar) klob = f.gps_klobuchar;
    nav_records.insert(nav_records.end(), f.gps.begin(), f.gps.end());
  }
  std::string eph_kind;
  if (!o.sp3.empty()) {
    note("reading SP3 " + std::to_string(o.sp3.size()) + " file(s)");
    ingest::Sp3File sp3 = ingest::readSp3Files(o.sp3);
    std::optional<PreciseClock> clk;
    if (!o.clk.empty()) clk = ingest::readRinexClockFiles(o.clk).clock;
    auto p = std::make_unique<PreciseEphemeris>(std::move(sp3.orbit), std::move(sp3.clock), std::move(clk));
    // T_GD for single-frequency codes from the broadcast records, when given.
    for (const GpsEphemeris& e : nav_records) p->setTgd(e.sat, e.tgd_s);
    eph_kind = std::string("precise (SP3") + (o.clk.empty() ? " clocks" : " + RINEX clock") + ")" +
               (nav_records.empty() ? "" : ", T_GD from the navigation file");
    eph = std::move(p);
  } else {
    BroadcastStoreOptions bo;
    bo.fit_margin_s = o.fit_margin_s;
    auto b = std::make_unique<BroadcastEphemerisStore>(bo);
    b->add(nav_records);
    b->rejectInconsistent();
    eph_kind = "broadcast (" + std::to_string(b->size()) + " records)";
    eph = std::move(b);
  }

  ObsStream obs(o.obs);
  note("reading observations " + o.obs + " (" + obs.description() + ")");
  SpsMeasurementExtractor extractor(obs.header());
  SpsSolver solver(*eph, opt, extractor.availability(), klob);

  std::FILE* out = nullptr;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> owned(nullptr, &std::fclose);
  if (o.out == "-" || (o.out.empty() && !o.json)) {
    out = stdout;
  } else if (!o.out.empty()) {
    owned.reset(std::fopen(o.out.c_str(), "w"));
    if (!owned) throw Error(ErrorCode::kIo, "cannot write the solution file", {.file = o.out, .field = "--out"});
    out = owned.get();
  }
  std::vector<char> buffer(1 << 16);
  if (out) {
    std::setvbuf(out, buffer.data(), _IOFBF, buffer.size());
    writeSolutionHeader(out, o, solver, eph_kind);
  }

  ObservationEpoch ep;
  SpsEpoch se;
  SpsSolution sol;
  std::int64_t rows = 0;
  std::optional<Instant> first, last;
  double sum_pdop = 0.0, sum_rms = 0.0;
  std::int64_t n_dop = 0;
  while (obs.next(ep)) {
    extractor.extract(ep, se);
    if (!ep.hasObservations()) {
      solver.solve(se, sol);  // counted as an event epoch
      continue;
    }
    solver.solve(se, sol);
    if (!first) first = ep.t;
    last = ep.t;
    if (out) writeSolutionRow(out, sol);
    ++rows;
    if (sol.has_position && sol.dops.valid) {
      sum_pdop += sol.dops.pdop;
      sum_rms += sol.residual_rms_m;
      ++n_dop;
    }
    if (tty && (rows % 2000) == 0) {
      std::fprintf(stderr, "\r  sps: %lld epochs, %s, %.1f MB read", static_cast<long long>(rows),
                   formatGpsTime(ep.t).c_str(), static_cast<double>(obs.bytes()) / 1e6);
      std::fflush(stderr);
    }
  }
  if (tty && rows >= 2000) std::fprintf(stderr, "\r%72s\r", "");
  if (out) std::fflush(out);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  const SpsStats& st = solver.stats();
  json j;
  j["obs"] = o.obs;
  j["ephemeris"] = eph_kind;
  j["mode"] = o.mode;
  j["observable"] = spsObservableName(solver.observable());
  j["smoothing"] = smoothingModeName(solver.smoothing());
  j["smoothing_window"] = solver.smoothingWindow();
  j["velocity_method"] = velocityMethodName(solver.velocityMethod());
  if (solver.velocityMethod() == VelocityMethod::kCarrierPhase) j["tdcp_phase"] = tdcpPhaseName(solver.tdcpPhase());
  j["weighting"] = spsWeightingName(opt.weighting);
  j["receiver"] = receiverClassName(solver.receiverClass());
  j["raim"] = {{"enabled", opt.raim.enabled}, {"p_false_alarm", opt.raim.p_false_alarm},
               {"min_remaining", opt.raim.min_remaining}};
  j["klobuchar"] = klob.has_value();
  if (first) {
    j["first_epoch"] = formatGpsTime(*first, 1);
    j["last_epoch"] = formatGpsTime(*last, 1);
  }
  j["epochs"] = st.epochs;
  j["event_epochs"] = st.event_epochs;
  j["with_position"] = st.with_position;
  json q;
  for (int k = 0; k < kSpsQualityCount; ++k) q[spsQualityName(static_cast<SpsQuality>(k))] = st.by_quality[static_cast<std::size_t>(k)];
  j["quality"] = q;
  j["satellites_excluded"] = st.exclusions;
  j["fde_ambiguous_epochs"] = st.ambiguous_epochs;
  j["clock_jumps"] = st.clock_jumps;
  j["code_phase_jumps"] = st.code_phase_jumps;
  json arcs;
  for (int b = 0; b < kArcBreakKinds; ++b) arcs[arcBreakName(b)] = st.arc_breaks[static_cast<std::size_t>(b)];
  j["arc_breaks"] = arcs;
  json vm;
  for (int k = 1; k < 5; ++k) vm[velocityMethodName(static_cast<VelocityMethod>(k))] = st.velocity_by_method[static_cast<std::size_t>(k)];
  j["velocity_epochs"] = vm;
  j["velocity_exclusions"] = st.velocity_exclusions;
  j["satellite_epochs_without_ephemeris"] = st.no_ephemeris;
  j["satellite_epochs_without_observable"] = st.no_observable;
  j["satellite_epochs_below_mask"] = st.below_mask;
  j["mean_pdop"] = n_dop ? sum_pdop / static_cast<double>(n_dop) : 0.0;
  j["mean_residual_rms_m"] = n_dop ? sum_rms / static_cast<double>(n_dop) : 0.0;
  j["out"] = o.out.empty() ? (o.json ? "" : "-") : o.out;
  j["elapsed_s"] = elapsed;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else if (!o.quiet) {
    std::fprintf(stderr,
                 "sps: %lld epochs, %lld with a fix (validated %lld, after exclusion %lld, unvalidated %lld, RAIM "
                 "failed %lld, no solution %lld); %lld satellites excluded; %lld clock jumps; observable %s, "
                 "smoothing %s, velocity %s, receiver %s; %.2f s\n",
                 static_cast<long long>(st.epochs), static_cast<long long>(st.with_position),
                 static_cast<long long>(st.by_quality[0]), static_cast<long long>(st.by_quality[1]),
                 static_cast<long long>(st.by_quality[2]), static_cast<long long>(st.by_quality[3]),
                 static_cast<long long>(st.by_quality[4]), static_cast<long long>(st.exclusions),
                 static_cast<long long>(st.clock_jumps), spsObservableName(solver.observable()),
                 smoothingModeName(solver.smoothing()), velocityMethodName(solver.velocityMethod()),
                 receiverClassName(solver.receiverClass()), elapsed);
  }
}

void setupSps(CLI::App& app) {
  auto o = std::make_shared<SpsFlags>();
  CLI::App* cmd = app.add_subcommand(
      "sps",
      "GPS single-point positioning: thesis Algorithm 3.2 (--mode thesis) or the real-time best mode (carrier-\n"
      "smoothed code, RAIM/FDE, carrier-phase velocity). One CSV row per epoch (header names the columns and\n"
      "units); a summary on stderr, or --json on stdout.\n"
      "Examples:\n"
      "  ogns sps --obs ../shared/data/grace-a-2007-080/graa0800.07o.gz \\\n"
      "           --nav ../shared/data/grace-a-2007-080/brdc0800.07n.gz --out sol.csv\n"
      "  ogns sps --obs ../shared/data/grace-b-2010-208/GRCB2080.10D \\\n"
      "           --sp3 ../shared/data/grace-b-2010-208/COD1594{1,2,3}.EPH --out b.csv --json\n"
      "  ogns sps --obs GRAA.07o --nav brdc.07n --mode thesis --out thesis.csv\n"
      "Then: ogns eval --truth GRAA_07_080.sp3.gz --solution sol.csv");
  cmd->add_option("--obs", o->obs, "observation file: RINEX 2/3/4 obs, Hatanaka CRINEX or GRACE GPS1B (.gz ok)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--nav", o->nav, "RINEX navigation file(s): broadcast ephemeris, Klobuchar, T_GD")
      ->check(CLI::ExistingFile);
  cmd->add_option("--sp3", o->sp3, "SP3 precise orbit file(s), merged; used instead of the broadcast orbits")
      ->check(CLI::ExistingFile);
  cmd->add_option("--clk", o->clk, "RINEX clock file(s) for --sp3 (default: the SP3 clock column)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mode", o->mode, "thesis | best")->capture_default_str();
  cmd->add_option("--observable", o->observable,
                  "auto | c1 | p1 | p2 | if-p1p2 | if-c1p2 (auto: if-p1p2 when P1 and P2 exist, else c1)")
      ->capture_default_str();
  cmd->add_option("--receiver", o->receiver, "auto | space | ground (auto: from the first fix's height > 100 km)")
      ->capture_default_str();
  cmd->add_option("--smoothing", o->smoothing, "auto | none | hatch | divergence-free | iono-free | graphic")
      ->capture_default_str();
  cmd->add_option("--window", o->window, "smoothing window [epochs] (0: hatch 10, others 360)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--velocity", o->velocity, "auto | none | fd | doppler | tdcp (auto: doppler, else tdcp, else fd)")
      ->capture_default_str();
  cmd->add_option("--weighting", o->weighting, "elevation | snr | equal")->capture_default_str();
  cmd->add_option("--elevation-mask", o->mask_deg, "elevation mask [deg] (default: ground 10, space none)")
      ->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--pfa", o->pfa, "RAIM false-alarm probability per epoch")
      ->check(CLI::Range(1e-12, 0.5))
      ->capture_default_str();
  cmd->add_flag("--no-raim", o->no_raim, "no residual test and no exclusion");
  cmd->add_flag("--no-exclusion-memory", o->no_memory, "re-test every satellite at every epoch (no memory of exclusions)");
  cmd->add_flag("--no-separability", o->no_separability,
                "exclude the largest studentized residual even when the fault hypotheses are not separable");
  cmd->add_option("--separability-sigmas", o->separability_sigmas,
                  "identification margin: the largest w-test must exceed the others by this many sigmas of their difference")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--sigma-code", o->sigma_code, "zenith code noise [m] (0: c1/p1/p2 0.3, iono-free 0.5)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--sigma-floor", o->sigma_floor, "ephemeris error floor added to every sigma [m]")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_flag("--no-klobuchar", o->no_klobuchar, "ground receivers: no broadcast ionosphere model");
  cmd->add_flag("--no-troposphere", o->no_troposphere, "ground receivers: no Saastamoinen troposphere");
  cmd->add_option("--max-gdop", o->max_gdop, "epochs with a weaker geometry get no fix (flagged no_solution)")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--tdcp-phase", o->tdcp_phase,
                  "auto | l1 | iono-free: the phase of the carrier-phase velocity (auto: iono-free when L2 exists)")
      ->capture_default_str();
  cmd->add_option("--fit-margin", o->fit_margin_s,
                  "accept broadcast records this far outside their fit interval [s] (a day's file starts at 00:00)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "solution CSV ('-' = stdout; default stdout unless --json)");
  cmd->add_flag("--json", o->json, "print the run summary as JSON on stdout");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress or summary on stderr");
  cmd->callback([o] { runSps(*o); });
}

const CommandRegistrar kRegistrar{"sps", 50, &setupSps};

}  // namespace
}  // namespace ogns::server
