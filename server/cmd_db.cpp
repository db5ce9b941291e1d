// `ogns db migrate|check|backup`: database administration.

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "server/command_registry.h"
#include "storage/database.h"
#include "storage/maintenance.h"

namespace ogns::server {
namespace {

struct DbFlags {
  std::string db = "var/ogns.db";
  std::string out;
  bool json = false;
};

void setupDb(CLI::App& app) {
  auto f = std::make_shared<DbFlags>();
  CLI::App* cmd = app.add_subcommand("db", "Database administration: migrate, check, backup.\n"
                                           "Example: ogns db backup /backups/ogns-$(date +%F).db");
  cmd->require_subcommand(1);
  cmd->add_option("--db", f->db, "SQLite database file or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();

  cmd->add_subcommand("migrate", "Create the database if missing and apply pending schema migrations")->callback([f] {
    storage::OpenOptions o;
    o.migrate = false;  // migrated below, so the output can say what ran
    storage::Database db = storage::Database::open(f->db, o);
    const int before = db.schemaVersion();
    const int n = db.migrate();
    std::cout << "schema " << before << " -> " << db.schemaVersion() << " (" << n << " migration(s) applied)\n";
  });

  CLI::App* check = cmd->add_subcommand("check", "Integrity check plus ogns invariants; exit 1 when a problem is found");
  check->add_flag("--json", f->json, "JSON output");
  check->callback([f] {
    storage::OpenOptions o;
    o.migrate = false;
    o.create = false;
    storage::Database db = storage::Database::open(f->db, o);
    const auto r = storage::checkDatabase(db);
    if (f->json) {
      std::cout << nlohmann::json{{"ok", r.ok()}, {"schema_version", r.schema_version},
                                  {"latest_schema_version", r.latest_schema_version}, {"problems", r.problems}}.dump(2)
                << "\n";
    } else {
      std::cout << db.path() << ": schema " << r.schema_version << "/" << r.latest_schema_version << ", "
                << (r.ok() ? "ok" : std::to_string(r.problems.size()) + " problem(s)") << "\n";
      for (const auto& p : r.problems) std::cout << "  - " << p << "\n";
    }
    if (!r.ok()) throw CommandExit{1};
  });

  CLI::App* backup = cmd->add_subcommand("backup", "Consistent online copy of the database (safe while serving)");
  backup->add_option("path", f->out, "Backup file to create (must not exist)")->required();
  backup->callback([f] {
    storage::OpenOptions o;
    o.migrate = false;
    o.create = false;
    storage::Database db = storage::Database::open(f->db, o);
    storage::backupDatabase(db, f->out);
    std::cout << "backup written to " << f->out << "\n";
  });
}

const CommandRegistrar kRegistrar{"db", 90, &setupDb};

}  // namespace
}  // namespace ogns::server
