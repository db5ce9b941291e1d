// `ogns sources list|run NAME`: the scheduled sources of the daemon's
// configuration (its `sources` section; --config or OGNS_CONFIG) on a
// database, without the daemon: `list` shows last success, next run and last
// error per source; `run NAME` fetches it now in this process (the same
// code as the daemon's source_fetch job) and prints what each URL gave.
// Exit status of `run`: 0 when no fetch failed, 1 otherwise.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "api/service.h"
#include "api/source_config.h"
#include "core/error.h"
#include "server/command_registry.h"
#include "server/database_path.h"
#include "server/server_config.h"
#include "server/source_runner.h"
#include "storage/database.h"

namespace ogns::server {
namespace {

struct SourcesFlags {
  std::string config, db, name;
  bool json = false;
};

ServerConfig loadConfig(const SourcesFlags& f) {
  ServerConfig c;
  const char* env = std::getenv("OGNS_CONFIG");
  const std::string path = !f.config.empty() ? f.config : env ? std::string(env) : std::string();
  if (path.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "give the daemon's configuration with --config FILE (or OGNS_CONFIG): its sources section",
                {.field = "--config"});
  }
  applyConfigFile(c, path);
  applyEnvironment(c);
  if (!f.db.empty()) c.db_path = f.db;
  return c;
}

std::string spoolDir(const ServerConfig& c) {
  if (!c.spool_dir.empty()) return c.spool_dir;
  const std::filesystem::path side = storage::Database::isPostgresUrl(c.db_path)
                                         ? databaseSideDir(c.db_path)
                                         : std::filesystem::path(c.db_path).parent_path();
  return (side / "spool").string();
}

double unixNow() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

void setupSources(CLI::App& app) {
  auto f = std::make_shared<SourcesFlags>();
  CLI::App* cmd = app.add_subcommand("sources",
                                     "Scheduled sources of automatic ingest (the configuration's sources section).\n"
                                     "Example: ogns sources list --config /etc/ogns/ogns.jsonc\n"
                                     "         ogns sources run igs-brdc --config /etc/ogns/ogns.jsonc");
  cmd->require_subcommand(1);
  cmd->add_option("--config", f->config, "The daemon's configuration file (default: OGNS_CONFIG)");
  cmd->add_option("--db", f->db, "SQLite database file (default: the configuration's database)");

  CLI::App* list = cmd->add_subcommand("list", "Each source: last success, next run, last error");
  list->add_flag("--json", f->json, "JSON output (as GET /v1/sources)");
  list->callback([f] {
    const ServerConfig c = loadConfig(*f);
    storage::Database db = storage::Database::open(c.db_path);
    nlohmann::json items = nlohmann::json::array();
    for (const auto& s : c.sources) items.push_back(api::sourceStatusJson(db, s, unixNow()));
    if (f->json) {
      std::cout << nlohmann::json{{"sources", items}}.dump(2) << "\n";
      return;
    }
    if (items.empty()) std::cout << "no sources configured\n";
    for (const auto& s : items) {
      auto at = [](const nlohmann::json& j, const char* k) {
        return j.is_null() ? std::string("never") : j.value(k, std::string());
      };
      std::printf("%-20s next %-26s last success %-26s failures in a row %d\n", s["id"].get<std::string>().c_str(),
                  s["next_run"].is_null() ? "(disabled)" : s["next_run"].get<std::string>().c_str(),
                  at(s["last_success"], "started_at").c_str(), s["consecutive_failures"].get<int>());
      if (!s["last_error"].is_null()) {
        std::printf("%-20s last error at %s: %s\n", "", s["last_error"]["at"].get<std::string>().c_str(),
                    s["last_error"]["error"].get<std::string>().c_str());
      }
    }
  });

  CLI::App* run = cmd->add_subcommand("run", "Fetch one source now and ingest what it gives");
  run->add_option("name", f->name, "Source name (sources[].name)")->required();
  run->add_flag("--json", f->json, "JSON output (as the source_fetch job's result)");
  run->callback([f] {
    const ServerConfig c = loadConfig(*f);
    SourceRunner runner(c.sources, spoolDir(c));
    api::DatabaseHandle db(storage::Database::open(c.db_path));
    const nlohmann::json r = runner.run(db, f->name);
    if (f->json) {
      std::cout << r.dump(2) << "\n";
    } else {
      for (const auto& x : r["fetches"]) {
        std::printf("%-16s %s%s\n", x["outcome"].get<std::string>().c_str(), x["url"].get<std::string>().c_str(),
                    x.contains("error") ? ("\n                 " + x["error"].get<std::string>()).c_str() : "");
      }
      std::printf("%s: %d URL(s): %d ingested, %d already held, %d not modified, %d failed\n", f->name.c_str(),
                  r["urls"].get<int>(), r["ingested"].get<int>(), r["already_ingested"].get<int>(),
                  r["not_modified"].get<int>(), r["failed"].get<int>());
    }
    if (r["failed"].get<int>() > 0) throw CommandExit{1};
  });
}

const CommandRegistrar kRegistrar{"sources", 35, &setupSources};

}  // namespace
}  // namespace ogns::server
