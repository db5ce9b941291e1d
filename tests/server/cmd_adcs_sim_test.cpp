// `ogns adcs-sim` in-process: a short detumble-then-point run (needs the
// IGRF table from shared data), and bad scenarios, each of which must name
// the field (its JSON path) and the expected range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tests/support/cli_run.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

using test::runOgns;
using test::slurp;

std::string write(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + name;
  std::ofstream(p) << text;
  return p;
}

const char* kGood = R"({
  "duration_orbits": 0.4, "control_period_s": 2,
  "spacecraft": {"inertia_kgm2": [1.62e-3, 1.76e-3, 1.84e-3], "residual_dipole_Am2": [0.005, 0, 0]},
  "initial": {"rate_degps": [20, -20, 10], "attitude_rotvec_deg": [0, 57.3, 28.6]},
  "controller": {"mode": "detumble_then_pointing", "detumble_law": "gyro"},
  "disturbances": {"aero_model": "moving_cp_eq312a"}
})";

TEST(CmdAdcsSimIntegration, DetumbleThenPointSummaryAndSeries) {
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt");
  const std::string dir = ::testing::TempDir();
  runOgns({"adcs-sim", write("good.json", kGood), "--igrf", test::sharedData("igrf/igrf14coeffs.txt"), "-o",
           dir + "summary.json", "--out", dir + "series.csv", "--every", "10"});
  const auto j = nlohmann::json::parse(slurp(dir + "summary.json"));
  EXPECT_NE(j["estimator"].get<std::string>().find("truth"), std::string::npos);
  // 30 deg/s with gyro feedback at k 3500 (the plumbing is checked here; the
  // detumbling physics in tests/ingest/adcs_closed_loop_test.cpp): the rate
  // at least halves within 0.4 orbit and energy is spent. (From this attitude
  // the 5 deg/s criterion is not reached in 0.4 orbit: 5.95 deg/s.)
  std::printf("detumbled at %.0f s with %.1f J; final |w_BO| %.2f deg/s\n", j["detumble_time_s"].get<double>(),
              j["detumble_energy_J"].get<double>(), j["final_rate_BO_degps"].get<double>());
  EXPECT_LT(j["final_rate_BO_degps"].get<double>(), 15.0);
  EXPECT_GT(j["total_energy_J"].get<double>(), 0.0);
  EXPECT_NEAR(j["samples"].get<double>(), 0.4 * j["orbit"]["orbital_period_s"].get<double>() / 2.0, 3.0);  // one per 2 s period
  EXPECT_LE(j["peak_power_mW"].get<double>(), 3 * 0.8 * 3.3 * 3.3 / 42.0 * 1e3 + 1e-9);
  const std::string csv = slurp(dir + "series.csv");
  EXPECT_EQ(csv.rfind("t_s,qw,qx,qy,qz", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 100);
}

// The MEKF in the loop: 0.4 orbit of pointing from the true attitude (the
// filter started there; at the seed epoch the orbit starts in eclipse, where
// a single-frame start has no Sun), least-squares dipole estimate. Checks the
// plumbing: the summary says "mekf", the estimate error is small, the series
// carries the estimate columns.
TEST(CmdAdcsSimIntegration, MekfInTheLoopIsReportedWithItsError) {
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt");
  const std::string dir = ::testing::TempDir();
  const char* sc = R"({
    "duration_orbits": 0.4, "control_period_s": 0.5,
    "spacecraft": {"inertia_kgm2": [1.62e-3, 1.76e-3, 1.84e-3], "residual_dipole_Am2": [0.005, 0, 0]},
    "initial": {"rate_degps": [0.2, -0.1, 0.1], "attitude_rotvec_deg": [5, -3, 4]},
    "controller": {"mode": "pointing", "pd": {"k_e": 7e-8, "k_w": 2e-5}, "dipole_estimator": "least_squares",
                   "dipole_ls": {"warmup_s": 300}},
    "sensors": {"seed": 7}, "mekf": {"start": "true_attitude"}
  })";
  runOgns({"adcs-sim", write("mekf.json", sc), "--igrf", test::sharedData("igrf/igrf14coeffs.txt"), "-o",
           dir + "mekf_summary.json", "--out", dir + "mekf_series.csv", "--every", "100"});
  const auto j = nlohmann::json::parse(slurp(dir + "mekf_summary.json"));
  EXPECT_EQ(j["estimator_kind"], "mekf");
  EXPECT_NE(j["estimator"].get<std::string>().find("MEKF"), std::string::npos);
  EXPECT_EQ(j["mekf_start"], "true_attitude");
  EXPECT_EQ(j["estimator_valid_from_s"].get<double>(), 0.0);
  EXPECT_EQ(j["dipole_estimator"], "least_squares");
  EXPECT_GT(j["estimator_measurements"]["magnetometer_used"].get<int>(), 1000);
  // Whole run (no "after the first orbit" in 0.4 orbit): the final error is a sample of the filter's accuracy.
  EXPECT_LT(j["final_nadir_error_deg"].get<double>(), 90.0);
  const std::string csv = slurp(dir + "mekf_series.csv");
  EXPECT_NE(csv.find("estimate_valid,estimate_error_deg"), std::string::npos);
  // Every written sample has a valid estimate; after the first 200 s (the
  // gyro bias, unknown to the filter at 1 deg/s, settles: ~9 deg at 50 s)
  // within 2 deg of the truth (measured <= 0.86 deg).
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    const auto last = line.rfind(',');
    const auto prev = line.rfind(',', last - 1);
    EXPECT_EQ(line.substr(prev + 1, last - prev - 1), "1") << line;
    if (std::stod(line) >= 200.0) {
      EXPECT_LT(std::stod(line.substr(last + 1)), 2.0) << line;
    }
    ++rows;
  }
  EXPECT_GT(rows, 10);
}

struct Bad { const char* name; std::string json; std::string field; std::string expected_part; };

TEST(CmdAdcsSim, BadScenariosNameFieldAndRange) {
  const std::string base_sc = R"("spacecraft": {"inertia_kgm2": [1e-3, 1e-3, 1e-3]})";
  const Bad cases[] = {
      {"missing_mode", R"({"duration_orbits": 1, "control_period_s": 0.5, )" + base_sc + R"(, "controller": {}})",
       "controller.mode", "one of"},
      {"missing_duration", R"({"control_period_s": 0.5, )" + base_sc + R"(, "controller": {"mode": "pointing"}})",
       "duration_orbits", "(0, 30]"},
      {"unknown_field", R"({"duration_orbits": 1, "control_period_s": 0.5, )" + base_sc +
                            R"(, "controller": {"mode": "pointing", "pd": {"k_e": 1e-7, "kw": 1}}})",
       "controller.pd.kw", "k_e"},
      {"unknown_top", R"({"duration_orbits": 1, "control_period_s": 0.5, "durations": 3, )" + base_sc +
                          R"(, "controller": {"mode": "pointing"}})",
       "durations", "duration_orbits"},
      {"period_range", R"({"duration_orbits": 1, "control_period_s": 20, )" + base_sc + R"(, "controller": {"mode": "pointing"}})",
       "control_period_s", "(0, 10]"},
      {"inertia_sign", R"({"duration_orbits": 1, "control_period_s": 0.5, "spacecraft": {"inertia_kgm2": [1e-3, -1e-3, 1e-3]},
                           "controller": {"mode": "pointing"}})",
       "spacecraft.inertia_kgm2[1]", "(0, 100]"},
      {"law_value", R"({"duration_orbits": 1, "control_period_s": 0.5, )" + base_sc +
                        R"(, "controller": {"mode": "pointing", "detumble_law": "bdott"}})",
       "controller.detumble_law", "\"bangbang\""},
      {"type", R"({"duration_orbits": "7", "control_period_s": 0.5, )" + base_sc + R"(, "controller": {"mode": "pointing"}})",
       "duration_orbits", "a number"},
      {"env_step", R"({"duration_orbits": 1, "control_period_s": 0.5, "environment_step_s": 1.2, )" + base_sc +
                       R"(, "controller": {"mode": "pointing"}})",
       "environment_step_s", "multiple"},
      {"duty", R"({"duration_orbits": 1, "control_period_s": 0.5, )" + base_sc +
                   R"(, "actuators": {"magnetorquer": {"max_duty": 1.5}}, "controller": {"mode": "pointing"}})",
       "actuators.magnetorquer.max_duty", "(0, 1]"},
      {"estimator_value", R"({"duration_orbits": 1, "control_period_s": 0.5, "estimator": "kalman", )" + base_sc +
                              R"(, "controller": {"mode": "pointing"}})",
       "estimator", "\"mekf\""},
      {"sensors_truth", R"({"duration_orbits": 1, "control_period_s": 0.5, "estimator": "truth", "sensors": {}, )" + base_sc +
                            R"(, "controller": {"mode": "pointing"}})",
       "sensors", "mekf"},
      {"mag_noise", R"({"duration_orbits": 1, "control_period_s": 0.5, "sensors": {"magnetometer": {"noise_nT": -1}}, )" +
                        base_sc + R"(, "controller": {"mode": "pointing"}})",
       "sensors.magnetometer.noise_nT", "[0, 100000]"},
      {"ls_window", R"({"duration_orbits": 1, "control_period_s": 0.5, )" + base_sc +
                        R"(, "controller": {"mode": "pointing", "dipole_estimator": "least_squares",
                                            "dipole_ls": {"window_periods": 0}}})",
       "controller.dipole_ls.window_periods", "[1, 10000]"},
      {"ls_without", R"({"duration_orbits": 1, "control_period_s": 0.5, )" + base_sc +
                         R"(, "controller": {"mode": "pointing", "dipole_ls": {}}})",
       "controller.dipole_ls", "least_squares"},
  };
  for (const Bad& b : cases) {
    try {
      runOgns({"adcs-sim", write(std::string(b.name) + ".json", b.json), "--igrf", "/nonexistent/igrf.txt"});
      ADD_FAILURE() << b.name << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.context().field, b.field) << b.name << ": " << e.what();
      const std::string all = e.context().expected + " " + e.message();
      EXPECT_NE(all.find(b.expected_part), std::string::npos) << b.name << ": " << e.what();
      EXPECT_NE(e.context().file.find(b.name), std::string::npos) << b.name;
    }
  }
  EXPECT_THROW(runOgns({"adcs-sim", write("notjson.json", "{ nope")}), Error);
}

}  // namespace
}  // namespace ogns::server
