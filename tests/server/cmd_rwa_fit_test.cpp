// `ogns rwa-fit` end to end in-process: simulated noisy step telemetry of the
// seed-000 Table 7 wheel (Eq. 5.15 at 10 ms, 1 rad/s noise) written as CSV in
// the seed's units (mA, rpm), fitted back; a friction trend over three
// records with c growing 10 % per record; and bad records.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "core/adcs/reaction_wheel.h"
#include "core/error.h"
#include "tests/support/cli_run.h"

namespace ogns::server {
namespace {

using test::runOgns;
using test::slurp;

constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;

std::string writeStep(const std::string& name, const adcs::WheelParameters& p, double step_mA, unsigned seed) {
  const std::string path = ::testing::TempDir() + name;
  std::vector<double> u(2401, step_mA * 1e-3);
  for (std::size_t k = 0; k < 100; ++k) u[k] = 0.0;  // 1 s at rest, then the step
  const auto y = adcs::simulateWheelDiscrete(p, u, 0.01);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::ofstream f(path);
  f << "time_s,current_mA,speed_rpm,comment\n";
  for (std::size_t k = 0; k < u.size(); ++k)
    f << 0.01 * static_cast<double>(k) << "," << 1e3 * u[k] << "," << (y[k] + n(rng)) / kRpm << ",x\n";
  return path;
}

// Tolerance: 2 % on K_tau, b, c (issue 15) with J given.
TEST(CmdRwaFit, RecoversTable7ParametersFromFourSteps) {
  const adcs::WheelParameters p = adcs::lorisWheelTable7();
  const std::string out = ::testing::TempDir() + "rwa_fit.json";
  runOgns({"rwa-fit", writeStep("s1.csv", p, 500, 1), writeStep("s2.csv", p, 400, 2), writeStep("s3.csv", p, -300, 3),
           writeStep("s4.csv", p, -500, 4), "--inertia", "8.238e-6", "--json", "-o", out});
  const auto j = nlohmann::json::parse(slurp(out));
  const auto& f = j["joint_fit"];
  std::printf("K_tau %.4e b %.4e c %.4e %% fit %.2f\n", f["torque_constant_NmpA"].get<double>(),
              f["viscous_Nms"].get<double>(), f["coulomb_Nm"].get<double>(), f["percent_fit"].get<double>());
  EXPECT_NEAR(f["torque_constant_NmpA"].get<double>(), p.torque_constant_NmpA, 0.02 * p.torque_constant_NmpA);
  EXPECT_NEAR(f["viscous_Nms"].get<double>(), p.viscous_Nms, 0.02 * p.viscous_Nms);
  EXPECT_NEAR(f["coulomb_Nm"].get<double>(), p.coulomb_Nm, 0.02 * p.coulomb_Nm);
  EXPECT_GT(f["percent_fit"].get<double>(), 95.0);
  EXPECT_EQ(j["records"].size(), 4u);
  EXPECT_NEAR(j["sample_time_s"].get<double>(), 0.01, 1e-9);
}

// Three +500 mA records with c 1.108e-3 x (1, 1.1, 1.2): the trend of the
// per-record fits is +10 %/record of c within 3 points, b flat within 3.
TEST(CmdRwaFit, FrictionTrendAcrossRecords) {
  adcs::WheelParameters p = adcs::lorisWheelTable7();
  std::vector<std::string> args{"rwa-fit", "--each", "--json", "-o", ::testing::TempDir() + "trend.json"};
  for (int k = 0; k < 3; ++k) {
    adcs::WheelParameters q = p;
    q.coulomb_Nm *= 1.0 + 0.1 * k;
    args.push_back(writeStep("t" + std::to_string(k) + ".csv", q, 500, 10u + static_cast<unsigned>(k)));
  }
  runOgns(args);
  const auto j = nlohmann::json::parse(slurp(::testing::TempDir() + "trend.json"));
  const double rc = j["friction_trend"]["coulomb_relative_per_record"].get<double>();
  const double rb = j["friction_trend"]["viscous_relative_per_record"].get<double>();
  std::printf("trend: c %+.2f %%/record, b %+.2f %%/record\n", 100 * rc, 100 * rb);
  EXPECT_NEAR(rc, 0.10 / 1.1, 0.03);  // slope 0.1 c0 per record over the mean 1.1 c0
  EXPECT_NEAR(rb, 0.0, 0.03);
}

TEST(CmdRwaFit, BadRecordsNameFileLineAndField) {
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream(dir + "nohdr.csv") << "t,i,w\n0,1,2\n";
    std::ofstream(dir + "nan.csv") << "time_s,current_A,speed_radps\n0,0.5,0\n0.01,abc,1\n0.02,0.5,2\n";
    std::ofstream(dir + "jitter.csv") << "time_s,current_A,speed_radps\n0,0.5,0\n0.01,0.5,1\n0.05,0.5,2\n0.06,0.5,3\n";
  }
  try {
    runOgns({"rwa-fit", dir + "nohdr.csv"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kParse);
    EXPECT_EQ(e.context().field, "time_s");
    EXPECT_EQ(e.context().line, 1);
  }
  try {
    runOgns({"rwa-fit", dir + "nan.csv"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "current");
    EXPECT_EQ(e.context().line, 3);
    EXPECT_NE(std::string(e.what()).find("nan.csv"), std::string::npos);
  }
  try {
    runOgns({"rwa-fit", dir + "jitter.csv"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "time_s");
  }
  EXPECT_THROW(runOgns({"rwa-fit", dir + "absent.csv"}), Error);
}

}  // namespace
}  // namespace ogns::server
