// `ogns rdekf` / `ogns rdekf-sweep`: option parsing helpers, the schedule
// file, error messages, and short end-to-end runs of the binary.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "server/cmd_rdekf_inputs.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

struct CmdRun {
  int status = -1;
  std::string out;
};

CmdRun runOgns(const std::string& args) {
  const char* bin_dir = std::getenv("OGNS_BINARY_DIR");
  const std::string bin = std::string(bin_dir ? bin_dir : "build") + "/server/ogns";
  CmdRun r;
  if (!std::filesystem::exists(bin)) return r;
  const std::string cmd = bin + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  r.status = pclose(p);
  return r;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ogns_rdekf_" + std::to_string(getpid()) + "_" + name)).string();
}

TEST(CmdRdekfOptions, ForceModelNames) {
  EXPECT_EQ(rdekf::parseForceModel("tb").gravity, orbit::GravityModelKind::kTwoBody);
  EXPECT_EQ(rdekf::parseForceModel("TBJ2").gravity, orbit::GravityModelKind::kJ2);
  const orbit::ForceModelConfig z = rdekf::parseForceModel("j2j6");
  EXPECT_EQ(z.gravity, orbit::GravityModelKind::kZonal);
  EXPECT_EQ(z.degree, 6);
  const orbit::ForceModelConfig h = rdekf::parseForceModel("8x8+drag+sunmoon");
  EXPECT_EQ(h.gravity, orbit::GravityModelKind::kSphericalHarmonics);
  EXPECT_EQ(h.degree, 8);
  EXPECT_TRUE(h.drag);
  EXPECT_TRUE(h.sun && h.moon);
  const orbit::ForceModelConfig b = rdekf::parseForceModel("best");
  EXPECT_EQ(b.degree, 20);
  EXPECT_EQ(b.field, orbit::GravityField::kJgm3);
  for (const char* bad : {"tbj3", "21x21", "8x9", "8x8+tides", "x8", ""}) {
    EXPECT_THROW(rdekf::parseForceModel(bad), Error) << bad;
  }
}

TEST(CmdRdekfOptions, ConfigFromFlags) {
  rdekf::FilterFlags f;
  f.model = "tbj2";
  f.observable = "if";
  f.q = 1e-6;
  f.empirical_sigma = 1e-5;
  f.antenna_up = 0.45;
  orbit::ObservationContent content;  // C1 only, no phases: the flags decide
  content.c1 = true;
  const orbit::RdekfMeasurementSetup setup = rdekf::measurementSetup(f, content);
  EXPECT_EQ(setup.observable, orbit::PseudorangeObservable::kIonoFreeP1P2);
  const orbit::RdekfConfig c = rdekf::buildConfig(f, setup);
  EXPECT_DOUBLE_EQ(c.noise.accel_psd_m2ps3, 1e-6);
  EXPECT_TRUE(c.empirical.enabled);
  EXPECT_DOUBLE_EQ(c.antenna_up_m, 0.45);
  EXPECT_DOUBLE_EQ(c.sigma_pseudorange_m, orbit::defaultPseudorangeSigma(orbit::PseudorangeObservable::kIonoFreeP1P2));
  f.estimate_drag = true;  // without +drag in the model
  EXPECT_THROW(rdekf::buildConfig(f, setup), Error);
}

TEST(CmdRdekfOptions, ScheduleFile) {
  const std::string path = tempPath("windows.csv");
  {
    std::ofstream f(path);
    f << "gps_on,gps_off\n# a comment\n2007-03-21T01:00:00Z,2007-03-21T01:20:00Z,target A\n"
         "2007-03-21T03:00:00Z,2007-03-21T03:10:00Z\n";
  }
  const auto w = rdekf::readScheduleCsv(path);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR((w[0].off - w[0].on).toSeconds(), 1200.0, 1e-9);
  {
    std::ofstream f(path);
    f << "gps_on,gps_off\n2007-03-21T01:00:00Z,2007-03-21T25:20:00Z\n";
  }
  try {
    rdekf::readScheduleCsv(path);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kParse);
    EXPECT_EQ(e.context().line, 2);
    EXPECT_EQ(e.context().field, "gps_off");
  }
  std::filesystem::remove(path);
}

TEST(CmdRdekfIntegration, HelpTeachesWithAnExample) {
  const CmdRun r = runOgns("rdekf --help");
  if (r.status < 0) GTEST_SKIP() << "ogns binary not built";
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("Example"), std::string::npos);
  EXPECT_NE(r.out.find("--meas-interval"), std::string::npos);
  EXPECT_NE(r.out.find("--smooth"), std::string::npos);
  EXPECT_NE(r.out.find("graphic"), std::string::npos);  // the single-frequency observable (issue 19 item 3)
  const CmdRun s = runOgns("rdekf-sweep --help");
  EXPECT_EQ(s.status, 0);
  EXPECT_NE(s.out.find("Tables 13-14"), std::string::npos);
}

TEST(CmdRdekfIntegration, ErrorsSayHowToFixThem) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  const std::string obs = test::sharedData("grace-a-2007-080/graa0800.07o.gz");
  const std::string nav = test::sharedData("grace-a-2007-080/brdc0800.07n.gz");
  CmdRun r = runOgns("rdekf -q --obs " + obs);
  if (r.status < 0) GTEST_SKIP() << "ogns binary not built";
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--nav"), std::string::npos) << r.out;
  r = runOgns("rdekf -q --obs " + obs + " --nav " + nav + " --model tbj3");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("tb, tbj2"), std::string::npos) << r.out;
  r = runOgns("rdekf -q --obs " + obs + " --nav " + nav + " --ic truth");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--truth FILE"), std::string::npos) << r.out;
  r = runOgns("rdekf -q --obs " + obs + " --nav " + nav + " --ic sgp4");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--tle"), std::string::npos) << r.out;
}

TEST(CmdRdekfIntegration, OneHourRunWritesStatesAndJson) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  const std::string d = test::sharedData("grace-a-2007-080/");
  const std::string out = tempPath("states.csv");
  const CmdRun r = runOgns("rdekf -q --json --obs " + d + "graa0800.07o.gz --nav " + d + "brdc0800.07n.gz --truth " + d +
                           "GRAA_07_080.sp3.gz --ic truth --span 1 --meas-interval 30 --smooth --out " + out);
  if (r.status < 0) GTEST_SKIP() << "ogns binary not built";
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["states"], 3601);
  EXPECT_EQ(j["epochs_scheduled"], 120);
  EXPECT_LT(j["filter_error"]["pos_rmse_m"].get<double>(), 10.0);
  EXPECT_LT(j["smoother_error"]["pos_rmse_m"].get<double>(), j["filter_error"]["pos_rmse_m"].get<double>());
  EXPECT_TRUE(j["convergence"]["converged"].get<bool>());
  std::ifstream f(out);
  std::string header;
  while (std::getline(f, header) && header.rfind("#", 0) == 0) {
  }
  // The columns `ogns sps` writes come first, with the same names.
  EXPECT_EQ(header.rfind("gps_week,gps_tow_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,clock_bias_m,clock_drift_mps,"
                         "sats_tracked,sats_used,sats_excluded,residual_rms_m",
                         0),
            0u);
  EXPECT_NE(header.find("sigma_x_m"), std::string::npos);
  EXPECT_NE(header.find("pos_error_m"), std::string::npos);
  int lines = 0;
  std::string line;
  while (std::getline(f, line)) ++lines;
  EXPECT_EQ(lines, 3601);
  std::filesystem::remove(out);
}

TEST(CmdRdekfIntegration, SweepWritesCsvAndThesisColumns) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  const std::string d = test::sharedData("grace-a-2007-080/");
  const std::string csv = tempPath("sweep.csv"), md = tempPath("sweep.md");
  const CmdRun r = runOgns("rdekf-sweep -q --obs " + d + "graa0800.07o.gz --nav " + d + "brdc0800.07n.gz --truth " + d +
                           "GRAA_07_080.sp3.gz --span 1 --models tb,tbj2 --intervals 10,810 --csv " + csv +
                           " --markdown " + md);
  if (r.status < 0) GTEST_SKIP() << "ogns binary not built";
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream fc(csv);
  std::string line;
  int rows = 0;
  std::getline(fc, line);
  EXPECT_EQ(line.rfind("model,model_name,meas_interval_s,duty_cycle_pct", 0), 0u);
  while (std::getline(fc, line)) ++rows;
  EXPECT_EQ(rows, 4);
  std::ifstream fm(md);
  const std::string text((std::istreambuf_iterator<char>(fm)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| 810 | 22.2 | - | 116.45 |"), std::string::npos) << text;  // thesis Table 13 row
  EXPECT_NE(text.find("| 10 | 100.0 | 0.481 | 0.286 |"), std::string::npos) << text;  // thesis Table 14 row
  std::filesystem::remove(csv);
  std::filesystem::remove(md);
}

}  // namespace
}  // namespace ogns::server
