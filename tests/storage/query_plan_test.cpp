// Every read query the algorithms need uses its index (EXPLAIN QUERY PLAN on
// the exact text the stores run, storage/queries.h), on a database holding
// enough rows that a full scan would be a real alternative for the planner.

#include <gtest/gtest.h>

#include "tests/support/test_database.h"
#include "storage/database.h"
#include "storage/queries.h"

namespace ogns::storage {
namespace {

std::string plan(Database& db, const char* sql) {
  Statement q = db.prepare(std::string("EXPLAIN QUERY PLAN ") + sql);
  std::string out;
  while (q.step()) out += q.text(3) + "\n";
  return out;
}

TEST(QueryPlan, EveryAlgorithmQueryUsesItsIndex) {
  OGNS_SKIP_ON_POSTGRES("EXPLAIN QUERY PLAN is SQLite syntax; PostgreSQL plans are not checked yet");
  Database db = ogns::test::openTestDatabase();
  // Some rows in each table so the plans are the ones of a live database
  // (the planner has no ANALYZE statistics either way).
  db.execConstant(R"sql(
INSERT INTO satellites(name) VALUES ('GRACE-A');
INSERT INTO targets(name, lat_deg, lon_deg) VALUES ('Halifax', 44.6, -63.6);
INSERT INTO input_files(sha256, original_name, size_bytes, status, received_by, archive_encoding, archive_size,
                        archive_sha256) VALUES (zeroblob(32), 'f', 0, 'ingested', 't', 'gzip', 0, zeroblob(32));
INSERT INTO obs_type_sets(file_id, stride) VALUES (1, 5);
WITH RECURSIVE n(i) AS (SELECT 0 UNION ALL SELECT i + 1 FROM n WHERE i < 2000)
INSERT INTO obs_epochs(satellite_id, file_id, type_set_id, t_gps, flag, satellites, data)
SELECT 1, 1, 1, 858556800 + 10 * i, 0, 0, x'01' FROM n;
WITH RECURSIVE n(i) AS (SELECT 0 UNION ALL SELECT i + 1 FROM n WHERE i < 2000)
INSERT INTO od_runs(method, config_json, software_version, status, created_by) SELECT 'sps', '{}', 'v', 'running', 't' FROM n;
)sql");
  for (const queries::IndexedQuery& q : queries::indexedQueries()) {
    const std::string p = plan(db, q.sql);
    EXPECT_NE(p.find(q.index), std::string::npos) << q.name << ": expected " << q.index << ", plan:\n" << p;
    // No full scans and no temporary sort (the index gives the order).
    EXPECT_EQ(p.find("SCAN obs_epochs"), std::string::npos) << q.name << "\n" << p;
    EXPECT_EQ(p.find("SCAN gps_ephemerides"), std::string::npos) << q.name << "\n" << p;
    if (q.ordered_by_index) {
      EXPECT_EQ(p.find("USE TEMP B-TREE FOR ORDER BY"), std::string::npos) << q.name << "\n" << p;
    }
  }
}

}  // namespace
}  // namespace ogns::storage
