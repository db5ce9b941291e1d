#pragma once
// `ogns simulate` as a function: the mission scenario of the options
// (core/sim/mission_simulator.h) written as files — truth.sp3 (SP3-c, the
// truth orbit and the receiver clock), gps.rnx (RINEX 3 navigation), obs.rnx
// (RINEX 3 observations) and scenario.json (what was simulated and how) —
// in `out_dir`. Used by the CLI (server/cmd_simulate.cpp) and by the demo
// that `make run` loads (server/demo_scenario.h).

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/time/instant.h"

namespace ogns::server {

struct SimulateOptions {
  std::string out_dir;
  std::string tle_file;
  std::string elements;
  std::string start;
  double hours = 24.0;
  std::string nav_file;
  std::uint64_t seed = 1;
  double mask_deg = 10.0;
  bool dual_frequency = false;
  std::string clock = "tcxo";
  std::string steering = "ms-jumps";
  std::string schedule_file;
  double interval_s = 10.0;
  double truth_step_s = 10.0;
  double altitude_km = 500.0;
  double ltan_h = 10.5;
  double ttff_s = 180.0;
  int channels = 12;
  double slip_probability = 0.0;
  bool no_iono = false;
  bool no_doppler = false;
  std::string name = "OGNS-SIM 2U";
  bool json = false;
  bool quiet = false;
};

struct SimulationFiles {
  std::filesystem::path obs, nav, truth, scenario;
  nlohmann::json scenario_json;  // the content of scenario.json
  Instant start, stop;           // the simulated span (GPS time grid)
  std::string nav_note;          // a note on the navigation input, if any
};

// Throws Error(kInvalidArgument) naming the option for bad options,
// Error(kIo) naming the file when a file cannot be written.
SimulationFiles writeSimulation(const SimulateOptions& o);

}  // namespace ogns::server
