// `ogns simulate`: a mission scenario written as the files the rest of ogns
// (and RTKLIB) ingests: the truth orbit (SP3-c), the GPS navigation data
// (RINEX 3.04 nav), the receiver's observations (RINEX 3.04 obs) and a
// scenario.json that says what was simulated. The simulation is core/sim
// (MissionSimulator); the formats are ingest/*_writer; this file wires the
// options, the inputs (TLE, navigation file, on/off schedule), progress
// and the output.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "server/command_registry.h"
#include "server/simulate_files.h"

namespace ogns::server {
namespace {

std::string humanBytes(std::uintmax_t b) {
  char buf[32];
  if (b >= 10 * 1024 * 1024) std::snprintf(buf, sizeof buf, "%.0f MB", static_cast<double>(b) / (1024.0 * 1024.0));
  else if (b >= 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(b) / (1024.0 * 1024.0));
  else std::snprintf(buf, sizeof buf, "%.0f kB", static_cast<double>(b) / 1024.0);
  return buf;
}

void runSimulate(const SimulateOptions& o) {
  const SimulationFiles f = writeSimulation(o);
  const nlohmann::json& j = f.scenario_json;
  const std::filesystem::path &obs_path = f.obs, &nav_path = f.nav, &sp3_path = f.truth, &json_path = f.scenario;
  const std::string& nav_note = f.nav_note;
  if (o.json) {
    nlohmann::json out = f.scenario_json;
    out["out_dir"] = o.out_dir;
    std::cout << out.dump(2) << '\n';
    return;
  }
  if (o.quiet) return;
  auto size = [](const std::filesystem::path& p) {
    std::error_code e;
    return humanBytes(std::filesystem::file_size(p, e));
  };
  const nlohmann::json& sat = j["satellite"];
  const nlohmann::json& st = j["statistics"];
  const nlohmann::json& gps = j["gps"];
  auto ll = [](const nlohmann::json& v) { return static_cast<long long>(v.get<std::int64_t>()); };
  std::printf("ogns simulate: %s, %s orbit, %.1f h from %s (seed %llu)\n", sat["name"].get<std::string>().c_str(),
              sat["orbit_source"].get<std::string>().c_str(), j["span"]["hours"].get<double>(),
              f.start.toIso8601(0).c_str(), static_cast<unsigned long long>(j["seed"].get<std::uint64_t>()));
  std::printf("  %-34s %8s  %s\n", sp3_path.string().c_str(), size(sp3_path).c_str(), "truth orbit + receiver clock (SP3-c)");
  std::printf("  %-34s %8s  %lld GPS records (%s)\n", nav_path.string().c_str(), size(nav_path).c_str(), ll(gps["records"]),
              o.nav_file.empty() ? "reference constellation" : "from the navigation file");
  std::printf("  %-34s %8s  %lld epochs, %lld observations, %.1f satellites per epoch (%lld..%lld)\n",
              obs_path.string().c_str(), size(obs_path).c_str(), ll(st["epochs_written"]), ll(st["observations"]),
              st["satellites_mean"].get<double>(), ll(st["satellites_min"]), ll(st["satellites_max"]));
  std::printf("  %-34s %8s  what was simulated and how\n", json_path.string().c_str(), size(json_path).c_str());
  if (ll(st["epochs_receiver_off"]) + ll(st["epochs_in_ttff"]) > 0)
    std::printf("  receiver off for %lld epochs, waiting for the first fix for %lld\n", ll(st["epochs_receiver_off"]),
                ll(st["epochs_in_ttff"]));
  if (ll(st["no_ephemeris"]) > 0)
    std::printf("  note: %lld satellite-epochs had no navigation record (file coverage)\n", ll(st["no_ephemeris"]));
  if (!nav_note.empty()) std::printf("  note: %s\n", nav_note.c_str());
  std::printf("next: ogns inspect %s\n", obs_path.string().c_str());
}

void setupSimulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a satellite's GPS day: truth orbit (SP3), GPS navigation (RINEX 3 nav) and the receiver's\n"
      "pseudoranges, carrier phases, Dopplers and C/N0 (RINEX 3 obs), plus scenario.json, all reproducible\n"
      "from --seed. Default satellite: a 2U Earth-observation CubeSat in a 500 km Sun-synchronous orbit\n"
      "(LTAN 10:30), integrated with JGM-3 20x20 + drag + Sun/Moon + SRP; default GPS: the published\n"
      "24-slot reference constellation as broadcast ephemerides; receiver: zenith antenna, L1 C/A, TCXO clock.\n"
      "Examples:\n"
      "  ogns simulate --out demo/                                  (a 24 h day, defaults)\n"
      "  ogns simulate --out sso/ --hours 6 --dual-frequency --clock ocxo --seed 7\n"
      "  ogns simulate --out iss/ --tle iss.tle --hours 3 --mask 5\n"
      "  ogns simulate --out el/ --elements 6878.137,0.0011,97.4,120,90,270,2025-03-20T00:00:00Z\n"
      "  ogns simulate --out grace/ --nav ../shared/data/grace-a-2007-080/brdc0800.07n.gz \\\n"
      "       --schedule windows.csv     (real broadcast orbits; receiver on only in the windows: 'on,off' ISO lines)");
  cmd->add_option("--out", o->out_dir, "Output directory (created; files are overwritten)")->required();
  cmd->add_option("--tle", o->tle_file, "TLE file: the first element set gives the initial state (SGP4 at its epoch)");
  cmd->add_option("--elements", o->elements,
                  "Osculating elements a_km,e,i_deg,raan_deg,argp_deg,M_deg,epoch (ECI = CIRS of date)");
  cmd->add_option("--start", o->start,
                  "First epoch, ISO 8601 UTC, rounded up to the interval on GPS time (default: 2025-03-20T00:00:00 GPS;\n"
                  "the TLE or element epoch; the first hour of the --nav file)");
  cmd->add_option("--hours", o->hours, "Span [h]")->capture_default_str()->check(CLI::Range(0.01, 744.0));
  cmd->add_option("--nav", o->nav_file, "Real RINEX navigation file (2, 3 or 4) instead of the reference constellation");
  cmd->add_option("--seed", o->seed, "Random seed: the same seed writes the same bytes")->capture_default_str();
  cmd->add_option("--mask", o->mask_deg, "Elevation mask above the antenna horizon [deg] (negative: below-horizon tracking)")
      ->capture_default_str()
      ->check(CLI::Range(-89.0, 89.0));
  cmd->add_flag("--dual-frequency", o->dual_frequency, "Also L2 P(Y) semi-codeless: C2W, L2W, S2W");
  cmd->add_option("--clock", o->clock, "Receiver oscillator")->check(CLI::IsMember({"tcxo", "ocxo"}))->capture_default_str();
  cmd->add_option("--clock-steering", o->steering, "ms-jumps: whole-millisecond steps keep |b| <= 0.5 ms; free: no steering")
      ->check(CLI::IsMember({"ms-jumps", "free"}))
      ->capture_default_str();
  cmd->add_option("--schedule", o->schedule_file, "CSV of receiver on windows 'on,off' (ISO 8601); off otherwise, TTFF after each switch-on");
  cmd->add_option("--ttff", o->ttff_s, "Time to first fix after each switch-on [s]")->capture_default_str()->check(CLI::Range(0.0, 7200.0));
  cmd->add_option("--interval", o->interval_s, "Observation interval [s]")->capture_default_str()->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("--truth-step", o->truth_step_s, "SP3 epoch interval [s], whole seconds")->capture_default_str()->check(CLI::Range(1.0, 900.0));
  cmd->add_option("--altitude", o->altitude_km, "Default orbit: height of the Sun-synchronous orbit [km]")->capture_default_str();
  cmd->add_option("--ltan", o->ltan_h, "Default orbit: local time of the ascending node [h]")->capture_default_str()->check(CLI::Range(0.0, 23.999));
  cmd->add_option("--channels", o->channels, "Receiver channels")->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_option("--cycle-slips", o->slip_probability, "Cycle-slip probability per satellite and epoch")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--no-iono", o->no_iono, "Switch the ionosphere off");
  cmd->add_flag("--no-doppler", o->no_doppler, "Do not write D1C");
  cmd->add_option("--name", o->name, "Satellite name (MARKER NAME)")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print scenario.json (plus out_dir) instead of the summary");
  cmd->add_flag("--quiet,-q", o->quiet, "No summary or progress");
  cmd->callback([o] { runSimulate(*o); });
}

const CommandRegistrar kRegistrar{"simulate", 60, &setupSimulate};

}  // namespace
}  // namespace ogns::server
