// GNSS data stores: observation epochs (window read in time order, decoded,
// duplicates dropped), broadcast ephemerides (merge rule of the core store,
// validity windows), precise orbits/clocks and truth states.

#include <gtest/gtest.h>

#include "tests/support/test_database.h"
#include "core/error.h"
#include "storage/element_set_store.h"
#include "storage/ephemeris_store.h"
#include "storage/file_store.h"
#include "storage/observation_store.h"
#include "storage/precise_store.h"
#include "storage/satellite_store.h"

namespace ogns::storage {
namespace {

// An ingested (completed) file row for data rows to reference.
std::int64_t fileRow(Database& db, const std::string& tag) {
  FileStore files(db);
  NewInputFile f;
  f.sha256 = sha256Of(tag);
  f.original_name = tag;
  f.received_by = "test";
  const std::int64_t id = files.beginIngested(f);
  IngestCompletion c;
  c.archive_encoding = "gzip";
  c.archive_sha256 = sha256Of("");
  files.completeIngested(id, c);
  return id;
}

std::int64_t satellite(Database& db, const std::string& name = "GRACE-A") {
  SatelliteRecord s;
  s.name = name;
  return SatelliteStore(db).create(s).id;
}

std::vector<ObsTypeList> gpsTypes() {
  ObsTypeList t;
  t.system = GnssSystem::kGps;
  t.codes = {{'C', '1', 'C'}, {'L', '1', 'W'}, {'C', '2', 'W'}};
  t.file_codes = {"C1", "L1", "P2"};
  t.scale = {1, 1, 1};
  return {t};
}

ObservationEpoch epochAt(double gps_s, int nsat) {
  ObservationEpoch ep;
  ep.reset(3);
  ep.t = Instant::fromGpsSeconds(gps_s);
  ep.rcv_clock_offset_s = gps_s * 1e-12;
  for (int i = 0; i < nsat; ++i) {
    const auto k = ep.addSatellite({GnssSystem::kGps, i + 1});
    ep.at(k, 0) = {2.0e7 + gps_s + i, 0, 5};
    if (i % 2 == 0) ep.at(k, 2) = {2.1e7 + i, 1, 0};
  }
  return ep;
}

TEST(ObservationStore, WindowReadsBackDecodedInTimeOrderAndDropsDuplicates) {
  Database db = ogns::test::openTestDatabase();
  const std::int64_t sat = satellite(db), other = satellite(db, "GRACE-B");
  const std::int64_t f1 = fileRow(db, "a.07o"), f2 = fileRow(db, "b.07o");
  ObservationStore obs(db);
  const std::int64_t set1 = obs.addTypeSet(f1, gpsTypes(), 3);
  // Inserted out of order; read back sorted.
  for (double t : {100.0, 30.0, 10.0, 20.0}) EXPECT_TRUE(obs.insertEpoch(sat, f1, set1, epochAt(t, 4)));
  EXPECT_TRUE(obs.insertEpoch(other, f1, set1, epochAt(20.0, 2)));  // another satellite at the same time is fine
  // The same (satellite, time) from another file is a duplicate: the first stays.
  const std::int64_t set2 = obs.addTypeSet(f2, gpsTypes(), 3);
  EXPECT_FALSE(obs.insertEpoch(sat, f2, set2, epochAt(20.0, 1)));
  EXPECT_TRUE(obs.insertEpoch(sat, f2, set2, epochAt(40.0, 3)));

  const ObservationWindow w = obs.readWindow(sat, Instant::fromGpsSeconds(10.0), Instant::fromGpsSeconds(100.0));
  ASSERT_EQ(w.epochs.size(), 4u);  // 10, 20, 30, 40 (t1 = 100 excluded: [t0, t1))
  EXPECT_EQ(w.epochs[0].t.gpsSeconds(), 10.0);
  EXPECT_EQ(w.epochs[3].t.gpsSeconds(), 40.0);
  EXPECT_EQ(w.epochs[1].size(), 4u);  // the first file's epoch at 20
  EXPECT_EQ(w.epochs[1].at(2, 0).value, 2.0e7 + 20.0 + 2);
  EXPECT_EQ(w.epochs[1].at(2, 0).ssi, 5);
  EXPECT_EQ(w.epochs[1].at(0, 2).lli, 1);
  EXPECT_FALSE(w.epochs[1].at(1, 2).present());
  EXPECT_EQ(*w.epochs[2].rcv_clock_offset_s, 30.0 * 1e-12);
  EXPECT_EQ(w.file_ids, (std::set<std::int64_t>{f1, f2}));
  ASSERT_EQ(w.type_sets.size(), 2u);
  const ObsTypeSet& ts = w.type_sets[w.type_set_index[0]];
  ASSERT_TRUE(ts.typesFor(GnssSystem::kGps));
  EXPECT_EQ(ts.typesFor(GnssSystem::kGps)->find(Signal::kL1Ca, 'C'), 0);
  EXPECT_EQ(ts.typesFor(GnssSystem::kGps)->file_codes[2], "P2");
  EXPECT_EQ(obs.countEpochs(sat), 5);

  ObservationEpoch event;
  event.reset(3);
  event.flag = kEpochExternalEvent;
  EXPECT_THROW(obs.insertEpoch(sat, f1, set1, event), Error);
}

GpsEphemeris record(int prn, double toe_gps, int iode, double fit_h = 4.0) {
  GpsEphemeris e;
  e.sat = {GnssSystem::kGps, prn};
  e.toe = Instant::fromGpsSeconds(toe_gps);
  e.toc = e.toe;
  e.iode = iode;
  e.iodc = iode;
  e.sqrt_a = 5153.6;
  e.e = 0.01;
  e.i0_rad = 0.95;
  e.fit_interval_h = fit_h;
  e.has_transmission_time = iode % 2 == 0;
  e.transmission_time = e.toe - Duration::hours(1.5);
  e.toe_sow = std::fmod(toe_gps, 604800.0);
  return e;
}

TEST(EphemerisStore, MergeRuleValidityAndTheCoreStoreFromAWindow) {
  Database db = ogns::test::openTestDatabase();
  const std::int64_t f1 = fileRow(db, "brdc0800.07n"), f2 = fileRow(db, "brdc0810.07n");
  const double t0 = 858556800.0;  // 2007-03-21 00:00 GPS
  {
    EphemerisStore st(db);
    for (int h = 0; h < 24; h += 2) EXPECT_TRUE(st.insert(f1, record(5, t0 + h * 3600.0, h)));
    EXPECT_TRUE(st.insert(f1, record(7, t0 + 12 * 3600.0, 41, 26.0)));  // no transmission time (odd IODE here)  // a 26 h fit interval
    st.finishFile();
    EXPECT_EQ(st.counts().inserted, 13);
  }
  {
    EphemerisStore st(db);
    EXPECT_FALSE(st.insert(f2, record(5, t0 + 22 * 3600.0, 22)));  // the next day's file repeats it
    GpsEphemeris changed = record(5, t0 + 20 * 3600.0, 20);
    changed.af0_s = 1e-5;
    EXPECT_FALSE(st.insert(f2, changed));  // same identity, other values: conflicting duplicate
    EXPECT_TRUE(st.insert(f2, record(5, t0 + 24 * 3600.0, 24)));
    st.finishFile();
    EXPECT_EQ(st.counts().duplicates, 2);
    EXPECT_EQ(st.counts().conflicting_duplicates, 1);
  }
  EphemerisStore st(db);
  EXPECT_EQ(st.count(), 14);
  // At 03:00: G05's records of toe 02:00 and 04:00 cover it (+/- 2 h); G07's 26 h record (12:00 +/- 13 h) too.
  const auto at3 = st.validAt(Instant::fromGpsSeconds(t0 + 3 * 3600.0));
  ASSERT_EQ(at3.size(), 3u);
  EXPECT_EQ(at3[0].eph.sat.prn, 5);
  EXPECT_EQ(at3[0].eph.toe.gpsSeconds(), t0 + 2 * 3600.0);
  EXPECT_EQ(at3[1].eph.toe.gpsSeconds(), t0 + 4 * 3600.0);
  EXPECT_EQ(at3[2].eph.sat.prn, 7);
  // Exactly at a validity boundary (toe 00:00 + 2 h = 02:00): covered.
  EXPECT_EQ(st.validAt(Instant::fromGpsSeconds(t0 - 2 * 3600.0)).size(), 1u);
  EXPECT_TRUE(st.validAt(Instant::fromGpsSeconds(t0 - 2 * 3600.0 - 1)).empty());
  // Fields come back as stored.
  const GpsEphemeris& e = at3[1].eph;
  EXPECT_EQ(e.sqrt_a, 5153.6);
  EXPECT_EQ(e.iode, 4);
  EXPECT_TRUE(e.has_transmission_time);
  EXPECT_EQ(e.transmission_time, e.toe - Duration::hours(1.5));
  EXPECT_FALSE(at3[2].eph.has_transmission_time);
  EXPECT_EQ(at3[2].eph.fit_interval_h, 26.0);

  BroadcastWindow w = st.loadWindow(Instant::fromGpsSeconds(t0 + 23 * 3600.0), Instant::fromGpsSeconds(t0 + 25 * 3600.0));
  EXPECT_EQ(w.file_ids, (std::set<std::int64_t>{f1, f2}));
  EXPECT_EQ(w.store.records({GnssSystem::kGps, 5}).size(), 2u);  // toe 22:00 and 24:00
  EXPECT_NE(w.store.select({GnssSystem::kGps, 5}, Instant::fromGpsSeconds(t0 + 24.5 * 3600.0)), nullptr);
  EXPECT_FALSE(w.klobuchar);
}

TEST(PreciseStore, OrbitsClocksAndTruthWithFileProvenance) {
  Database db = ogns::test::openTestDatabase();
  const std::int64_t f1 = fileRow(db, "cod14193.sp3"), f2 = fileRow(db, "cod14193.clk"), ft = fileRow(db, "truth");
  PreciseStore p(db);
  const double t0 = 858556800.0;
  for (int k = 0; k < 12; ++k) {
    TimedStateItrf s;
    s.t = Instant::fromGpsSeconds(t0 + 900.0 * k);
    s.s.r_m = {2.0e7 + k, 1.0e7, 5.0e6};
    s.has_velocity = false;
    EXPECT_TRUE(p.insertOrbit(f1, {GnssSystem::kGps, 3}, s));
    ClockSample c{s.t, 1e-4 + k * 1e-9, 0.0, false};
    EXPECT_TRUE(p.insertClock(f1, ClockSource::kSp3, {GnssSystem::kGps, 3}, c));
    EXPECT_TRUE(p.insertClock(f2, ClockSource::kClockFile, {GnssSystem::kGps, 3}, c));
  }
  TimedStateItrf dup;
  dup.t = Instant::fromGpsSeconds(t0);
  EXPECT_FALSE(p.insertOrbit(f2, {GnssSystem::kGps, 3}, dup));
  p.setFileInfo(f1, {900.0, "IGS05", "COD"});
  const PreciseWindow w = p.loadWindow(Instant::fromGpsSeconds(t0), Instant::fromGpsSeconds(t0 + 900.0 * 11));
  EXPECT_EQ(w.orbit.sampleCount(), 12u);
  EXPECT_EQ(w.orbit.nominalInterval({GnssSystem::kGps, 3}), 900.0);
  EXPECT_EQ(w.orbit.samples({GnssSystem::kGps, 3})[4].s.r_m.x(), 2.0e7 + 4);
  EXPECT_FALSE(w.orbit.samples({GnssSystem::kGps, 3})[4].has_velocity);
  ASSERT_TRUE(w.clock_file);
  EXPECT_EQ(w.clock_file->sampleCount(), 12u);
  EXPECT_EQ(w.sp3_clock.sampleCount(), 12u);
  EXPECT_EQ(w.file_ids, (std::set<std::int64_t>{f1, f2}));
  EXPECT_EQ(w.ephemeris().kind(), "precise");

  const std::int64_t sat = satellite(db);
  TruthStore truth(db);
  TimedStateItrf s;
  s.t = Instant::fromGpsSeconds(t0 + 10);
  s.s.r_m = {6.8e6, 0, 0};
  s.s.v_mps = {0, 7.6e3, 0};
  EXPECT_TRUE(truth.insert(sat, ft, s));
  EXPECT_FALSE(truth.insert(sat, ft, s));
  const auto tw = truth.loadWindow(sat, Instant::fromGpsSeconds(t0), Instant::fromGpsSeconds(t0 + 20));
  ASSERT_EQ(tw.states.size(), 1u);
  EXPECT_EQ(tw.states[0].s.v_mps.y(), 7.6e3);
  EXPECT_TRUE(tw.states[0].has_velocity);
  EXPECT_EQ(tw.file_ids, (std::set<std::int64_t>{ft}));
}

}  // namespace
}  // namespace ogns::storage

namespace ogns::storage {
namespace {

sgp4::MeanElements elements(std::int64_t norad, int day) {
  sgp4::MeanElements e;
  e.catalog_number = norad;
  e.object_name = "GRACE A";
  e.international_designator = "02012A";
  e.setTleEpoch(7, day, 0.25);
  e.mean_motion_rev_per_day = 15.3 + day * 1e-4;
  e.eccentricity = 0.0012;
  e.inclination_deg = 89.0;
  e.bstar_per_earth_radius = 1.2e-5;
  e.element_set_number = day;
  return e;
}

TEST(ElementSetStore, HistoryLatestBeforeAndDuplicates) {
  Database db = ogns::test::openTestDatabase();
  const std::int64_t f = fileRow(db, "grace.tle");
  ElementSetStore st(db);
  const std::string l1 = "1 27391U 02012A   07080.25000000  .00000000  00000-0  12000-4 0    80";
  for (int day : {78, 80, 79, 81}) EXPECT_TRUE(st.insert(f, elements(27391, day), "tle", &l1, &l1));
  EXPECT_TRUE(st.insert(f, elements(27392, 80), "omm_kvn"));
  EXPECT_FALSE(st.insert(f, elements(27391, 80), "omm_xml"));  // same object and epoch from another syntax
  EXPECT_EQ(st.count(), 5);

  const Instant t = elements(27391, 80).epoch() + Duration::hours(30);  // day 81.5
  const auto latest = st.latestBefore(27391, t);
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->elements.element_set_number, 81);
  EXPECT_EQ(latest->elements.epoch(), elements(27391, 81).epoch());
  EXPECT_EQ(latest->elements.epoch_jd_frac, 0.25);
  EXPECT_EQ(latest->elements.mean_motion_rev_per_day, elements(27391, 81).mean_motion_rev_per_day);
  EXPECT_EQ(latest->elements.object_name, "GRACE A");
  EXPECT_EQ(latest->syntax, "tle");
  EXPECT_EQ(*latest->line1, l1);
  // Exactly at an epoch: that set; before the first: none.
  EXPECT_EQ(st.latestBefore(27391, elements(27391, 79).epoch())->elements.element_set_number, 79);
  EXPECT_FALSE(st.latestBefore(27391, elements(27391, 78).epoch() - Duration::seconds(1)));
  EXPECT_FALSE(st.latestBefore(99999, t));
  const auto h = st.history(27391, elements(27391, 79).epoch(), elements(27391, 80).epoch());
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].elements.element_set_number, 79);

  SatelliteRecord s;
  s.name = "GRACE-A";
  s.norad_id = 27391;
  const std::int64_t sat = SatelliteStore(db).create(s).id;
  EXPECT_EQ(st.latestForSatellite(sat, t)->elements.element_set_number, 81);
  SatelliteRecord no_norad;
  no_norad.name = "CUBESAT-X";
  const std::int64_t x = SatelliteStore(db).create(no_norad).id;
  EXPECT_THROW(st.latestForSatellite(x, t), Error);
}

}  // namespace
}  // namespace ogns::storage
