// Service stores: tokens (hashed, constant-time verify, revocation), satellites
// and targets (constraints -> typed errors, keyset paging), jobs (claim,
// cancel, crash recovery), audit log.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/support/test_database.h"
#include "core/error.h"
#include "storage/audit_log.h"
#include "storage/job_claim.h"
#include "storage/job_store.h"
#include "storage/satellite_store.h"
#include "storage/target_store.h"
#include "storage/token_store.h"

namespace ogns::storage {
namespace {

TEST(TokenStore, SecretsAreHashedVerifiedAndRevocable) {
  Database db = ogns::test::openTestDatabase();
  TokenStore tokens(db);
  const CreatedToken t = tokens.create("ops-console", Role::kOperator);
  EXPECT_EQ(t.secret.rfind("ogns_", 0), 0u);
  EXPECT_EQ(t.secret.size(), 5u + 43u);
  // The secret is not in the database in any form but its hash.
  Statement q = db.prepare("SELECT count(*) FROM api_tokens WHERE prefix = ? OR name = ?");
  q.bind(1, t.secret).bind(2, t.secret);
  q.step();
  EXPECT_EQ(q.int64(0), 0);
  auto v = tokens.verify(t.secret);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->role, Role::kOperator);
  EXPECT_FALSE(tokens.verify(t.secret + "x"));
  EXPECT_FALSE(tokens.verify("ogns_short"));
  tokens.revoke(t.record.id);
  EXPECT_FALSE(tokens.verify(t.secret));
  EXPECT_THROW(tokens.revoke(t.record.id), Error);
  EXPECT_NE(tokens.create("b", Role::kViewer).secret, tokens.create("c", Role::kViewer).secret);
}

TEST(SatelliteStore, ConstraintsBecomeTypedErrorsAndPagingIsKeyset) {
  Database db = ogns::test::openTestDatabase();
  SatelliteStore sats(db);
  SatelliteRecord s;
  s.name = "GRACE-A";
  s.norad_id = 27391;
  const auto a = sats.create(s);
  EXPECT_GT(a.id, 0);
  try {
    sats.create(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConflict);
  }
  s.name = "X";
  s.norad_id = 1'000'000'000;  // beyond 9 digits
  EXPECT_THROW(sats.create(s), Error);
  for (int i = 0; i < 5; ++i) {
    SatelliteRecord r;
    r.name = "sat" + std::to_string(i);
    r.norad_id = 900000000 + i;  // 9-digit ids
    sats.create(r);
  }
  auto p1 = sats.list({0, 4});
  ASSERT_EQ(p1.items.size(), 4u);
  ASSERT_TRUE(p1.next_after_id);
  auto p2 = sats.list({*p1.next_after_id, 4});
  EXPECT_EQ(p2.items.size(), 2u);
  EXPECT_FALSE(p2.next_after_id);
  auto found = sats.findByNorad(900000003);
  ASSERT_TRUE(found);
  found->ttff_s = 30;
  EXPECT_EQ(sats.update(*found).ttff_s, 30);
}

TEST(TargetStore, CrudAndRangeChecks) {
  Database db = ogns::test::openTestDatabase();
  TargetStore targets(db);
  TargetRecord t;
  t.name = "Halifax";
  t.lat_deg = 44.6488;
  t.lon_deg = -63.5752;
  const auto h = targets.create(t);
  t.name = "Bad";
  t.lat_deg = 91;
  EXPECT_THROW(targets.create(t), Error);
  auto got = targets.get(h.id);
  ASSERT_TRUE(got);
  got->min_elevation_deg = 30;
  EXPECT_EQ(targets.update(*got).min_elevation_deg, 30);
  targets.remove(h.id);
  EXPECT_FALSE(targets.get(h.id));
  EXPECT_THROW(targets.remove(h.id), Error);
}

TEST(JobStore, ClaimCancelAndRecoveryAfterACrash) {
  const std::string url = ogns::test::freshTestDatabaseUrl();
  Database db = Database::open(url);
  JobStore jobs(db);
  // A crash: the job's process claims it and dies. On SQLite this
  // connection stands for the crashed process (recovery runs at the next
  // start); on PostgreSQL a running job is leased by the live connection of
  // its process, so the crashed process is a second connection that closes.
  auto claimAndCrash = [&] {
    if (!ogns::test::testOnPostgres()) return jobs.claimNext().has_value();
    Database crashed = Database::open(url);
    return JobStore(crashed).claimNext().has_value();
  };
  auto recover = [&] {
    RecoveryReport r = jobs.recoverAfterRestart(3);
    for (int i = 0; i < 250 && ogns::test::testOnPostgres() && r.requeued + r.failed == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the server ends the closed session
      r = jobs.recoverAfterRestart(3);
    }
    return r;
  };
  const auto j1 = jobs.enqueue("od_run", R"({"method":"sps"})", "test");
  const auto j2 = jobs.enqueue("od_run", "{}", "test");
  auto c = jobs.claimNext();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->id, j1.id);
  EXPECT_EQ(c->status, JobStatus::kRunning);
  EXPECT_EQ(c->attempts, 1);
  jobs.setProgress(c->id, 0.5, "halfway");
  EXPECT_DOUBLE_EQ(jobs.get(c->id)->progress, 0.5);
  // Cancel: the queued job at once, the running one by request.
  EXPECT_EQ(jobs.requestCancel(j2.id).status, JobStatus::kCancelled);
  EXPECT_EQ(jobs.requestCancel(j1.id).status, JobStatus::kRunning);
  EXPECT_TRUE(jobs.cancelRequested(j1.id));
  jobs.finish(j1.id, JobStatus::kCancelled, "stopped", std::nullopt);
  EXPECT_THROW(jobs.requestCancel(j1.id), Error);
  // A crash leaves a job running: recovery re-queues it.
  const auto j3 = jobs.enqueue("reprocess", "{}", "test");
  ASSERT_TRUE(claimAndCrash());
  auto rep = recover();
  EXPECT_EQ(rep.requeued, 1);
  EXPECT_EQ(jobs.get(j3.id)->status, JobStatus::kQueued);
  // After max_attempts it fails with a reason.
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(claimAndCrash());
    recover();
  }
  auto final = jobs.get(j3.id);
  EXPECT_EQ(final->status, JobStatus::kFailed);
  EXPECT_NE(final->message->find("interrupted"), std::string::npos);
  EXPECT_EQ(jobs.list({0, 10}, JobStatus::kFailed).items.size(), 1u);
}

TEST(JobStore, AWorkerClaimsOnlyTheKindsItRuns) {
  Database db = ogns::test::openTestDatabase();
  JobStore jobs(db);
  const auto fetch = jobs.enqueue("source_fetch", "{}", "test");
  const auto od = jobs.enqueue("od_run", "{}", "test");
  const auto rep = jobs.enqueue("reprocess", "{}", "test");
  EXPECT_FALSE(claimNextOfKinds(db, {"adcs_sim"}));
  EXPECT_FALSE(claimNextOfKinds(db, {"od"}));  // whole kinds only, never a prefix
  const auto a = claimNextOfKinds(db, {"reprocess", "od_run"});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->id, od.id);  // the oldest of its kinds, not the older source_fetch
  EXPECT_EQ(a->status, JobStatus::kRunning);
  EXPECT_EQ(claimNextOfKinds(db, {"reprocess", "od_run"})->id, rep.id);
  EXPECT_FALSE(claimNextOfKinds(db, {"reprocess", "od_run"}));
  EXPECT_EQ(jobs.get(fetch.id)->status, JobStatus::kQueued);
}

TEST(Database, NestedTransactionsUseSavepoints) {
  Database db = ogns::test::openTestDatabase();
  db.execConstant("CREATE TABLE t(x INTEGER)");
  db.transaction([&] {
    db.prepare("INSERT INTO t VALUES (1)").run();
    EXPECT_THROW(db.transaction([&] {
      db.prepare("INSERT INTO t VALUES (2)").run();
      throw Error(ErrorCode::kInternal, "inner fails");
    }),
                 Error);
  });
  Statement q = db.prepare("SELECT count(*), sum(x) FROM t");
  q.step();
  EXPECT_EQ(q.int64(0), 1);
  EXPECT_EQ(q.int64(1), 1);
}

TEST(AuditLog, AppendsAndLists) {
  Database db = ogns::test::openTestDatabase();
  AuditLog log(db);
  log.append({0, "", std::nullopt, "cli", "token create", "token:1", 0, R"({"role":"admin"})"});
  auto p = log.list({0, 10});
  ASSERT_EQ(p.items.size(), 1u);
  EXPECT_EQ(p.items[0].actor, "cli");
  EXPECT_FALSE(p.items[0].at.empty());
}

}  // namespace
}  // namespace ogns::storage
