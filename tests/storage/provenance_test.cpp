// Provenance: a run records exactly the files it used (only ingested files,
// frozen once it finished); a schedule traces back through its run chain to
// every input file; schedule status only moves forward, commands are fixed
// after approval, and uploading supersedes the previous upload.

#include <gtest/gtest.h>

#include "tests/support/test_database.h"
#include "core/error.h"
#include "storage/file_store.h"
#include "storage/flyby_store.h"
#include "storage/maintenance.h"
#include "storage/od_run_store.h"
#include "storage/provenance.h"
#include "storage/satellite_store.h"
#include "storage/schedule_store.h"
#include "storage/target_store.h"

namespace ogns::storage {
namespace {

std::int64_t fileRow(Database& db, const std::string& tag) {
  FileStore files(db);
  NewInputFile f;
  f.sha256 = sha256Of(tag);
  f.original_name = tag;
  f.format = "rinex_nav";
  f.received_by = "test";
  const std::int64_t id = files.beginIngested(f);
  IngestCompletion c;
  c.archive_encoding = "gzip";
  c.archive_sha256 = sha256Of("");
  files.completeIngested(id, c);
  return id;
}

struct World {
  Database db = ogns::test::openTestDatabase();
  std::int64_t sat = 0, target = 0;
  std::int64_t obs = 0, nav = 0, tle = 0, unused = 0;
  World() {
    SatelliteRecord s;
    s.name = "GRACE-A";
    sat = SatelliteStore(db).create(s).id;
    TargetRecord t;
    t.name = "Halifax";
    t.lat_deg = 44.6;
    t.lon_deg = -63.6;
    target = TargetStore(db).create(t).id;
    obs = fileRow(db, "graa0800.07o.gz");
    nav = fileRow(db, "brdc0800.07n.gz");
    tle = fileRow(db, "grace.tle");
    unused = fileRow(db, "cod14193.sp3.gz");
  }
};

NewOdRun run(std::int64_t sat, const std::string& method, std::vector<RunInput> inputs,
             std::optional<std::int64_t> parent = std::nullopt) {
  NewOdRun r;
  r.satellite_id = sat;
  r.method = method;
  r.config_json = R"({"elevation_mask_deg":10,"raim":true})";
  r.software_version = "ogns 0.1.0 (abc123)";
  r.created_by = "test";
  r.parent_run_id = parent;
  r.inputs = std::move(inputs);
  return r;
}

TEST(OdRunStore, ARunRecordsExactlyTheFilesItUsed) {
  World w;
  OdRunStore runs(w.db);
  const OdRunRecord r = runs.create(run(w.sat, "sps", {{w.obs, "observations"}}));
  EXPECT_EQ(r.status, RunStatus::kRunning);
  EXPECT_EQ(r.config_json, R"({"elevation_mask_deg":10,"raim":true})");
  // The run discovers the ephemeris files covering its window while it reads them.
  runs.addInputs(r.id, std::set<std::int64_t>{w.nav}, "broadcast");
  runs.addInputs(r.id, std::set<std::int64_t>{w.nav}, "broadcast");  // listed once
  std::vector<OdState> states(3);
  for (int i = 0; i < 3; ++i) {
    states[i].t = Instant::fromGpsSeconds(858556800.0 + 10.0 * i);
    states[i].r_itrf_m = {6.8e6 + i, 0, 0};
    states[i].satellites_used = 8;
  }
  states[1].v_itrf_mps = Eigen::Vector3d(0, 7600, 0);
  runs.addStates(r.id, states);
  runs.setMetric(r.id, "rms_3d_m", 4.6);
  runs.setMetric(r.id, "rms_3d_m", 4.5);  // replaced, not duplicated
  runs.finish(r.id, RunStatus::kSucceeded);

  const auto inputs = runs.inputs(r.id);
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(inputs[0].file_id, w.obs);
  EXPECT_EQ(inputs[0].role, "observations");
  EXPECT_EQ(inputs[1].file_id, w.nav);
  EXPECT_EQ(runs.runsUsingFile(w.nav).size(), 1u);
  EXPECT_TRUE(runs.runsUsingFile(w.unused).empty());
  const auto got = runs.get(r.id);
  EXPECT_EQ(got->status, RunStatus::kSucceeded);
  EXPECT_TRUE(got->finished_at);
  EXPECT_EQ(got->metrics, (std::vector<std::pair<std::string, double>>{{"rms_3d_m", 4.5}}));
  const auto st = runs.states(r.id, Instant::fromGpsSeconds(858556805.0), Instant::fromGpsSeconds(858556900.0));
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].r_itrf_m.x(), 6.8e6 + 1);
  EXPECT_EQ(st[0].v_itrf_mps->y(), 7600);
  EXPECT_FALSE(st[1].v_itrf_mps);
  EXPECT_EQ(*st[1].satellites_used, 8);

  // Finished: the input set is frozen, whatever the path (store or raw SQL).
  try {
    runs.addInputs(r.id, std::set<std::int64_t>{w.unused}, "precise");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConflict);
  }
  EXPECT_THROW(w.db.execConstant("DELETE FROM od_run_inputs"), Error);
  EXPECT_THROW(runs.finish(r.id, RunStatus::kFailed), Error);
  EXPECT_EQ(runs.inputs(r.id).size(), 2u);
}

TEST(OdRunStore, OnlyIngestedFilesCanBeInputs) {
  World w;
  const std::int64_t failed = FileStore(w.db).recordFailure(
      [] {
        NewInputFile f;
        f.sha256 = sha256Of("bad");
        f.original_name = "bad.07o";
        return f;
      }(),
      Error(ErrorCode::kParse, "bad"));
  OdRunStore runs(w.db);
  try {
    runs.create(run(w.sat, "sps", {{failed, "observations"}}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
  }
  EXPECT_THROW(runs.create(run(w.sat, "sps", {{9999, "observations"}})), Error);
  EXPECT_TRUE(runs.list({0, 10}).items.empty());  // the failed create left nothing
}

TEST(Provenance, AScheduleTracesToItsRunsAndInputs) {
  World w;
  OdRunStore runs(w.db);
  // RDEKF on observations + broadcast -> flyby prediction from that orbit -> schedule.
  const auto od = runs.create(run(w.sat, "rdekf", {{w.obs, "observations"}, {w.nav, "broadcast"}}));
  runs.finish(od.id, RunStatus::kSucceeded);
  const auto fly = runs.create(run(w.sat, "flyby", {}, od.id));
  Pass p;
  p.rise = Instant::fromGpsSeconds(858560000.0);
  p.culmination = p.rise + Duration::seconds(240);
  p.set = p.rise + Duration::seconds(480);
  p.max_elevation_rad = 0.9;
  const auto flyby_ids = FlybyStore(w.db).insert(fly.id, {p}, {w.target});
  runs.finish(fly.id, RunStatus::kSucceeded);

  DutyCycleSchedule s;
  s.start = Instant::fromGpsSeconds(858556800.0);
  s.stop = s.start + Duration::days(1);
  s.parameters.ephemeris_epoch = s.start;
  s.parameters.ephemeris_source = "rdekf:run " + std::to_string(od.id);
  ReceiverWindow win;
  win.gps_on = p.rise - Duration::seconds(300);
  win.fine_start = p.rise - Duration::seconds(120);
  win.fine_end = p.set + Duration::seconds(120);
  win.gps_off = win.fine_end;
  win.reasons.push_back({0, "Halifax", p.rise, p.set, 0.9, 60.0});
  s.windows = {win};
  s.commands = {{win.gps_on, ReceiverCommand::kGpsOn, 0}, {win.fine_start, ReceiverCommand::kOdsFine, 0},
                {win.fine_end, ReceiverCommand::kOdsCoarse, 0}, {win.gps_off, ReceiverCommand::kGpsOff, 0}};
  s.on_seconds = win.onSeconds();
  ScheduleStore schedules(w.db);
  const auto draft = schedules.createDraft(w.sat, fly.id, s, {flyby_ids}, "ops");

  const ScheduleTrace t = traceSchedule(w.db, draft.id);
  ASSERT_EQ(t.runs.size(), 2u);
  EXPECT_EQ(t.runs[0].run.id, fly.id);
  EXPECT_EQ(t.runs[0].depth, 0);
  EXPECT_TRUE(t.runs[0].inputs.empty());
  EXPECT_EQ(t.runs[1].run.id, od.id);
  EXPECT_EQ(t.runs[1].run.method, "rdekf");
  ASSERT_EQ(t.all_inputs.size(), 2u);
  EXPECT_EQ(t.all_inputs[0].original_name, "graa0800.07o.gz");
  EXPECT_EQ(t.all_inputs[0].sha256, sha256Of("graa0800.07o.gz"));
  EXPECT_EQ(t.all_inputs[1].role, "broadcast");
  EXPECT_THROW(traceSchedule(w.db, 999), Error);

  const auto windows = schedules.windows(draft.id);
  ASSERT_EQ(windows.size(), 1u);
  EXPECT_EQ(windows[0].flyby_ids, flyby_ids);
  EXPECT_EQ(windows[0].window.reasons[0].margin_s, 60.0);
  const auto cmds = schedules.commands(draft.id);
  ASSERT_EQ(cmds.size(), 4u);
  EXPECT_EQ(cmds[1].command, ReceiverCommand::kOdsFine);
  EXPECT_EQ(cmds[3].t, win.gps_off);

  const auto found = FlybyStore(w.db).ofTarget(w.target, p.rise + Duration::seconds(400), p.rise + Duration::seconds(900));
  ASSERT_EQ(found.size(), 1u);  // overlaps the window although it rose before it
  EXPECT_EQ(found[0].run_id, fly.id);
  EXPECT_TRUE(FlybyStore(w.db).ofTarget(w.target, p.set + Duration::seconds(1), p.set + Duration::seconds(60)).empty());
  EXPECT_TRUE(FlybyStore(w.db).ofTarget(w.target, p.rise - Duration::seconds(60), p.rise - Duration::seconds(1)).empty());
  EXPECT_TRUE(checkDatabase(w.db).ok());
}

TEST(ScheduleStore, LifeCycleOnlyMovesForwardAndApprovedCommandsAreFixed) {
  World w;
  OdRunStore runs(w.db);
  const auto fly = runs.create(run(w.sat, "flyby", {{w.tle, "elements"}}));
  DutyCycleSchedule s;
  s.start = Instant::fromGpsSeconds(858556800.0);
  s.stop = s.start + Duration::days(1);
  s.commands = {{s.start + Duration::hours(1), ReceiverCommand::kGpsOn, 0}};
  ScheduleStore schedules(w.db);
  const auto a = schedules.createDraft(w.sat, fly.id, s, {}, "planner");
  EXPECT_EQ(a.status, ScheduleStatus::kDraft);
  EXPECT_THROW(schedules.markUploaded(a.id, "ops"), Error);  // not approved yet
  const auto approved = schedules.approve(a.id, "alice");
  EXPECT_EQ(approved.status, ScheduleStatus::kApproved);
  EXPECT_EQ(*approved.approved_by, "alice");
  EXPECT_THROW(schedules.approve(a.id, "bob"), Error);
  // Approved commands cannot change, even by SQL; nor can the status go back.
  EXPECT_THROW(w.db.execConstant("UPDATE schedule_commands SET t_gps = t_gps + 60"), Error);
  EXPECT_THROW(w.db.execConstant("DELETE FROM schedule_commands"), Error);
  EXPECT_THROW(w.db.execConstant("UPDATE schedules SET status = 'draft'"), Error);
  const auto up = schedules.markUploaded(a.id, "ops");
  EXPECT_EQ(up.status, ScheduleStatus::kUploaded);
  EXPECT_EQ(*up.uploaded_by, "ops");

  // A new schedule for an overlapping horizon supersedes the uploaded one when it is uploaded.
  s.start = s.start + Duration::hours(12);
  s.stop = s.start + Duration::days(1);
  const auto b = schedules.createDraft(w.sat, fly.id, s, {}, "planner");
  schedules.approve(b.id, "alice");
  schedules.markUploaded(b.id, "ops");
  const auto old = schedules.get(a.id);
  EXPECT_EQ(old->status, ScheduleStatus::kSuperseded);
  EXPECT_EQ(*old->superseded_by, b.id);
  EXPECT_TRUE(old->superseded_at);
  EXPECT_EQ(schedules.get(b.id)->status, ScheduleStatus::kUploaded);
  EXPECT_EQ(schedules.list({0, 10}, w.sat).items.size(), 2u);
}

TEST(OdRunStore, ParentMustBeAnEarlierRun) {
  World w;
  OdRunStore runs(w.db);
  EXPECT_THROW(runs.create(run(w.sat, "flyby", {}, 42)), Error);
  const auto a = runs.create(run(w.sat, "sps", {}));
  const auto b = runs.create(run(w.sat, "flyby", {}, a.id));
  EXPECT_EQ(*b.parent_run_id, a.id);
  EXPECT_EQ(traceRun(w.db, b.id).size(), 2u);
}

}  // namespace
}  // namespace ogns::storage
