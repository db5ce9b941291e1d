// Attitude runs (migration 9): saved whole, read back exactly (q scalar
// first, bias, sigma, error), listed with their accuracy; a save that fails
// half-way leaves the database as it was.
#include <gtest/gtest.h>

#include "tests/support/test_database.h"
#include "core/error.h"
#include "storage/attitude_run_store.h"
#include "storage/database.h"
#include "storage/satellite_store.h"

namespace ogns::storage {
namespace {

std::int64_t count(Database& db, const char* table) {
  Statement q = db.prepare(std::string("SELECT count(*) FROM ") + table);
  q.step();
  return q.int64(0);
}

std::vector<attitude::AttitudeState> states(int n) {
  std::vector<attitude::AttitudeState> v;
  for (int i = 0; i < n; ++i) {
    attitude::AttitudeState s;
    s.t = Instant::fromUtc(2025, 3, 20, 12, 0, 0.0) + Duration::seconds(i);
    s.q_BN = attitude::canonical(attitude::quaternionFromRotationVector(Eigen::Vector3d(0.1 * i, 0.2, -0.3)));
    s.valid = i != 2;
    if (i % 2) {
      s.b_gyro_B = Eigen::Vector3d(1e-5, -2e-5, 3e-5 * i);
      s.sigma_theta_B = Eigen::Vector3d(0.01, 0.02, 0.03);
    }
    v.push_back(s);
  }
  return v;
}

TEST(AttitudeRunStore, SavesWholeAndReadsBack) {
  Database db = ogns::test::openTestDatabase();
  SatelliteRecord sat;
  sat.name = "ISTSAT-1";
  sat.norad_id = 99001;
  const auto s = SatelliteStore(db).create(sat);
  AttitudeRunStore store(db);
  NewAttitudeRun r;
  r.satellite_id = s.id;
  r.method = "mekf+smoother";
  r.config_json = R"({"method":"mekf","smooth":true})";
  r.software_version = "test";
  r.orbit_source = "elements";
  r.window_start_gps = 1e9;
  r.window_end_gps = 1e9 + 5;
  r.samples = 6;
  r.valid_samples = 5;
  r.rmse_deg = 1.25;
  r.max_error_deg = 3.5;
  r.compared_samples = 5;
  r.created_by = "test";
  const auto in = states(6);
  std::vector<std::optional<double>> err(6, 1.0);
  err[2].reset();
  const std::int64_t id = store.save(r, in, err);
  const auto got = store.get(id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->method, "mekf+smoother");
  EXPECT_DOUBLE_EQ(*got->rmse_deg, 1.25);
  EXPECT_EQ(*got->compared_samples, 5);
  EXPECT_EQ(store.stateCount(id), 6);
  const auto out = store.states(id);
  ASSERT_EQ(out.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR((out[i].state.t - in[i].t).toSeconds(), 0.0, 1e-6);
    EXPECT_LT(attitude::errorAngle(in[i].q_BN, out[i].state.q_BN), 1e-12);
    EXPECT_EQ(out[i].state.valid, in[i].valid);
    EXPECT_EQ(out[i].state.b_gyro_B.has_value(), in[i].b_gyro_B.has_value());
    if (in[i].b_gyro_B) {
      EXPECT_DOUBLE_EQ((*out[i].state.b_gyro_B)[2], (*in[i].b_gyro_B)[2]);
    }
    EXPECT_EQ(out[i].error_deg.has_value(), i != 2);
  }
  EXPECT_EQ(store.states(id, in[1].t, in[3].t).size(), 3u);
  const auto page = store.list({0, 10}, s.id);
  ASSERT_EQ(page.items.size(), 1u);
  EXPECT_FALSE(store.list({0, 10}, s.id + 1).items.size());
}

TEST(AttitudeRunStore, AFailedSaveLeavesTheDatabaseAsItWas) {
  Database db = ogns::test::openTestDatabase();
  SatelliteRecord sat;
  sat.name = "ISTSAT-1";
  const auto s = SatelliteStore(db).create(sat);
  AttitudeRunStore store(db);
  NewAttitudeRun r;
  r.satellite_id = s.id;
  r.method = "quest";
  r.config_json = "{}";
  r.software_version = "test";
  r.orbit_source = "elements";
  r.created_by = "test";
  r.inputs = {{12345, "telemetry"}};  // no such ingested file: the trigger aborts after the run row went in
  EXPECT_THROW(store.save(r, states(4)), Error);
  EXPECT_EQ(count(db, "attitude_runs"), 0);
  EXPECT_EQ(count(db, "attitude_states"), 0);
  r.inputs.clear();
  r.method = "kalman";  // not a method: CHECK constraint
  EXPECT_THROW(store.save(r, states(4)), Error);
  EXPECT_EQ(count(db, "attitude_runs"), 0);
  auto back = states(3);
  std::swap(back[0], back[2]);
  r.method = "quest";
  EXPECT_THROW(store.save(r, back), Error);
  EXPECT_EQ(count(db, "attitude_runs"), 0);
  EXPECT_EQ(db.schemaVersion(), Database::latestSchemaVersion());
}

}  // namespace
}  // namespace ogns::storage
