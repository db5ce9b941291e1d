// `ogns plan`: a GPS receiver duty-cycle schedule for one satellite over a
// set of targets and a horizon: predicted flybys (exact predictor on SGP4,
// core/flyby), receiver windows with their reasons and timing margins, the
// time-tagged command list (GPS_ON, ODS_FINE, ODS_COARSE, GPS_OFF), duty
// cycle and energy (core/ogns/duty_cycle_schedule.h). Output as a table,
// CSV (the command list) or JSON. No algorithm lives here.
// With imaging options (--inertia, --wheel-momentum, --wheel-torque and at
// least one --station): the imaging plan of issue 16 as POST /v1/schedules
// makes it (core/imaging: target-pointing profiles, eigenaxis slews, the
// settle margin, ground-station contacts, the upload deadline; the same
// defaults and the same JSON, api/imaging_json.h), optionally flown through
// the reaction-wheel dynamics (--flythrough, core/imaging/plan_flythrough.h).

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <span>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/flyby/exact_predictor.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/flyby/thesis_runner.h"
#include "core/imaging/imaging_planner.h"
#include "core/imaging/plan_flythrough.h"
#include "core/imaging/uplink.h"
#include "core/ogns/duty_cycle_schedule.h"
#include "api/imaging_json.h"
#include "server/command_registry.h"
#include "server/eop_option.h"
#include "server/flyby_inputs.h"

namespace ogns::server {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct PlanFlags {
  std::string tle;
  long long norad = -1;
  std::string targets_file;
  std::vector<std::string> targets;
  std::string start;
  double days = 7.0;
  double mask_deg = 0.0;
  double sun_deg = std::nan("");
  double buffer_s = 60.0, ttff_s = 180.0, min_off_gap_s = 600.0, power_w = 1.0;
  double sigma0_s = 0.1, rate_s_per_day = 0.5, accel_s_per_day2 = 0.0, k_sigma = 3.0;
  std::string predictor = "exact";
  double dut1_s = 0.0;
  std::string eop_file;
  bool csv = false, json = false;
  std::string output;
  // imaging (issue 16); the API's defaults (api/planning_service.cpp)
  std::vector<double> inertia;  // Ixx,Iyy,Izz [kg m^2]
  double wheel_momentum_nms = 0.0, wheel_torque_nm = 0.0;
  double max_rate_deg_s = 0.0, max_accel_deg_s2 = 0.0;
  std::vector<double> boresight{0.0, 0.0, 1.0}, secondary_axis{1.0, 0.0, 0.0};
  std::string secondary = "velocity";
  double max_off_nadir_deg = 45.0, image_duration_s = 0.0, min_image_s = 10.0, settle_s = 5.0;
  std::vector<std::string> stations;
  std::string stations_file;
  double station_mask_deg = 5.0;
  double uplink_margin_s = 600.0, min_contact_s = 60.0, uplink_lookback_h = 24.0;
  bool flythrough = false;
  bool imaging() const { return !inertia.empty() || wheel_momentum_nms > 0.0 || wheel_torque_nm > 0.0 || !stations.empty() || !stations_file.empty(); }
};

std::string utc(const Instant& t) { return t.toIso8601(3); }

Eigen::Vector3d vec3Flag(const std::vector<double>& v, const char* field) {
  if (v.size() != 3) {
    throw Error(ErrorCode::kInvalidArgument, std::string("--") + field + " takes three numbers x,y,z",
                {.field = field, .got = std::to_string(v.size()) + " numbers"});
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

imaging::ImagingConfig imagingConfigOf(const PlanFlags& o) {
  imaging::ImagingConfig c;
  if (o.inertia.empty()) throw Error(ErrorCode::kInvalidArgument, "imaging needs --inertia Ixx,Iyy,Izz [kg m^2]", {.field = "inertia_kgm2"});
  c.agility.inertia_kgm2 = vec3Flag(o.inertia, "inertia").asDiagonal();
  c.agility.wheel_momentum_nms = o.wheel_momentum_nms;
  c.agility.wheel_torque_nm = o.wheel_torque_nm;
  if (o.max_rate_deg_s < 0.0 || o.max_accel_deg_s2 < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "--max-rate and --max-accel must be > 0",
                {.field = o.max_rate_deg_s < 0.0 ? "max_rate_deg_s" : "max_accel_deg_s2"});
  }
  c.agility.rate_cap_radps = o.max_rate_deg_s * kDeg;
  c.agility.accel_cap_radps2 = o.max_accel_deg_s2 * kDeg;
  c.pointing.boresight_B = vec3Flag(o.boresight, "boresight");
  c.pointing.secondary_B = vec3Flag(o.secondary_axis, "secondary-axis");
  if (o.secondary == "sun") c.pointing.secondary = imaging::SecondaryReference::kSun;
  else if (o.secondary == "velocity") c.pointing.secondary = imaging::SecondaryReference::kVelocity;
  else throw Error(ErrorCode::kInvalidArgument, "unknown --secondary", {.field = "secondary", .expected = "sun | velocity", .got = o.secondary});
  c.max_off_nadir_rad = o.max_off_nadir_deg * kDeg;
  c.image_duration_s = o.image_duration_s;
  c.min_image_s = o.min_image_s;
  c.settle_s = o.settle_s;
  imaging::validateImagingConfig(c);
  return c;
}

struct ImagingOutput {
  imaging::ImagingPlan plan;
  std::vector<Target> stations;
  std::vector<Pass> contacts;
  std::optional<Instant> first_command;
  imaging::UplinkChoice uplink;
  std::optional<imaging::FlythroughResult> flight;
  imaging::FlythroughConfig flight_config;
};

// The API's runImaging (api/planning_service.cpp) on the command line's inputs.
// contact_eph: the same orbit from start - uplink lookback (contacts are
// searched from there, as the API does).
ImagingOutput runImagingPlan(const PlanFlags& o, const ItrfEphemeris& eph, const ItrfEphemeris& contact_eph,
                             const EarthOrientation& eop,
                             std::span<const Pass> passes, std::span<const Target> targets, const DutyCycleSchedule& s,
                             const Instant& start, const Instant& stop) {
  ImagingOutput out;
  const imaging::ImagingConfig c = imagingConfigOf(o);
  if (!o.stations_file.empty()) out.stations = flyby::readTargets(o.stations_file, o.station_mask_deg);
  for (const std::string& t : o.stations) out.stations.push_back(flyby::parseTargetArgument(t, o.station_mask_deg));
  if (out.stations.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "imaging needs an uplink station: --station Name:lat,lon[,height[,mask]] or --stations FILE",
                {.field = "stations"});
  }
  if (o.uplink_margin_s < 0.0 || o.min_contact_s < 0.0 || o.uplink_lookback_h < 0.0 || o.uplink_lookback_h > 72.0) {
    throw Error(ErrorCode::kInvalidArgument, "--uplink-margin and --min-contact must be >= 0, --uplink-lookback in 0..72 h",
                {.field = "uplink"});
  }
  const Instant t0 = std::max(start, eph.begin()), t1 = std::min(stop, eph.end());
  const imaging::PointingGeometry geo(eph, eop, c.pointing);
  out.plan = imaging::planImaging(geo, passes, targets, t0, t1, c);
  if (!s.commands.empty()) out.first_command = s.commands.front().t;
  for (const auto& seg : out.plan.timeline) {
    if (seg.kind == imaging::SegmentKind::kSlew) {
      if (!out.first_command || seg.start < *out.first_command) out.first_command = seg.start;
      break;
    }
  }
  const Instant c0 = std::max(contact_eph.begin(), start - Duration::seconds(o.uplink_lookback_h * 3600.0));
  out.contacts = findPassesExact(contact_eph, out.stations, c0, std::min(t1, contact_eph.end()));
  if (out.contacts.empty()) {
    throw Error(ErrorCode::kUnprocessable, "no contact of the stations with the satellite between " + c0.toIso8601(0) +
                                               " and " + t1.toIso8601(0) + ": add a station or lower its mask",
                {.field = "stations"});
  }
  std::vector<std::string> names;
  for (const Target& t : out.stations) names.push_back(t.name);
  if (out.first_command) {
    out.uplink = imaging::chooseUplinkContact(out.contacts, names, *out.first_command, o.uplink_margin_s, o.min_contact_s);
  } else {
    out.uplink.ok = true;
    out.uplink.note = "no commands in the horizon: nothing to upload";
  }
  if (o.flythrough) {
    out.flight_config.wheel = imaging::flightWheelFor(c.agility);
    out.flight = imaging::flyImagingPlan(geo, out.plan, targets, out.flight_config);
  }
  return out;
}

void runPlan(const PlanFlags& o) {
  std::vector<sgp4::MeanElements> sets = flyby::readElementSets(o.tle);
  if (o.norad >= 0) {
    std::erase_if(sets, [&](const sgp4::MeanElements& e) { return e.catalog_number != o.norad; });
    if (sets.empty()) {
      throw Error(ErrorCode::kNotFound, "the element-set file has no satellite with this catalog number",
                  {.file = o.tle, .field = "norad", .got = std::to_string(o.norad)});
    }
  }
  if (sets.size() > 1) {
    throw Error(ErrorCode::kInvalidArgument,
                "the element-set file holds " + std::to_string(sets.size()) + " satellites: choose one with --norad",
                {.file = o.tle, .field = "norad", .expected = "one satellite"});
  }
  const sgp4::MeanElements& el = sets.front();
  std::vector<Target> targets;
  if (!o.targets_file.empty()) targets = flyby::readTargets(o.targets_file, o.mask_deg);
  for (const std::string& t : o.targets) targets.push_back(flyby::parseTargetArgument(t, o.mask_deg));
  if (targets.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "no targets: give --targets FILE or --target Name:lat,lon",
                {.field = "targets"});
  }
  if (!std::isnan(o.sun_deg)) {
    for (Target& t : targets)
      if (!t.min_sun_elevation_rad) t.min_sun_elevation_rad = o.sun_deg * kDeg;
  }
  if (!(o.days > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "--days must be positive", {.field = "days", .got = std::to_string(o.days)});
  }
  const Instant start = o.start.empty() ? el.epoch() : flyby::parseTimeArgument(o.start, "--start");
  const Instant stop = start + Duration::days(o.days);
  const api::EopUse eop_use = commandEop(o.eop_file, o.dut1_s, start);
  const EarthOrientation eop = eop_use.eop;
  std::fprintf(stderr, "ogns plan: %s\n", eop_use.describe().c_str());

  // Predictions look one window lead ahead of the horizon and behind it, so
  // a flyby just after the start or the stop still gets its window.
  const double lead_s = o.buffer_s + o.ttff_s + 600.0;
  const Instant p0 = start - Duration::seconds(lead_s), p1 = stop + Duration::seconds(lead_s);
  const Sgp4Ephemeris eph(el, p0, p1, eop);
  std::vector<Pass> passes;
  if (o.predictor == "exact") {
    ExactSearchOptions xo;
    xo.eop = eop;
    passes = findPassesExact(eph, targets, p0, p1, xo);
  } else if (o.predictor == "thesis" || o.predictor == "thesis-spherical") {
    ThesisPredictorConfig cfg;
    cfg.spherical = o.predictor == "thesis-spherical";
    cfg.initial_period_s = eph.periodSeconds();
    passes = passesOf(runThesisPredictor(eph, targets, p0, p1, 1.0, cfg));
  } else {
    throw Error(ErrorCode::kInvalidArgument, "unknown --predictor",
                {.field = "predictor", .expected = "exact, thesis or thesis-spherical", .got = o.predictor});
  }

  ScheduleParameters sp;
  sp.buffer_s = o.buffer_s;
  sp.ttff_s = o.ttff_s;
  sp.min_off_gap_s = o.min_off_gap_s;
  sp.receiver_power_w = o.power_w;
  sp.timing = {o.sigma0_s, o.rate_s_per_day, o.accel_s_per_day2, o.k_sigma};
  sp.ephemeris_epoch = el.epoch();
  sp.ephemeris_source = eph.describe() + (el.object_name.empty() ? "" : " (" + el.object_name + ")");
  const DutyCycleSchedule s = buildDutyCycleSchedule(passes, targets, start, stop, sp);
  std::size_t served = 0;  // flybys with a window in the horizon
  for (const ReceiverWindow& w : s.windows) served += w.reasons.size();
  std::optional<ImagingOutput> img;
  if (o.imaging()) {
    const Sgp4Ephemeris contact_eph(el, std::min(p0, start - Duration::seconds(std::clamp(o.uplink_lookback_h, 0.0, 72.0) * 3600.0)),
                                    p1, eop);
    img = runImagingPlan(o, eph, contact_eph, eop, passes, targets, s, start, stop);
  }

  FILE* out = stdout;
  std::unique_ptr<FILE, int (*)(FILE*)> file(nullptr, std::fclose);
  if (!o.output.empty() && o.output != "-") {
    file.reset(std::fopen(o.output.c_str(), "w"));
    if (!file) throw Error(ErrorCode::kIo, "cannot write the output file", {.file = o.output});
    out = file.get();
  }
  const double age_end = (stop - sp.ephemeris_epoch).toDays();
  auto reasonText = [&](const ReceiverWindow& w) {
    std::string r;
    for (const WindowReason& x : w.reasons) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s%s %s..%s max %.1f deg margin %.1f s", r.empty() ? "" : "; ",
                    x.target_name.c_str(), x.rise.toIso8601(0).c_str(), x.set.toIso8601(0).substr(11).c_str(),
                    x.max_elevation_rad / kDeg, x.margin_s);
      r += buf;
    }
    return r;
  };
  if (o.json) {
    nlohmann::ordered_json j;
    j["ephemeris_source"] = sp.ephemeris_source;
    j["ephemeris_epoch_utc"] = utc(sp.ephemeris_epoch);
    j["ephemeris_age_days"] = {{"at_start", s.ephemeris_age_days_at_start}, {"at_stop", age_end}};
    j["horizon"] = {{"start_utc", utc(start)}, {"stop_utc", utc(stop)}, {"days", o.days}};
    j["predictor"] = o.predictor;
    j["eop"] = eop_use.toJson();
    j["parameters"] = {{"buffer_s", sp.buffer_s},
                       {"ttff_s", sp.ttff_s},
                       {"min_off_gap_s", sp.min_off_gap_s},
                       {"receiver_power_w", sp.receiver_power_w},
                       {"timing_sigma0_s", sp.timing.sigma0_s},
                       {"timing_rate_s_per_day", sp.timing.rate_s_per_day},
                       {"timing_accel_s_per_day2", sp.timing.accel_s_per_day2},
                       {"timing_k_sigma", sp.timing.k_sigma}};
    nlohmann::ordered_json ws = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < s.windows.size(); ++i) {
      const ReceiverWindow& w = s.windows[i];
      nlohmann::ordered_json rs = nlohmann::ordered_json::array();
      for (const WindowReason& x : w.reasons) {
        rs.push_back({{"target", x.target_name},
                      {"rise_utc", utc(x.rise)},
                      {"set_utc", utc(x.set)},
                      {"max_elevation_deg", x.max_elevation_rad / kDeg},
                      {"margin_s", x.margin_s}});
      }
      ws.push_back({{"window", i + 1},
                    {"gps_on_utc", utc(w.gps_on)},
                    {"ods_fine_utc", utc(w.fine_start)},
                    {"ods_coarse_utc", utc(w.fine_end)},
                    {"gps_off_utc", utc(w.gps_off)},
                    {"on_s", w.onSeconds()},
                    {"reasons", rs}});
    }
    j["windows"] = ws;
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const TimedCommand& c : s.commands) {
      cs.push_back({{"t_utc", utc(c.t)}, {"command", receiverCommandName(c.command)}, {"window", c.window + 1}});
    }
    j["commands"] = cs;
    j["summary"] = {{"windows", s.windows.size()},
                    {"flybys", served},
                    {"on_s", s.on_seconds},
                    {"duty_cycle", s.duty_cycle},
                    {"energy_wh", s.energy_wh}};
    if (img) {
      const nlohmann::json plan = api::imagingPlanJson(img->plan, targets, {}, img->flight ? &*img->flight : nullptr,
                                                       img->flight ? &img->flight_config : nullptr);
      nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
      for (const Pass& c : img->contacts) {
        contacts.push_back({{"station", img->stations[c.target].name},
                            {"rise", utc(c.rise)},
                            {"culmination", utc(c.culmination)},
                            {"set", utc(c.set)},
                            {"duration_s", c.durationSeconds()},
                            {"max_elevation_deg", c.max_elevation_rad / kDeg},
                            {"mask_deg", img->stations[c.target].min_elevation_rad / kDeg}});
      }
      j["imaging"] = {{"plan", nlohmann::ordered_json::parse(plan.dump())},
                      {"contacts", contacts},
                      {"uplink",
                       {{"ok", img->uplink.ok},
                        {"first_command", img->first_command ? nlohmann::ordered_json(utc(*img->first_command)) : nlohmann::ordered_json(nullptr)},
                        {"deadline", img->uplink.ok && img->uplink.contact ? nlohmann::ordered_json(utc(img->uplink.deadline)) : nlohmann::ordered_json(nullptr)},
                        {"station", img->uplink.contact ? nlohmann::ordered_json(img->stations[img->contacts[*img->uplink.contact].target].name) : nlohmann::ordered_json(nullptr)},
                        {"note", img->uplink.note}}}};
    }
    std::fprintf(out, "%s\n", j.dump(2).c_str());
    return;
  }
  if (o.csv) {
    std::fprintf(out, "# ogns plan: %s; horizon %s .. %s; duty cycle %.3f %%, energy %.2f Wh\n",
                 sp.ephemeris_source.c_str(), utc(start).c_str(), utc(stop).c_str(), 100.0 * s.duty_cycle,
                 s.energy_wh);
    std::fprintf(out, "t_utc,command,window,reasons\n");
    for (const TimedCommand& c : s.commands) {
      std::fprintf(out, "%s,%s,%zu,\"%s\"\n", utc(c.t).c_str(), receiverCommandName(c.command), c.window + 1,
                   reasonText(s.windows[c.window]).c_str());
    }
    return;
  }
  std::fprintf(out, "ephemeris: %s; age %.2f d at the start, %.2f d at the end\n", sp.ephemeris_source.c_str(),
               s.ephemeris_age_days_at_start, age_end);
  std::fprintf(out,
               "timing margin (along-track, from the ephemeris age): %.1f x (%.2f s + %.2f s/day) = %.1f s at the start, "
               "%.1f s at the end\n",
               sp.timing.k_sigma, sp.timing.sigma0_s, sp.timing.rate_s_per_day,
               sp.timing.marginAt(s.ephemeris_age_days_at_start), sp.timing.marginAt(age_end));
  std::fprintf(out,
               "horizon: %s .. %s (%.2f d); predictor %s; buffer %.0f s, TTFF %.0f s, min off gap %.0f s, receiver "
               "%.2f W\n\n",
               utc(start).c_str(), utc(stop).c_str(), o.days, o.predictor.c_str(), sp.buffer_s, sp.ttff_s,
               sp.min_off_gap_s, sp.receiver_power_w);
  std::fprintf(out, "%3s  %-20s %-20s %-20s %-20s %7s  %s\n", "#", "GPS_ON (UTC)", "ODS_FINE", "ODS_COARSE", "GPS_OFF",
               "on min", "reasons (predicted rise..set, max elevation, margin)");
  for (std::size_t i = 0; i < s.windows.size(); ++i) {
    const ReceiverWindow& w = s.windows[i];
    std::fprintf(out, "%3zu  %-20s %-20s %-20s %-20s %7.2f  %s\n", i + 1, w.gps_on.toIso8601(0).c_str(),
                 w.fine_start.toIso8601(0).c_str(), w.fine_end.toIso8601(0).c_str(), w.gps_off.toIso8601(0).c_str(),
                 w.onSeconds() / 60.0, reasonText(w).c_str());
  }
  std::fprintf(out,
               "\n%zu windows for %zu predicted flybys; receiver on %.1f min of %.1f (duty cycle %.3f %%, GPS_ON to "
               "GPS_OFF, TTFF included); energy %.2f Wh\n",
               s.windows.size(), served, s.on_seconds / 60.0, (stop - start).toMinutes(), 100.0 * s.duty_cycle,
               s.energy_wh);
  if (img) {
    const imaging::ImagingPlan& ip = img->plan;
    std::map<std::size_t, const imaging::FlybyFlight*> flights;
    if (img->flight) for (const auto& f : img->flight->flights) flights[f.flyby] = &f;
    std::fprintf(out, "\nimaging: %zu flybys, %zu imageable, %.0f s imaged (off-nadir <= %.1f deg, settle %.1f s)\n",
                 ip.flybys.size(), ip.imageable, ip.image_seconds, ip.config.max_off_nadir_rad / kDeg, ip.config.settle_s);
    std::fprintf(out, "%-16s %-20s %-20s %7s %8s %9s %10s %8s %s  %s\n", "target", "status", "image start (UTC)", "slew_s",
                 "slew_deg", "peak_dps", "peak_dps2", "image_s", img->flight ? "  within%  max_deg" : "", "reason");
    for (std::size_t i = 0; i < ip.flybys.size(); ++i) {
      const imaging::FlybyImaging& f = ip.flybys[i];
      const bool sl = f.slew.has_value(), ok = f.status == imaging::ImagingStatus::kImageable;
      std::string fly;
      if (auto it = flights.find(i); it != flights.end()) {
        char b[64];
        std::snprintf(b, sizeof b, " %8.2f %8.3f", 100.0 * it->second->within_fraction, it->second->max_error_rad / kDeg);
        fly = b;
      } else if (img->flight) {
        fly = std::string(18, ' ');
      }
      std::fprintf(out, "%-16s %-20s %-20s %7.1f %8.1f %9.3f %10.3f %8.1f%s  %s\n", targets[f.target].name.c_str(),
                   imaging::imagingStatusName(f.status), ok ? f.image_start.toIso8601(0).c_str() : "-",
                   sl ? f.slew->slew.duration() : 0.0, sl ? f.slew->slew.angle() / kDeg : 0.0, sl ? f.slew->peakRate() / kDeg : 0.0,
                   sl ? f.slew->peakAccel() / kDeg : 0.0, f.imageSeconds(), fly.c_str(), f.reason.c_str());
    }
    std::fprintf(out, "contacts: %zu; upload: %s%s\n", img->contacts.size(), img->uplink.ok ? "ok, deadline " : "NOT POSSIBLE: ",
                 img->uplink.ok && img->uplink.contact ? (utc(img->uplink.deadline) + " (" + img->uplink.note + ")").c_str()
                                                       : img->uplink.note.c_str());
    if (img->flight) {
      std::fprintf(out, "fly-through (wheel dynamics): worst window %.2f %% within %.2f deg, worst error %.3f deg\n",
                   100.0 * img->flight->worst_within_fraction, img->flight_config.tolerance_rad / kDeg,
                   img->flight->worst_max_error_rad / kDeg);
    }
  }
  std::fprintf(out, "command list: --csv (or --json for everything)\n");
}

void setupPlan(CLI::App& app) {
  auto o = std::make_shared<PlanFlags>();
  CLI::App* cmd = app.add_subcommand("plan", "GPS receiver duty-cycle schedule around target flybys");
  cmd->footer(
      "Examples:\n"
      "  ogns plan --tle grace-a.tle --targets tests/data/targets/cities23.csv --start 2007-03-21T00:00:00Z --days 7\n"
      "  ogns plan --tle iss.tle --target Halifax:44.6488,-63.5752 --mask 30 --sun 0 --csv > commands.csv\n"
      "Each flyby (exact predictor on SGP4) gets the receiver on from rise - margin - buffer - TTFF (GPS_ON) to\n"
      "set + margin + buffer (GPS_OFF); fine OD (ODS_FINE) from the expected first fix. margin = k x (sigma0 +\n"
      "rate x TLE age) is the along-track timing uncertainty of the TLE. Windows closer than --min-off-gap merge.\n"
      "Imaging (issue 16; the plan POST /v1/schedules makes with an imaging block):\n"
      "  ogns plan --tle grace-a.tle --targets tests/data/targets/cities23.csv --mask 30 --days 1 \\\n"
      "      --inertia 0.02605,0.02605,0.02605 --wheel-momentum 1.906e-3 --wheel-torque 1.157e-3 \\\n"
      "      --max-off-nadir 45 --image-duration 60 --station Kourou:5.25,-52.8,0,10 --json\n"
      "  ogns plan --tle sat.tle --target Berlin:52.52,13.40 --mask 30 --inertia 0.08,0.10,0.05 --wheel-momentum 0.019 \\\n"
      "      --wheel-torque 0.001157 --boresight 0,0,1 --secondary sun --stations stations.csv --flythrough\n"
      "Every flyby is imageable or not with the reason; slews are minimum-time eigenaxis slews within\n"
      "L_RW / I and tau / I; --flythrough flies the plan through 3 reaction wheels and reports per flyby the\n"
      "share of the image window with the boresight within 0.5 deg.");
  cmd->add_option("--tle", o->tle, "TLE or OMM file of the satellite")->required();
  cmd->add_option("--norad", o->norad, "catalog number when the file holds several satellites");
  cmd->add_option("--targets", o->targets_file, "target list (name,lat_deg,lon_deg[,height_m,mask_deg,sun_deg])");
  cmd->add_option("--target", o->targets, "a target Name:lat,lon[,height] (repeatable)");
  cmd->add_option("--start", o->start, "horizon start (ISO 8601 UTC or '... GPST'; default: the TLE epoch)");
  cmd->add_option("--days", o->days, "horizon length [days] (default 7)");
  cmd->add_option("--mask", o->mask_deg, "elevation mask [deg] for targets without their own (default 0)")
      ->check(CLI::Range(0.0, 90.0));
  cmd->add_option("--sun", o->sun_deg, "daylight only: Sun elevation at the target >= this [deg]");
  cmd->add_option("--buffer", o->buffer_s, "buffer before rise and after set [s] (default 60, thesis 4.2)");
  cmd->add_option("--ttff", o->ttff_s, "receiver time to first fix [s] (default 180)");
  cmd->add_option("--min-off-gap", o->min_off_gap_s, "merge windows closer than this [s] (default 600)");
  cmd->add_option("--power", o->power_w, "receiver power when on [W] (default 1)");
  cmd->add_option("--timing-sigma0", o->sigma0_s, "along-track timing sigma at the TLE epoch [s] (default 0.1)");
  cmd->add_option("--timing-rate", o->rate_s_per_day, "its growth [s/day] (default 0.5)");
  cmd->add_option("--timing-accel", o->accel_s_per_day2, "quadratic growth [s/day^2] (default 0)");
  cmd->add_option("--k-sigma", o->k_sigma, "margin = k x sigma (default 3)");
  cmd->add_option("--predictor", o->predictor, "exact (default), thesis or thesis-spherical");
  cmd->add_option("--dut1", o->dut1_s, "UT1-UTC [s] (default 0; --eop is better)");
  cmd->add_option("--eop", o->eop_file, kEopOptionHelp);
  cmd->add_flag("--csv", o->csv, "the command list as CSV");
  cmd->add_flag("--json", o->json, "everything as JSON");
  cmd->add_option("-o,--output", o->output, "write to this file instead of standard output");
  cmd->add_option("--inertia", o->inertia, "imaging: principal inertia Ixx,Iyy,Izz [kg m^2]")->delimiter(',');
  cmd->add_option("--wheel-momentum", o->wheel_momentum_nms, "imaging: wheel momentum storage L_RW [N m s]");
  cmd->add_option("--wheel-torque", o->wheel_torque_nm, "imaging: wheel torque [N m]");
  cmd->add_option("--max-rate", o->max_rate_deg_s, "imaging: slew rate cap [deg/s] (default: L_RW / I)");
  cmd->add_option("--max-accel", o->max_accel_deg_s2, "imaging: slew acceleration cap [deg/s^2] (default: tau / I)");
  cmd->add_option("--boresight", o->boresight, "imaging: camera boresight body axis x,y,z (default 0,0,1)")->delimiter(',');
  cmd->add_option("--secondary-axis", o->secondary_axis, "imaging: body axis steered to the secondary (default 1,0,0)")
      ->delimiter(',');
  cmd->add_option("--secondary", o->secondary, "imaging: secondary reference velocity (default) or sun");
  cmd->add_option("--max-off-nadir", o->max_off_nadir_deg, "imaging: off-nadir limit [deg] (default 45)");
  cmd->add_option("--image-duration", o->image_duration_s, "imaging: image length centred on culmination [s] (0: whole window)");
  cmd->add_option("--min-image", o->min_image_s, "imaging: shortest useful image [s] (default 10)");
  cmd->add_option("--settle", o->settle_s, "imaging: tracking margin after each slew [s] (default 5)");
  cmd->add_option("--station", o->stations, "imaging: uplink station Name:lat,lon[,height[,mask]] (repeatable)");
  cmd->add_option("--stations", o->stations_file, "imaging: station list file (the target-list format)");
  cmd->add_option("--station-mask", o->station_mask_deg, "imaging: mask for stations without their own [deg] (default 5)");
  cmd->add_option("--uplink-margin", o->uplink_margin_s, "imaging: contact must end this long before the first command [s] (600)");
  cmd->add_option("--min-contact", o->min_contact_s, "imaging: shortest contact for an upload [s] (default 60)");
  cmd->add_option("--uplink-lookback", o->uplink_lookback_h, "imaging: contacts searched from start minus this [h] (24)");
  cmd->add_flag("--flythrough", o->flythrough, "imaging: fly the plan through the reaction-wheel dynamics");
  cmd->callback([o] { runPlan(*o); });
}

const CommandRegistrar reg{"plan", 43, &setupPlan};

}  // namespace
}  // namespace ogns::server
