// Ground stations and the imaging part of schedules (migration 10, issue 16).

#include "tests/support/test_database.h"
#include "storage/ground_station_store.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace ogns::storage {
namespace {

TEST(GroundStationStore, CrudConstraintsAndMigration10) {
  Database db = ogns::test::openTestDatabase();
  EXPECT_GE(db.schemaVersion(), 10);
  GroundStationStore s(db);
  GroundStationRecord r;
  r.name = "Svalbard";
  r.lat_deg = 78.23;
  r.lon_deg = 15.39;
  r.height_m = 500;
  const GroundStationRecord a = s.create(r);
  EXPECT_GT(a.id, 0);
  EXPECT_DOUBLE_EQ(a.min_elevation_deg, 5.0);
  EXPECT_FALSE(a.created_at.empty());
  try {
    s.create(r);
    ADD_FAILURE() << "duplicate name accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConflict);
  }
  GroundStationRecord bad = r;
  bad.name = "Bad";
  bad.min_elevation_deg = 95;
  EXPECT_THROW(s.create(bad), Error);
  GroundStationRecord u = a;
  u.min_elevation_deg = 10;
  EXPECT_DOUBLE_EQ(s.update(u).min_elevation_deg, 10.0);
  EXPECT_EQ(s.findByName("Svalbard")->id, a.id);
  EXPECT_FALSE(s.get(a.id + 100).has_value());
  EXPECT_EQ(s.list({0, 10}).items.size(), 1u);
  s.remove(a.id);
  EXPECT_THROW(s.remove(a.id), Error);
}

}  // namespace
}  // namespace ogns::storage
