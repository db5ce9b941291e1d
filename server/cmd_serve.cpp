// `ogns serve`: the daemon. Opens (creating and migrating) the SQLite
// database, recovers jobs a crash left running, starts the job workers and
// the HTTP listener, and runs until SIGINT or SIGTERM.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "api/job_runner.h"
#include "api/service.h"
#include "core/error.h"
#include "ogns_version.h"
#include "server/command_registry.h"
#include "server/database_path.h"
#include "server/demo_scenario.h"
#include "server/http_server.h"
#include "server/inbox_watcher.h"
#include "server/source_runner.h"
#include "server/job_workers.h"
#include "server/server_config.h"
#include "server/static_files.h"
#include "storage/database.h"
#include "storage/job_store.h"

namespace ogns::server {

void registerBuiltinJobs(api::JobRegistry& registry);  // server/builtin_jobs.cpp

namespace {

struct ServeFlags {
  std::string config_file;
  std::string listen, db, log_level, tls_cert, tls_key;
  bool allow_plain_http_tokens = false;
  unsigned short port = 0;
  int threads = 0, workers = 0, read_connections = 0;
  bool demo = false;
};

// The dashboard's directory (server_config.h, web_dir): the configured one,
// else next to the binary (build tree), else the install's share/ogns/web.
std::string resolveWebDir(const std::string& configured) {
  if (configured == "off") return {};
  if (!configured.empty()) return configured;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path bin = exe.parent_path();
  return StaticFiles::find({bin / "web", bin.parent_path() / "share" / "ogns" / "web"}).string();
}

void runServe(const ServeFlags& f, const CLI::App& cmd) {
  ServerConfig c;
  const char* env_config = std::getenv("OGNS_CONFIG");
  if (!f.config_file.empty()) {
    applyConfigFile(c, f.config_file);
  } else if (env_config) {
    applyConfigFile(c, env_config);
  }
  applyEnvironment(c);
  if (cmd.count("--listen")) c.http.address = f.listen;
  if (cmd.count("--port")) c.http.port = f.port;
  if (cmd.count("--db")) c.db_path = f.db;
  if (cmd.count("--threads")) c.http.threads = f.threads;
  if (cmd.count("--workers")) c.job_workers = f.workers;
  if (cmd.count("--read-connections")) c.read_connections = f.read_connections;
  if (cmd.count("--log-level")) c.log_level = f.log_level;
  if (cmd.count("--tls-cert")) c.http.tls_cert_file = f.tls_cert;
  if (cmd.count("--tls-key")) c.http.tls_key_file = f.tls_key;
  if (f.allow_plain_http_tokens) c.http.allow_plain_http_tokens = true;

  spdlog::set_level(spdlog::level::from_str(c.log_level));
  ensureDatabaseDir(c.db_path);
  storage::Database database = storage::Database::open(c.db_path);
  const int schema = database.schemaVersion();
  const auto recovered = storage::JobStore(database).recoverAfterRestart();
  if (recovered.requeued || recovered.failed) {
    spdlog::warn("jobs interrupted by the last stop: {} re-queued, {} failed after too many attempts",
                 recovered.requeued, recovered.failed);
  }
  api::Service service(api::ServiceConfig{c.db_path, c.read_connections}, std::move(database), std::chrono::system_clock::now());
  api::JobRegistry registry;
  registerBuiltinJobs(registry);
  DemoSummary demo;
  if (f.demo) {
    // The demo scenario (server/demo_scenario.h) beside the database.
    const std::filesystem::path dir =
        databaseSideDir(c.db_path) / "demo";
    demo = loadDemoScenario(service.context(), dir);
    if (!demo.loaded) {
      spdlog::info("demo not loaded: {}; the demo operator token (if this database holds the demo) is in {}",
                   demo.reason, (dir / "token").string());
    }
  }
  // Automatic ingest (issue 20). Refused here, before anything listens:
  // an inbox missing or unreadable, a credential file or variable absent.
  const std::string spool = !c.spool_dir.empty() ? c.spool_dir
                            : ((c.db_path == ":memory:" ? std::filesystem::path("var") : databaseSideDir(c.db_path)) / "spool").string();
  SourceRunner sources(c.sources, spool);  // outlives the workers that run its jobs
  sources.registerJob(registry);
  service.context().sources = c.sources;
  InboxWatcher inbox(*service.context().db, c.inboxes, &service.context().metrics);
  JobWorkers workers(service.context(), registry, c.job_workers);
  SourceScheduler scheduler(service.context(), sources);
  c.http.upload_dir = c.upload_dir;  // uploads (POST /v1/files) are spooled there
  c.http.upload_limit = c.upload_limit_bytes;
  c.http.web_dir = resolveWebDir(c.web_dir);
  if (c.http.web_dir.empty() && c.web_dir != "off") {
    spdlog::warn("dashboard not served: no web/ directory next to the binary or in ../share/ogns/web "
                 "(build the 'ogns_web' target, or set web_dir / OGNS_WEB_DIR)");
  }
  HttpServer server(c.http, service);
  const unsigned short port = server.bind();
  const std::string scheme = server.tls() ? "https" : "http";
  if (!server.tls() && !isLoopbackAddress(c.http.address)) {
    if (c.http.allow_plain_http_tokens) {
      spdlog::warn("plain HTTP on {} with --allow-plain-http-tokens: bearer tokens cross the network unencrypted",
                   c.http.address);
    } else {
      spdlog::warn("plain HTTP on {}: requests with a bearer token that arrive over the network are refused "
                   "(403 insecure_transport); give --tls-cert and --tls-key to serve HTTPS", c.http.address);
    }
  }
  spdlog::info("ogns {} ({}) serving on {}://{}:{}; database {} (schema {}, {} read connection(s)); {} job worker(s)",
               OGNS_VERSION, OGNS_GIT_COMMIT, scheme, c.http.address, port, c.db_path, schema,
               service.context().db->readConnections(), c.job_workers);
  spdlog::info("configuration: {}", toJson(c).dump());
  if (!c.http.web_dir.empty()) {
    spdlog::info("dashboard at {}://{}:{}/ (files from {})", scheme, c.http.address, port, c.http.web_dir);
  }
  if (demo.loaded) {
    std::printf("%s\n", demoInstructions(demo, scheme + "://" + c.http.address + ":" + std::to_string(port)).c_str());
    if (!c.http.web_dir.empty()) {
      std::printf("the dashboard: open %s://%s:%u/ and sign in with that token\n", scheme.c_str(), c.http.address.c_str(),
                  static_cast<unsigned>(port));
    }
    std::fflush(stdout);
  }
  workers.start();
  inbox.start();
  scheduler.start();
  if (!c.sources.empty() && c.job_workers == 0) {
    spdlog::warn("{} source(s) configured but job_workers is 0: their runs are queued and never executed", c.sources.size());
  }
  server.run(true);
  scheduler.stop();
  inbox.stop();
  spdlog::info("waiting for running jobs to finish");
  workers.stop();
}

void setupServe(CLI::App& app) {
  auto f = std::make_shared<ServeFlags>();
  CLI::App* cmd = app.add_subcommand("serve",
                                     "Run the ogns daemon: JSON HTTP API on an embedded SQLite database.\n"
                                     "Configuration: defaults < --config FILE (JSON, // comments) < OGNS_* env < flags.\n"
                                     "Example: ogns serve --port 8080 --db var/ogns.db\n"
                                     "Then:    curl http://127.0.0.1:8080/v1/health");
  cmd->add_option("--config", f->config_file, "JSON configuration file (see deploy/ogns.example.jsonc)");
  cmd->add_option("--listen", f->listen, "Address to listen on [127.0.0.1]");
  cmd->add_option("--port", f->port, "TCP port, 0 = any free port [8080]");
  cmd->add_option("--db", f->db, "SQLite database file (created and migrated when missing) or postgresql:// URL [var/ogns.db]; env OGNS_DB");
  cmd->add_option("--threads", f->threads, "HTTP I/O threads sharing one io_context [2]")->check(CLI::Range(1, 256));
  cmd->add_option("--workers", f->workers, "Job worker threads (OD runs, reprocessing) [1]")->check(CLI::Range(0, 64));
  cmd->add_option("--read-connections", f->read_connections,
                  "Read-only SQLite connections for GET handlers, 0 = GETs share the writer [one per hardware thread]")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--tls-cert", f->tls_cert,
                  "Serve HTTPS (TLS 1.2+) with this PEM certificate chain; needs --tls-key [plain HTTP]");
  cmd->add_option("--tls-key", f->tls_key, "The certificate's PEM private key (unencrypted, mode 600)");
  cmd->add_flag("--allow-plain-http-tokens", f->allow_plain_http_tokens,
                "Accept bearer tokens over plain HTTP from non-loopback clients (trusted networks only)");
  cmd->add_flag("--demo", f->demo,
                "On an empty database, first load the demo: a simulated CubeSat day (ogns simulate), eight target "
                "cities, a smoothed RDEKF run, a fitted TLE, a draft schedule and an operator token in <db dir>/demo/token "
                "(what 'make run' does)");
  cmd->add_option("--log-level", f->log_level, "trace|debug|info|warn|error [info]")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  cmd->callback([f, cmd] { runServe(*f, *cmd); });
}

const CommandRegistrar kRegistrar{"serve", 10, &setupServe};

}  // namespace
}  // namespace ogns::server
