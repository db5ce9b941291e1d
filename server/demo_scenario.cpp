#include "server/demo_scenario.h"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>

#include "api/ingest_pipeline.h"
#include "api/job_runner.h"
#include "api/planning_service.h"
#include "api/reprocess_service.h"
#include "core/error.h"
#include "server/simulate_files.h"
#include "storage/satellite_store.h"
#include "storage/target_store.h"
#include "storage/token_store.h"

namespace ogns::server {

namespace {

namespace fs = std::filesystem;

constexpr const char* kDemoSatellite = "OGNS-SIM 2U";
constexpr std::int64_t kDemoNorad = 99999;
constexpr double kDemoHours = 24.0;

// Eight cities on six continents (WGS-84, degrees; city-centre coordinates).
// The mask of 20 deg is an Earth-observation CubeSat's usual off-nadir limit
// (~60 deg off nadir at 500 km).
struct City {
  const char* name;
  double lat, lon;
};
constexpr City kCities[] = {
    {"Berlin", 52.5200, 13.4050},     {"Nairobi", -1.2864, 36.8172}, {"Sao Paulo", -23.5505, -46.6333},
    {"Tokyo", 35.6762, 139.6503},     {"Sydney", -33.8688, 151.2093}, {"Toronto", 43.6532, -79.3832},
    {"Cape Town", -33.9249, 18.4241}, {"Delhi", 28.6139, 77.2090}};
constexpr double kCityMaskDeg = 20.0;

class LogContext final : public api::JobContext {
 public:
  explicit LogContext(api::ServiceContext& s) : s_(s) {}
  void progress(double fraction, const std::string& message) override {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(2) && fraction < 1.0) return;
    last_ = now;
    spdlog::info("demo: reprocessing {:3.0f}% {}", 100.0 * fraction, message);
  }
  api::ServiceContext& service() override { return s_; }

 private:
  api::ServiceContext& s_;
  std::chrono::steady_clock::time_point last_{};
};

void writeToken(const fs::path& file, const std::string& secret) {
  {
    std::ofstream out(file, std::ios::trunc);
    out << secret << "\n";
    if (!out) throw Error(ErrorCode::kIo, "cannot write the demo token", {.file = file.string()});
  }
  ::chmod(file.c_str(), S_IRUSR | S_IWUSR);
}

}  // namespace

DemoSummary loadDemoScenario(api::ServiceContext& ctx, const fs::path& dir) {
  DemoSummary d;
  const auto t0 = std::chrono::steady_clock::now();
  const bool empty = ctx.db->with([](storage::Database& db) {
    return storage::SatelliteStore(db).list({0, 1}).items.empty();
  });
  if (!empty) {
    d.reason = "the database already holds satellites";
    return d;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorCode::kIo, "cannot create the demo directory: " + ec.message(), {.file = dir.string()});

  // 1. The simulated day.
  SimulateOptions so;
  so.out_dir = (dir / "sim").string();
  so.hours = kDemoHours;
  so.seed = 1;
  so.name = kDemoSatellite;
  so.quiet = true;
  spdlog::info("demo: simulating {} for {:.0f} h (ogns simulate --out {} --hours {:.0f})", kDemoSatellite, kDemoHours,
               so.out_dir, kDemoHours);
  const SimulationFiles sim = writeSimulation(so);
  d.start = sim.start.toIso8601(0);
  d.stop = sim.stop.toIso8601(0);
  // A window well inside the OD run's states (they start at its first fix).
  d.od_start = (sim.start + Duration::hours(1.0)).toIso8601(0);
  d.od_stop = (sim.stop - Duration::hours(1.0)).toIso8601(0);

  ctx.db->with([&](storage::Database& db) {
    // 2. Satellite, targets, token.
    storage::SatelliteRecord s;
    s.name = kDemoSatellite;
    s.norad_id = kDemoNorad;
    s.ttff_s = so.ttff_s;
    d.satellite_id = storage::SatelliteStore(db).create(s).id;
    storage::TargetStore targets(db);
    for (const City& c : kCities) {
      storage::TargetRecord t;
      t.name = c.name;
      t.lat_deg = c.lat;
      t.lon_deg = c.lon;
      t.min_elevation_deg = kCityMaskDeg;
      targets.create(t);
      ++d.targets;
    }
    // 3. The files, through the ingest pipeline.
    for (const fs::path& f : {sim.truth, sim.nav, sim.obs}) {
      api::IngestOptions io;
      io.satellite = kDemoSatellite;
      io.original_name = "demo-" + f.filename().string();
      io.received_by = "demo";
      const api::IngestResult r = api::ingestFile(db, f.string(), io);
      if (r.outcome == api::IngestOutcome::kFailed) {
        throw Error(ErrorCode::kInternal, "the demo could not ingest its own simulated file", {.file = f.string()});
      }
      spdlog::info("demo: ingested {} ({})", f.filename().string(), api::ingestOutcomeName(r.outcome));
    }
  });

  // 4. Reprocessing: smoothed RDEKF over the span + fitted TLE.
  api::ReprocessRequest rr;
  rr.start = sim.start;
  rr.stop = sim.stop;
  rr.satellite_ids = {d.satellite_id};
  rr.created_by = "demo";
  LogContext lc(ctx);
  const nlohmann::json res =
      ctx.db->with([&](storage::Database& db) { return api::runReprocess(db, rr, lc); });
  const nlohmann::json& item = res.at("satellites").at(0);
  if (!item.at("error").is_null() || item.at("run_id").is_null()) {
    throw Error(ErrorCode::kInternal, "the demo's OD run failed: " + item.dump());
  }
  d.od_run_id = item.at("run_id").get<std::int64_t>();
  if (item.at("metrics").contains("truth_pos_rmse_m")) d.od_rmse_m = item["metrics"]["truth_pos_rmse_m"].get<double>();
  if (!item.at("tle").is_object() || item["tle"].contains("skipped")) {
    throw Error(ErrorCode::kInternal, "the demo's TLE fit failed: " + item.dump());
  }

  // 5. A draft schedule for a day of flybys over the cities (SGP4 on the fitted TLE).
  ctx.db->with([&](storage::Database& db) {
    api::ScheduleRequest sr;
    sr.flybys.satellite_id = d.satellite_id;
    sr.flybys.targets = storage::TargetStore(db).list({0, 1000}).items;
    // The next day's plan from the freshest orbit: the 24 h after the
    // simulated span, SGP4 on the TLE fitted to the span (as the nightly
    // reprocessing leaves it for operations).
    // The TLE's epoch is the span's end; the planner looks back from the
    // horizon start by the look-ahead margin and wants an element set before it.
    sr.flybys.start = sim.stop + Duration::hours(1.0);
    sr.flybys.stop = sr.flybys.start + Duration::days(1);
    sr.flybys.source = "sgp4";
    sr.created_by = "demo";
    const storage::ScheduleRecord sched = api::createSchedule(db, sr);
    d.plan_start = sr.flybys.start.toIso8601(0);
    d.plan_stop = sr.flybys.stop.toIso8601(0);
    d.schedule_id = sched.id;
    const nlohmann::json detail = api::scheduleDetail(db, sched.id);
    for (const auto& w : detail.at("windows")) d.flybys += static_cast<int>(w.at("reasons").size());
    d.windows = static_cast<int>(detail.at("windows").size());
    d.duty_pct = 100.0 * detail.at("duty_cycle").get<double>();
    // 6. The operator token.
    const storage::CreatedToken tok = storage::TokenStore(db).create("demo", storage::Role::kOperator);
    d.token = tok.secret;
  });
  d.token_file = dir / "token";
  writeToken(d.token_file, d.token);
  d.loaded = true;
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

std::string demoInstructions(const DemoSummary& d, const std::string& base) {
  char head[768];
  std::snprintf(head, sizeof head,
                "demo loaded in %.1f s: satellite %lld (%s, NORAD %lld), %d target cities; simulated %s .. %s;\n"
                "  OD run %lld: smoothed RDEKF, %.2f m RMS against the simulated truth, and a TLE fitted to it;\n"
                "  draft schedule %lld for %s .. %s: %d flybys in %d receiver windows, duty cycle %.1f %%\n",
                d.seconds, static_cast<long long>(d.satellite_id), kDemoSatellite, static_cast<long long>(kDemoNorad),
                d.targets, d.start.c_str(), d.stop.c_str(), static_cast<long long>(d.od_run_id), d.od_rmse_m,
                static_cast<long long>(d.schedule_id), d.plan_start.c_str(), d.plan_stop.c_str(), d.flybys, d.windows,
                d.duty_pct);
  std::string s = head;
  s += "the demo's operator token is in " + d.token_file.string() + "; try (the README's API tour has more):\n";
  s += "  export OGNS=" + base + " TOKEN=$(cat " + d.token_file.string() + ")\n";
  s += "  curl -sf $OGNS/v1/health\n";
  s += "  curl -sf -H \"Authorization: Bearer $TOKEN\" $OGNS/v1/satellites\n";
  s += "  curl -sf -H \"Authorization: Bearer $TOKEN\" \"$OGNS/v1/flybys?satellite=" + std::to_string(d.satellite_id) +
       "&targets=Berlin,Nairobi,Tokyo&start=" + d.od_start + "&end=" + d.od_stop + "&source=od\"\n";
  s += "  curl -sf -H \"Authorization: Bearer $TOKEN\" $OGNS/v1/schedules/" + std::to_string(d.schedule_id);
  return s;
}

}  // namespace ogns::server
