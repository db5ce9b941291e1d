// `ogns reprocess`: the nightly batch OD reprocessing
// (api/reprocess_service.h), run by deploy/ogns-reprocess.timer as
// `ogns reprocess --since yesterday`.
//
// The work is recorded as a job of kind "reprocess" in the database, so the
// daemon's API shows it (GET /v1/jobs, GET /v1/reprocessing) like any job:
// the command queues the job and runs it itself; with --enqueue it only
// queues it for a running daemon's workers. If a daemon's worker claims the
// job first, the command waits for that worker and prints its result.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/job_runner.h"
#include "api/reprocess_service.h"
#include "api/system_time.h"
#include "api/service.h"
#include "core/error.h"
#include "server/command_registry.h"
#include "storage/database.h"
#include "storage/job_store.h"
#include "storage/satellite_store.h"

namespace ogns::server {
namespace {

struct ReprocessFlags {
  std::string db = "var/ogns.db";
  std::string since = "yesterday";
  std::string until;
  std::vector<std::string> satellites;
  std::string method = "rdekf";
  bool no_smooth = false;
  bool no_tle = false;
  bool enqueue = false;
  bool json = false;
};


void printResult(const storage::JobRecord& job, bool json) {
  if (json) {
    nlohmann::json j = {{"job_id", job.id}, {"status", storage::jobStatusName(job.status)},
                        {"message", job.message ? nlohmann::json(*job.message) : nlohmann::json(nullptr)}};
    j["result"] = job.result ? nlohmann::json::parse(*job.result) : nlohmann::json(nullptr);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("job %lld: %s%s%s\n", static_cast<long long>(job.id), storage::jobStatusName(job.status),
              job.message ? " - " : "", job.message ? job.message->c_str() : "");
  if (!job.result) return;
  const nlohmann::json r = nlohmann::json::parse(*job.result);
  std::printf("window %s .. %s, method %s\n", r["window"]["start"].get<std::string>().c_str(),
              r["window"]["end"].get<std::string>().c_str(), r["method"].get<std::string>().c_str());
  if (r["satellites"].empty()) std::printf("no satellite has observations in the window: nothing to do\n");
  for (const auto& s : r["satellites"]) {
    std::printf("  %-16s ", s["name"].get<std::string>().c_str());
    if (!s["error"].is_null()) {
      std::printf("FAILED %s\n", s["error"].get<std::string>().c_str());
      continue;
    }
    std::printf("run %lld %s", static_cast<long long>(s["run_id"].get<std::int64_t>()),
                s["status"].get<std::string>().c_str());
    if (s["metrics"].contains("truth_pos_rmse_m")) {
      std::printf(", %.2f m RMS vs truth", s["metrics"]["truth_pos_rmse_m"].get<double>());
    }
    if (s["tle"].is_object()) {
      if (s["tle"].contains("skipped")) {
        std::printf("; TLE not fitted: %s", s["tle"]["skipped"].get<std::string>().c_str());
      } else {
        std::printf("; TLE epoch %s fitted to %.1f m RMS (file %lld)", s["tle"]["epoch"].get<std::string>().c_str(),
                    s["tle"]["fit_rms_m"].get<double>(), static_cast<long long>(s["tle"]["file_id"].get<std::int64_t>()));
      }
    }
    std::printf("\n");
  }
}

void runReprocessCommand(const ReprocessFlags& f) {
  storage::OpenOptions oo;
  oo.create = false;
  storage::Database db0 = storage::Database::open(f.db, oo);

  api::ReprocessRequest req;
  const Instant now = api::systemNow();
  api::reprocessWindow(f.since, now, req.start, req.stop);
  if (!f.until.empty()) req.stop = Instant::parseIso8601(f.until);
  if (!(req.start < req.stop)) {
    throw Error(ErrorCode::kInvalidArgument, "--until must be after the window start", {.field = "until", .got = f.until});
  }
  req.method = f.method;
  req.configuration = nlohmann::json::object();
  if (f.method == "rdekf") req.configuration["smooth"] = !f.no_smooth;
  req.fit_tle = !f.no_tle;
  req.created_by = "cli";
  storage::SatelliteStore ss(db0);
  for (const std::string& s : f.satellites) {
    std::optional<storage::SatelliteRecord> rec;
    if (!s.empty() && s.find_first_not_of("0123456789") == std::string::npos) {
      rec = ss.findByNorad(std::stoll(s));
      if (!rec) rec = ss.get(std::stoll(s));
    }
    if (!rec) rec = ss.findByName(s);
    if (!rec) {
      throw Error(ErrorCode::kNotFound, "no satellite '" + s + "' (give its name, NORAD id or id; 'curl .../v1/satellites' lists them)",
                  {.field = "satellite", .got = s});
    }
    req.satellite_ids.push_back(rec->id);
  }

  api::ServiceContext svc{api::ServiceConfig{f.db}, std::make_unique<api::DatabaseHandle>(std::move(db0)),
                          std::chrono::system_clock::now(), {}, {}};
  const storage::JobRecord queued = svc.db->with([&](storage::Database& db) {
    return storage::JobStore(db).enqueue("reprocess", api::reprocessJobParams(req).dump(), "cli");
  });
  if (f.enqueue) {
    if (f.json) {
      std::cout << nlohmann::json{{"job_id", queued.id}, {"status", "queued"}}.dump(2) << "\n";
    } else {
      std::printf("queued job %lld (kind reprocess, %s .. %s); a running 'ogns serve' will run it\n",
                  static_cast<long long>(queued.id), req.start.toIso8601().c_str(), req.stop.toIso8601().c_str());
    }
    return;
  }
  auto claimed = svc.db->with([&](storage::Database& db) { return storage::JobStore(db).claim(queued.id); });
  if (claimed) {
    // Run here, as a daemon's worker would (progress into the job row, so
    // the API sees it), echoing the progress on the terminal.
    const bool tty = isatty(STDERR_FILENO) != 0;
    api::JobRegistry registry;
    registry.add("reprocess", &api::executeReprocessJob);
    api::runClaimedJob(svc, registry, *claimed, [tty](double fraction, const std::string& message) {
      if (!tty) return;
      std::fprintf(stderr, "\r\033[K[%3.0f%%] %s", 100.0 * fraction, message.substr(0, 100).c_str());
      std::fflush(stderr);
    });
    if (tty) std::fprintf(stderr, "\r\033[K");
  } else {
    std::fprintf(stderr, "job %lld was taken by a running daemon's worker; waiting for it\n",
                 static_cast<long long>(queued.id));
  }
  for (;;) {
    auto job = svc.db->with([&](storage::Database& db) { return storage::JobStore(db).get(queued.id); });
    if (job && job->status != storage::JobStatus::kQueued && job->status != storage::JobStatus::kRunning) {
      printResult(*job, f.json);
      const nlohmann::json r = job->result ? nlohmann::json::parse(*job->result) : nlohmann::json::object();
      if (job->status != storage::JobStatus::kSucceeded || r.value("failed", 0) > 0) throw CommandExit{1};
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

void setupReprocess(CLI::App& app) {
  auto f = std::make_shared<ReprocessFlags>();
  CLI::App* cmd = app.add_subcommand(
      "reprocess",
      "Nightly batch orbit reprocessing: for every satellite with observations in the window, one OD run\n"
      "(default: RDEKF with the RTS smoother) and a TLE fitted to its states, ingested as a new element set so\n"
      "SGP4 flyby predictions start from the freshest orbit. Recorded as a job of kind 'reprocess' that the\n"
      "API shows (GET /v1/jobs, GET /v1/reprocessing). Exit status 1 if any satellite failed.\n"
      "Examples: ogns reprocess --since yesterday              (what deploy/ogns-reprocess.timer runs)\n"
      "          ogns reprocess --since 2007-03-21T00:00:00Z --until 2007-03-22T00:00:00Z --satellite GRACE-A");
  cmd->add_option("--db", f->db, "SQLite database file (must exist) or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();
  cmd->add_option("--since", f->since, "Window start: yesterday (the previous UTC day) | today | ISO 8601 UTC")
      ->capture_default_str();
  cmd->add_option("--until", f->until, "Window end (ISO 8601 UTC); default: end of that day / now");
  cmd->add_option("--satellite", f->satellites, "Only these satellites (name, NORAD id or id); repeatable");
  cmd->add_option("--method", f->method, "OD method")->check(CLI::IsMember({"rdekf", "sps"}))->capture_default_str();
  cmd->add_flag("--no-smooth", f->no_smooth, "RDEKF without the RTS smoother (the real-time filter's product)");
  cmd->add_flag("--no-tle", f->no_tle, "Do not fit and store a TLE");
  cmd->add_flag("--enqueue", f->enqueue, "Only queue the job for a running 'ogns serve' and exit");
  cmd->add_flag("--json", f->json, "JSON output (the job and its result)");
  cmd->callback([f] { runReprocessCommand(*f); });
}

const CommandRegistrar kRegistrar{"reprocess", 62, &setupReprocess};

}  // namespace
}  // namespace ogns::server
