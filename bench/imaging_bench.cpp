// Imaging plans (issue 16): 1 satellite (GRACE-FO 1, TLE of 2020-12-01) x
// 100 targets (the Fibonacci lattice of flyby_bench.cpp, 30 deg mask) x 7
// days, with imaging and contacts (target <= 0.2 s):
//   BM_ImagingWeek       SGP4 ephemeris, exact flyby search, imaging plan
//                        (off-nadir 45 deg, 60 s images, seed-000 wheel on a
//                        6U-class inertia), contacts of 3 ground stations,
//                        the upload deadline before the first slew
//   BM_ImagingWeekAem    the same plus the attitude profile sampled every
//                        30 s (what the AEM export writes)
//   BM_FlythroughDay     (separate from the 0.2 s budget) the first day's plan
//                        flown through the reaction-wheel dynamics
//                        (plan_flythrough.h defaults, wheels sized to the
//                        platform): only the fly-through is timed
// Counters: flybys, imageable, contacts (flights, steps, worst_pct).
// Run: build/bench/imaging_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/flyby/exact_predictor.h"
#include "core/flyby/sgp4_ephemeris.h"
#include "core/imaging/imaging_planner.h"
#include "core/imaging/plan_flythrough.h"
#include "core/imaging/uplink.h"

namespace {

using namespace ogns;

constexpr double kDeg = std::numbers::pi / 180.0;

sgp4::MeanElements graceFo() {
  // 1 43476U 18047A   20335.81807184  .00000770  00000-0  30295-4 0  9991
  // 2 43476  88.9826 115.2737 0017012 357.1452   2.9695 15.24120600140558
  sgp4::MeanElements e;
  e.catalog_number = 43476;
  e.setTleEpoch(20, 335, 0.81807184);
  e.mean_motion_rev_per_day = 15.24120600;
  e.eccentricity = 0.0017012;
  e.inclination_deg = 88.9826;
  e.raan_deg = 115.2737;
  e.arg_perigee_deg = 357.1452;
  e.mean_anomaly_deg = 2.9695;
  e.bstar_per_earth_radius = 0.30295e-4;
  return e;
}

std::vector<Target> hundredTargets() {
  std::vector<Target> t;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < 100; ++i) {
    const double z = std::sin(75.0 * kDeg) * (1.0 - 2.0 * (i + 0.5) / 100.0);
    const double lat = std::asin(z), lon = std::remainder(golden * i, 2.0 * std::numbers::pi);
    t.push_back({"site" + std::to_string(i), {lat, lon, 0.0}, 30.0 * kDeg, std::nullopt});
  }
  return t;
}

std::vector<Target> stations() {
  return {{"Svalbard", Geodetic::fromDegrees(78.23, 15.39, 500.0), 5.0 * kDeg, std::nullopt},
          {"Halifax", Geodetic::fromDegrees(44.65, -63.57, 30.0), 10.0 * kDeg, std::nullopt},
          {"Hartebeesthoek", Geodetic::fromDegrees(-25.89, 27.69, 1415.0), 5.0 * kDeg, std::nullopt}};
}

imaging::ImagingConfig config() {
  imaging::ImagingConfig c;
  c.agility.inertia_kgm2 = Eigen::Vector3d(0.08, 0.10, 0.05).asDiagonal();
  c.agility.wheel_momentum_nms = 0.019;
  c.agility.wheel_torque_nm = 1.157e-3;
  c.max_off_nadir_rad = 45 * kDeg;
  c.image_duration_s = 60.0;
  return c;
}

const Instant kStart = Instant::fromUtc(2020, 12, 2);

void run(benchmark::State& st, bool sample) {
  const std::vector<Target> targets = hundredTargets(), gs = stations();
  const std::vector<std::string> names = {"Svalbard", "Halifax", "Hartebeesthoek"};
  const imaging::ImagingConfig c = config();
  const Instant stop = kStart + Duration::days(7);
  std::size_t flybys = 0, imageable = 0, contacts = 0, samples = 0;
  for (auto _ : st) {
    const Sgp4Ephemeris eph(graceFo(), kStart - Duration::days(1), stop);
    const std::vector<Pass> passes = findPassesExact(eph, targets, kStart, stop);
    const imaging::PointingGeometry geo(eph, EarthOrientation{}, c.pointing);
    const imaging::ImagingPlan plan = imaging::planImaging(geo, passes, targets, kStart, stop, c);
    const std::vector<Pass> cw = findPassesExact(eph, gs, kStart - Duration::days(1), stop);
    Instant first = stop;
    for (const auto& s : plan.timeline) {
      if (s.kind == imaging::SegmentKind::kSlew) {
        first = s.start;
        break;
      }
    }
    const imaging::UplinkChoice u = imaging::chooseUplinkContact(cw, names, first, 600.0, 60.0);
    benchmark::DoNotOptimize(u.ok);
    if (sample) samples = imaging::sampleAttitude(geo, plan, targets, 30.0).size();
    flybys = plan.flybys.size();
    imageable = plan.imageable;
    contacts = cw.size();
  }
  st.counters["flybys"] = static_cast<double>(flybys);
  st.counters["imageable"] = static_cast<double>(imageable);
  st.counters["contacts"] = static_cast<double>(contacts);
  if (sample) st.counters["samples"] = static_cast<double>(samples);
}

void BM_ImagingWeek(benchmark::State& st) { run(st, false); }
void BM_ImagingWeekAem(benchmark::State& st) { run(st, true); }
void BM_FlythroughDay(benchmark::State& st) {
  const std::vector<Target> targets = hundredTargets();
  const imaging::ImagingConfig c = config();
  const Instant stop = kStart + Duration::days(1);
  const Sgp4Ephemeris eph(graceFo(), kStart - Duration::days(1), stop);
  const std::vector<Pass> passes = findPassesExact(eph, targets, kStart, stop);
  const imaging::PointingGeometry geo(eph, EarthOrientation{}, c.pointing);
  const imaging::ImagingPlan plan = imaging::planImaging(geo, passes, targets, kStart, stop, c);
  imaging::FlythroughConfig fc;
  fc.wheel = imaging::flightWheelFor(c.agility);
  imaging::FlythroughResult r;
  for (auto _ : st) {
    r = imaging::flyImagingPlan(geo, plan, targets, fc);
    benchmark::DoNotOptimize(r.worst_within_fraction);
  }
  st.counters["flights"] = static_cast<double>(r.flights.size());
  st.counters["steps"] = static_cast<double>(r.steps);
  st.counters["worst_pct"] = 100.0 * r.worst_within_fraction;
}

BENCHMARK(BM_ImagingWeek)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlythroughDay)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImagingWeekAem)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
