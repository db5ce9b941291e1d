#include "server/simulate_files.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/gnss/gps_constants.h"
#include "core/sim/leo_ionosphere.h"
#include "core/sim/mission_simulator.h"
#include "ingest/common/line_source.h"
#include "ingest/rinex_nav.h"
#include "ingest/rinex_nav_writer.h"
#include "ingest/rinex_obs_writer.h"
#include "ingest/sp3_writer.h"
#include "ingest/tle.h"
#include "ogns_version.h"

namespace ogns::server {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;


std::vector<std::string> splitCsv(std::string_view line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else if (c != ' ' && c != '\t' && c != '\r') {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

double parseNumber(const std::string& s, const char* field, const std::string& expected) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v))
    throw Error(ErrorCode::kInvalidArgument, std::string("not a number in ") + field, {.field = field, .expected = expected, .got = s});
  return v;
}

// --elements a_km,e,i_deg,raan_deg,argp_deg,M_deg,epoch
void parseElements(const std::string& text, sim::MissionScenario& sc) {
  const auto f = splitCsv(text);
  const std::string expected = "a_km,e,i_deg,raan_deg,argp_deg,M_deg,epoch (e.g. 6878.137,0.0011,97.4,120,90,270,2025-03-20T00:00:00Z)";
  if (f.size() != 7)
    throw Error(ErrorCode::kInvalidArgument, "--elements needs 7 comma-separated values", {.field = "--elements", .expected = expected, .got = text});
  sc.orbit = sim::OrbitSource::kElements;
  sc.elements.a_m = parseNumber(f[0], "--elements a", expected) * 1e3;
  sc.elements.e = parseNumber(f[1], "--elements e", expected);
  sc.elements.i_rad = parseNumber(f[2], "--elements i", expected) * kDeg;
  sc.elements.raan_rad = parseNumber(f[3], "--elements raan", expected) * kDeg;
  sc.elements.argp_rad = parseNumber(f[4], "--elements argp", expected) * kDeg;
  sc.elements.mean_anomaly_rad = parseNumber(f[5], "--elements M", expected) * kDeg;
  sc.elements_epoch = Instant::parseIso8601(f[6]);
  if (!(sc.elements.a_m > 6478137.0) || !(sc.elements.e >= 0.0 && sc.elements.e < 1.0) ||
      sc.elements.a_m * (1.0 - sc.elements.e) < 6478137.0)
    throw Error(ErrorCode::kInvalidArgument, "--elements: the perigee must be above 100 km and 0 <= e < 1",
                {.field = "--elements", .expected = "a (1 - e) > 6478 km", .got = text});
}

// CSV of receiver on windows: "on,off" ISO 8601 per line; '#' comments, a
// header line "on,off" and blank lines are skipped.
std::vector<sim::OnWindow> readSchedule(const std::string& path) {
  auto src = ingest::TextLineSource::openFile(path);
  std::vector<sim::OnWindow> w;
  std::string_view line;
  while (src->next(line)) {
    const std::string_view t = line.substr(0, line.find('#'));
    if (t.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const auto f = splitCsv(t);
    if (f.size() >= 2 && (f[0] == "on" || f[0] == "gps_on" || f[0] == "start")) continue;
    if (f.size() != 2) ingest::throwParse(*src, 1, "schedule", "a window is two ISO 8601 times 'on,off'", "2025-03-20T10:00:00Z,2025-03-20T10:20:00Z", t);
    sim::OnWindow win;
    try {
      win.on = Instant::parseIso8601(f[0]);
      win.off = Instant::parseIso8601(f[1]);
    } catch (const Error& e) {
      ingest::throwParse(*src, 1, "schedule", e.message(), "ISO 8601 UTC times", t);
    }
    if (!(win.off > win.on)) ingest::throwParse(*src, 1, "schedule", "off must be after on", "on < off", t);
    if (!w.empty() && win.on < w.back().off)
      ingest::throwParse(*src, 1, "schedule", "windows must be sorted and must not overlap", "on >= previous off", t);
    w.push_back(win);
  }
  if (w.empty()) throw Error(ErrorCode::kUnprocessable, "the schedule holds no window", {.file = path, .expected = "lines 'on,off'"});
  return w;
}

// Whole-second floor/ceil of an instant to a multiple of `step` seconds.
Instant ceilTo(const Instant& t, double step) {
  const double s = std::ceil(t.gpsSeconds() / step - 1e-9) * step;
  return Instant::fromGpsSeconds(s);
}


std::string rinexDate(const Instant& t) {
  const CalendarTime c = t.utc();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d%02d%02d %02d%02d%02d UTC", c.year, c.month, c.day, c.hour, c.minute,
                static_cast<int>(c.second));
  return buf;
}

class Progress {
 public:
  explicit Progress(bool on) : on_(on) {}
  void operator()(const char* stage, double f) {
    if (!on_) return;
    const int pct = static_cast<int>(f * 100.0);
    if (pct == last_pct_ && stage == last_stage_) return;
    last_pct_ = pct;
    last_stage_ = stage;
    std::fprintf(stderr, "\rogns simulate: %-12s %3d%%", stage, pct);
    std::fflush(stderr);
  }
  void done() {
    if (on_ && last_pct_ >= 0) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  bool on_;
  int last_pct_ = -1;
  const char* last_stage_ = nullptr;
};

std::ofstream openOut(const std::filesystem::path& p) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  if (!f) throw Error(ErrorCode::kIo, "cannot write the output file", {.file = p.string()});
  return f;
}

void closeOut(std::ofstream& f, const std::filesystem::path& p) {
  f.flush();
  if (!f) throw Error(ErrorCode::kIo, "write failed (disk full?)", {.file = p.string()});
  f.close();
}

nlohmann::json elementsJson(const sim::KeplerElements& k) {
  return {{"a_km", k.a_m / 1e3}, {"e", k.e}, {"i_deg", k.i_rad / kDeg}, {"raan_deg", k.raan_rad / kDeg},
          {"argp_deg", k.argp_rad / kDeg}, {"mean_anomaly_deg", k.mean_anomaly_rad / kDeg}};
}

}  // namespace

SimulationFiles writeSimulation(const SimulateOptions& o) {
  if (o.out_dir.empty())
    throw Error(ErrorCode::kInvalidArgument, "--out DIR is required", {.field = "--out", .expected = "ogns simulate --out demo/"});
  if (!o.tle_file.empty() && !o.elements.empty())
    throw Error(ErrorCode::kInvalidArgument, "give --tle or --elements, not both", {.field = "--tle"});
  sim::MissionScenario sc;
  sc.satellite_name = o.name;
  sc.hours = o.hours;
  sc.seed = o.seed;
  sc.truth.step_s = std::min(o.truth_step_s, 30.0);
  sc.sso.altitude_m = o.altitude_km * 1e3;
  sc.sso.ltan_h = o.ltan_h;
  sim::ReceiverModel& rx = sc.receiver;
  rx.dual_frequency = o.dual_frequency;
  rx.doppler = !o.no_doppler;
  rx.channels = o.channels;
  rx.interval_s = o.interval_s;
  rx.elevation_mask_rad = o.mask_deg * kDeg;
  rx.ttff_s = o.ttff_s;
  rx.cycle_slip_probability = o.slip_probability;
  rx.clock = o.clock == "ocxo" ? sim::ocxoClock() : sim::tcxoClock();
  rx.clock.steering = o.steering == "free" ? sim::ClockSteering::kFreeRunning : sim::ClockSteering::kMillisecondJumps;
  rx.ionosphere.enabled = !o.no_iono;
  if (!(o.truth_step_s > 0.0) || std::fmod(o.truth_step_s, 1.0) != 0.0)
    throw Error(ErrorCode::kInvalidArgument, "--truth-step must be a whole number of seconds", {.field = "--truth-step", .got = std::to_string(o.truth_step_s)});

  std::string tle_lines[2];
  std::string nav_note;
  std::optional<Instant> start;
  if (!o.start.empty()) start = Instant::parseIso8601(o.start);
  if (!o.tle_file.empty()) {
    const auto recs = ingest::readTleFile(o.tle_file);
    if (recs.empty()) throw Error(ErrorCode::kUnprocessable, "no TLE in the file", {.file = o.tle_file});
    sc.orbit = sim::OrbitSource::kTle;
    sc.tle = recs.front().elements;
    tle_lines[0] = recs.front().line1;
    tle_lines[1] = recs.front().line2;
    if (o.name == "OGNS-SIM 2U" && !sc.tle.object_name.empty()) sc.satellite_name = sc.tle.object_name;
    if (!start) start = ceilTo(sc.tle.epoch(), 60.0);
  } else if (!o.elements.empty()) {
    parseElements(o.elements, sc);
    if (!start) start = ceilTo(sc.elements_epoch, o.interval_s);
  }
  if (!o.nav_file.empty()) {
    const ingest::NavFile nav = ingest::readNavigationFile(o.nav_file);
    if (nav.gps.empty()) throw Error(ErrorCode::kUnprocessable, "the navigation file holds no GPS LNAV record", {.file = o.nav_file});
    sc.gps_records = nav.gps;
    if (nav.gps_klobuchar) sc.receiver.ionosphere.klobuchar = *nav.gps_klobuchar;
    else nav_note = "the navigation file has no Klobuchar coefficients: the default set is used for the ionosphere";
    Instant first = nav.gps.front().toc;
    for (const auto& e : nav.gps) first = std::min(first, e.toc);
    if (!start) start = ceilTo(first, 3600.0);
  }
  // Epochs on the GPS-time grid of the interval (RINEX and SP3 epochs at
  // whole multiples: 2025-03-20T00:00:00Z is 00:00:18 GPS -> 00:00:20).
  sc.start = ceilTo(start.value_or(sc.start), o.interval_s);
  if (!o.schedule_file.empty()) rx.on_windows = readSchedule(o.schedule_file);

  const std::filesystem::path dir(o.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorCode::kIo, "cannot create the output directory: " + ec.message(), {.file = o.out_dir});

  sim::MissionSimulator simulator(sc);
  // Creation date in the headers: the scenario start, not the wall clock,
  // so that the same command writes the same bytes (reproducible files).
  const std::string date = rinexDate(sc.start);
  const std::filesystem::path obs_path = dir / "obs.rnx", nav_path = dir / "gps.rnx", sp3_path = dir / "truth.sp3",
                              json_path = dir / "scenario.json";
  std::ofstream obs_out = openOut(obs_path);
  std::unique_ptr<ingest::RinexObsWriter> obs_writer;
  ObservationHeader oh;
  Progress progress(!o.quiet && isatty(STDERR_FILENO));
  const Instant stop = simulator.stop();
  simulator.run(
      [&](const ObservationEpoch& ep, const sim::EpochTruth&) {
        if (!obs_writer) {
          oh.version = 3.04;
          oh.major_version = 3;
          oh.program = "ogns simulate";
          oh.run_by = "ogns";
          oh.date = date;
          oh.marker_name = sc.satellite_name;
          oh.marker_type = "SPACEBORNE";
          oh.observer = "ogns simulator";
          oh.agency = "simulated data";
          oh.receiver_number = "SIM-" + std::to_string(sc.seed);
          oh.receiver_type = sc.receiver.name;
          oh.receiver_version = OGNS_VERSION;
          oh.antenna_number = "1";
          oh.antenna_type = "ZENITH PATCH";
          oh.types = {simulator.observationTypes()};
          oh.interval_s = sc.receiver.interval_s;
          oh.time_of_first_obs = ep.t;
          oh.time_system = ObsTimeSystem::kGps;
          oh.leap_seconds = static_cast<int>(std::lround(sc.start.taiMinusUtc() - kTaiMinusGps));
          oh.comments = {"Simulated by ogns simulate, seed " + std::to_string(sc.seed) + ": see scenario.json",
                         "Zenith antenna, mask " + std::to_string(static_cast<int>(std::lround(o.mask_deg))) +
                             " deg above the antenna horizon",
                         "Time tags: receiver time = GPS time + clock offset b",
                         std::string("Clock ") + sc.receiver.clock.name + ", " +
                             sim::clockSteeringName(sc.receiver.clock.steering) + "; b is the SP3 clock column"};
          obs_writer = std::make_unique<ingest::RinexObsWriter>(obs_out, oh);
        }
        obs_writer->write(ep);
      },
      [&](const char* stage, double f) { progress(stage, f); });
  progress("writing", 1.0);
  if (!obs_writer)
    throw Error(ErrorCode::kUnprocessable, "the receiver made no observation in the span (receiver off, or no satellite above the mask)",
                {.field = "--schedule / --mask", .expected = "an on window of at least the TTFF and a mask that leaves satellites"});
  closeOut(obs_out, obs_path);

  // Navigation data.
  {
    std::vector<GpsEphemeris> recs = simulator.gpsRecords();
    std::stable_sort(recs.begin(), recs.end(), [](const GpsEphemeris& a, const GpsEphemeris& b) {
      return a.toc < b.toc || (a.toc == b.toc && a.sat < b.sat);
    });
    ingest::NavWriteInfo info;
    info.program = "ogns simulate";
    info.run_by = "ogns";
    info.date = date;
    info.comments = {simulator.referenceConstellation()
                         ? "GPS 24-slot reference constellation (SPS PS 2008 T 3.1-1)"
                         : "Records of " + std::filesystem::path(o.nav_file).filename().string(),
                     "Simulated by ogns simulate (seed " + std::to_string(sc.seed) + ")"};
    std::ofstream f = openOut(nav_path);
    ingest::writeRinexNav(f, simulator.navHeader(), recs, info);
    closeOut(f, nav_path);
  }
  // Truth orbit, with the receiver clock in the clock column.
  {
    ingest::Sp3WriteHeader h;
    h.velocities = true;
    h.start = sc.start;
    h.interval_s = o.truth_step_s;
    h.epochs = static_cast<int>(std::floor((stop - sc.start).toSeconds() / o.truth_step_s + 1e-9)) + 1;
    h.coordinate_system = "ITRF";
    h.orbit_type = "FIT";
    h.agency = "OGNS";
    h.file_type = 'L';
    h.satellites = {SatelliteId{GnssSystem::kLeo, 1}};
    h.comments = {"Simulated truth orbit of " + sc.satellite_name + " (ogns simulate, seed " + std::to_string(sc.seed) + ")",
                  "Centre of mass, ITRF without EOP (UT1 = UTC, no polar motion), GPS time",
                  "Force model: " + simulator.truth().forceModelName() + ", RK8(7)",
                  "Clock: receiver clock offset b (us) and rate; observation time tags = GPS + b"};
    std::ofstream f = openOut(sp3_path);
    ingest::Sp3Writer w(f, h);
    for (int k = 0; k < h.epochs; ++k) {
      const Instant t = sc.start + Duration::seconds(o.truth_step_s * k);
      const StateItrf s = simulator.truth().itrfAt(t);
      const sim::ClockSample c = simulator.receiverClockAt(t);
      ingest::Sp3WriteRecord r;
      r.sat = h.satellites.front();
      r.r_m = s.r_m;
      r.v_mps = s.v_mps;
      r.clock_s = c.bias_s;
      r.clock_rate_sps = c.drift_sps;
      w.epoch(t, std::span<const ingest::Sp3WriteRecord>(&r, 1));
    }
    w.finish();
    closeOut(f, sp3_path);
  }
  progress.done();

  // scenario.json
  const sim::ObservationSimStats& st = simulator.observationStats();
  const sim::MissionScenario& s = simulator.scenario();
  nlohmann::json j;
  j["generator"] = {{"program", "ogns simulate"}, {"version", OGNS_VERSION}};
  j["seed"] = s.seed;
  j["files"] = {{"truth", "truth.sp3"}, {"navigation", "gps.rnx"}, {"observations", "obs.rnx"}};
  j["span"] = {{"start", s.start.toIso8601(3)}, {"stop", stop.toIso8601(3)}, {"hours", s.hours},
               {"time_tags", "receiver time (GPS time + receiver clock offset)"}};
  nlohmann::json sat;
  sat["name"] = s.satellite_name;
  sat["orbit_source"] = sim::orbitSourceName(s.orbit);
  sat["initial_osculating_elements_at_start"] = elementsJson(simulator.initialElements());
  sat["initial_elements_frame"] = "ECI (CIRS, true equator of date), EGM96 GM";
  if (s.orbit == sim::OrbitSource::kSunSynchronous) {
    const sim::KeplerElements d = sim::sunSynchronousElements(s.sso, s.start);
    sat["design"] = {{"kind", "Sun-synchronous"},
                     {"altitude_km", s.sso.altitude_m / 1e3},
                     {"ltan_h", s.sso.ltan_h},
                     {"inclination_deg", d.i_rad / kDeg},
                     {"inclination_source", "J2 nodal regression = 360 deg / tropical year (EGM96 J2)"},
                     {"frozen_eccentricity", d.e},
                     {"argument_of_perigee_deg", d.argp_rad / kDeg}};
  } else if (s.orbit == sim::OrbitSource::kTle) {
    sat["tle"] = {tle_lines[0], tle_lines[1]};
    sat["tle_epoch"] = s.tle.epoch().toIso8601(6);
  } else {
    sat["elements_epoch"] = s.elements_epoch.toIso8601(3);
    sat["elements"] = elementsJson(s.elements);
  }
  sat["spacecraft"] = {{"name", s.spacecraft.name},
                       {"mass_kg", s.spacecraft.mass_kg},
                       {"drag_area_m2", s.spacecraft.drag_area_m2},
                       {"drag_cd", s.spacecraft.drag_cd},
                       {"ballistic_b_m2pkg", s.spacecraft.dragB()},
                       {"srp_area_m2", s.spacecraft.srp_area_m2},
                       {"srp_cr", s.spacecraft.srp_cr},
                       {"source", s.spacecraft.source}};
  sat["force_model"] = simulator.truth().forceModelName();
  sat["integrator"] = "Dormand-Prince RK8(7), rel. tol 1e-13, abs. tol 1e-9";
  sat["truth_sample_step_s"] = s.truth.step_s;
  sat["sp3_interval_s"] = o.truth_step_s;
  sat["frame"] = "ITRF without EOP (UT1 = UTC, no polar motion)";
  j["satellite"] = sat;
  j["gps"] = {{"source", simulator.referenceConstellation() ? "24-slot reference constellation, GPS SPS Performance Standard 2008 Table 3.1-1"
                                                           : "navigation file " + o.nav_file},
              {"records", simulator.gpsRecords().size()},
              {"satellites", simulator.gpsStore().satellites().size()},
              {"toe_interval_s", simulator.referenceConstellation() ? s.constellation.toe_interval_s : 0.0}};
  const sim::ReceiverModel& r = s.receiver;
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : r.on_windows) windows.push_back({{"on", w.on.toIso8601(3)}, {"off", w.off.toIso8601(3)}});
  std::vector<std::string> types;
  for (const auto& c : simulator.observationTypes().codes) types.push_back(c.toString());
  const double cn0_mask = sim::carrierToNoise(r.signal, r.elevation_mask_rad, 25'000e3);
  const double cn0_zen = sim::carrierToNoise(r.signal, std::numbers::pi / 2, r.signal.ref_range_m);
  j["receiver"] = {
      {"name", r.name},
      {"observation_types", types},
      {"interval_s", r.interval_s},
      {"channels", r.channels},
      {"antenna", {{"pointing", "zenith"}, {"elevation_mask_deg", r.elevation_mask_rad / kDeg},
                   {"earth_clearance_km", r.earth_clearance_m / 1e3}, {"phase_centre_above_com_m", r.antenna_offset_up_m}}},
      {"ttff_s", r.ttff_s},
      {"on_windows", r.on_windows.empty() ? nlohmann::json("always on (tracking from the start)") : windows},
      {"clock", {{"oscillator", r.clock.name}, {"h0_s", r.clock.h0}, {"h_minus2_per_s", r.clock.h_minus2},
                 {"sb_s2ps", r.clock.sb()}, {"sf_s2ps3", r.clock.sf()}, {"steering", sim::clockSteeringName(r.clock.steering)},
                 {"initial_bias_max_s", r.clock.initial_bias_max_s}, {"initial_drift_sigma", r.clock.initial_drift_sigma},
                 {"source", r.clock.source}, {"truth", "truth.sp3 clock column"}}},
      {"signal", {{"cn0_zenith_dbhz", r.signal.cn0_zenith_dbhz}, {"cn0_horizon_dbhz", r.signal.cn0_horizon_dbhz},
                  {"dll_bandwidth_hz", r.signal.dll_bandwidth_hz}, {"correlator_spacing_chips", r.signal.correlator_spacing_chips},
                  {"pll_bandwidth_hz", r.signal.pll_bandwidth_hz}, {"l2_cn0_loss_db", r.signal.l2_cn0_loss_db},
                  {"tracking_threshold_dbhz", r.signal.tracking_threshold_dbhz},
                  {"sigma_c1c_zenith_m", sim::dllNoiseM(r.signal, cn0_zen, gps::kSpeedOfLight / 1.023e6) * r.code_noise_scale},
                  {"sigma_c1c_at_mask_m", sim::dllNoiseM(r.signal, cn0_mask, gps::kSpeedOfLight / 1.023e6) * r.code_noise_scale},
                  {"sigma_l1c_zenith_m", sim::pllNoiseM(r.signal, cn0_zen, gps::kWavelengthL1) * r.phase_noise_scale},
                  {"model", "C/N0 from a patch gain pattern and range; DLL/PLL thermal noise, Kaplan & Hegarty 2006 ch. 5"}}},
      {"multipath", {{"sigma_horizon_m", r.multipath.sigma0_m}, {"e0_deg", r.multipath.e0_rad / kDeg},
                     {"tau_s", r.multipath.tau_s}, {"model", "Gauss-Markov, sigma0 exp(-E/E0)"}}},
      {"signal_in_space", {{"sigma_m", r.signal_in_space.sigma_m}, {"tau_s", r.signal_in_space.tau_s}}},
      {"ionosphere", {{"enabled", r.ionosphere.enabled},
                      {"model", "Klobuchar vertical delay at the pierce point x alpha-Chapman fraction above the receiver x thin-shell mapping"},
                      {"hmf2_km", r.ionosphere.hmf2_m / 1e3}, {"scale_height_km", r.ionosphere.scale_height_m / 1e3},
                      {"klobuchar_alpha", r.ionosphere.klobuchar.alpha}, {"klobuchar_beta", r.ionosphere.klobuchar.beta},
                      {"fraction_above_receiver_at_start",
                       sim::chapmanFractionAbove(simulator.initialState().r_m.norm() - kWgs84A, r.ionosphere.hmf2_m,
                                                 r.ionosphere.scale_height_m)}}},
      {"cycle_slip_probability", r.cycle_slip_probability},
      {"not_modelled", "troposphere (none at LEO), Shapiro delay, phase wind-up, antenna PCV, inter-frequency phase biases (all < 2 cm)"}};
  j["statistics"] = {{"epochs", st.epochs}, {"epochs_written", st.epochs_written}, {"epochs_receiver_off", st.epochs_off},
                     {"epochs_in_ttff", st.epochs_ttff}, {"epochs_without_satellites", st.epochs_empty},
                     {"observations", st.observations}, {"satellites_min", st.min_satellites},
                     {"satellites_mean", st.mean_satellites}, {"satellites_max", st.max_satellites},
                     {"below_mask", st.below_mask}, {"earth_blocked", st.earth_blocked}, {"weak_signal", st.weak_signal},
                     {"no_free_channel", st.no_channel}, {"no_ephemeris", st.no_ephemeris}, {"tracking_arcs", st.arcs},
                     {"cycle_slips", st.cycle_slips}, {"clock_jumps", st.clock_jumps},
                     {"max_abs_clock_bias_s", st.max_abs_clock_bias_s},
                     {"orbit_integration_steps", simulator.truth().stats().steps}};
  if (!nav_note.empty()) j["notes"] = {nav_note};
  {
    std::ofstream f = openOut(json_path);
    f << j.dump(2) << '\n';
    closeOut(f, json_path);
  }

  SimulationFiles out;
  out.obs = obs_path;
  out.nav = nav_path;
  out.truth = sp3_path;
  out.scenario = json_path;
  out.scenario_json = std::move(j);
  out.start = sc.start;
  out.stop = stop;
  out.nav_note = nav_note;
  return out;
}

}  // namespace ogns::server
