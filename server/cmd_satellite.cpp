// `ogns satellite add|list`: register and list satellites on the database
// directly, as POST/GET /v1/satellites do (same fields, same limits, an audit
// entry with actor 'cli'), so a CLI-only user can register the satellite
// that `ogns ingest --satellite NAME` attaches observations to.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/codecs.h"
#include "core/error.h"
#include "server/command_registry.h"
#include "server/database_path.h"
#include "storage/audit_log.h"
#include "storage/database.h"
#include "storage/paging.h"
#include "storage/satellite_store.h"

namespace ogns::server {
namespace {

// The database is created (and migrated) when missing, its directory too, as `ogns ingest` does.
struct SatelliteFlags {
  std::string db = "var/ogns.db";
  std::string name;
  std::int64_t norad = 0;
  std::string cospar;
  double ttff_s = 180.0;
  double power_w = 1.0;
  std::string antenna = "zenith";
  bool json = false;
};

void setupSatellite(CLI::App& app) {
  auto f = std::make_shared<SatelliteFlags>();
  CLI::App* cmd = app.add_subcommand("satellite", "Register and list satellites (as POST/GET /v1/satellites).\n"
                                                  "Example: ogns satellite add --name GRACE-A --norad 27391");
  cmd->require_subcommand(1);
  cmd->fallthrough();  // --db may follow the action: `ogns satellite add --db F ...`
  cmd->add_option("--db", f->db, "SQLite database file or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();

  CLI::App* add = cmd->add_subcommand("add", "Register a satellite; prints its record");
  add->add_option("--name", f->name, "Name (unique; observation files are matched to it, e.g. RINEX MARKER NAME)")
      ->required()
      ->check([](const std::string& s) { return s.empty() || s.size() > 100 ? "1 to 100 characters" : ""; });
  add->add_option("--norad", f->norad, "NORAD catalog number (unique; SGP4 and fitted TLEs need it)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{999999999}));
  add->add_option("--cospar", f->cospar, "COSPAR id, e.g. 2002-012A")
      ->check([](const std::string& s) { return s.size() > 20 ? "at most 20 characters" : ""; });
  add->add_option("--ttff", f->ttff_s, "Receiver time to first fix [s] (0..3600)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  add->add_option("--power", f->power_w, "Receiver power when on [W] (0..100)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  add->add_option("--antenna", f->antenna, "Antenna description")->capture_default_str();
  add->add_flag("--json", f->json, "Print the record as JSON");
  add->callback([f] {
    storage::Database db = openDatabase(f->db);
    storage::SatelliteRecord s;
    s.name = f->name;
    if (f->norad > 0) s.norad_id = f->norad;
    if (!f->cospar.empty()) s.cospar_id = f->cospar;
    s.ttff_s = f->ttff_s;
    s.receiver_power_w = f->power_w;
    s.antenna = f->antenna;
    const storage::SatelliteRecord out = db.transaction([&] {
      storage::SatelliteRecord created = storage::SatelliteStore(db).create(s);
      storage::AuditEntry a;
      a.actor = "cli";
      a.action = "satellite add";
      a.object = "satellite:" + std::to_string(created.id);
      a.status = 201;
      a.details = api::toJson(created).dump();
      storage::AuditLog(db).append(a);
      return created;
    });
    if (f->json) {
      std::cout << api::toJson(out).dump() << "\n";
    } else {
      std::cout << "satellite " << out.id << " '" << out.name << "' registered"
                << (out.norad_id ? " (NORAD " + std::to_string(*out.norad_id) + ")" : std::string(" (no NORAD id)"))
                << "\n";
    }
  });

  CLI::App* list = cmd->add_subcommand("list", "List satellites");
  list->add_flag("--json", f->json, "JSON output");
  list->callback([f] {
    storage::Database db = openDatabase(f->db);
    storage::SatelliteStore store(db);
    const std::vector<storage::SatelliteRecord> all = storage::listAll(store);
    if (f->json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& s : all) out.push_back(api::toJson(s));
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << "id  norad      cospar      ttff_s  power_w  name\n";
    for (const auto& s : all) {
      std::printf("%-3lld %-10s %-11s %-7g %-8g %s\n", static_cast<long long>(s.id),
                  s.norad_id ? std::to_string(*s.norad_id).c_str() : "-", s.cospar_id ? s.cospar_id->c_str() : "-",
                  s.ttff_s, s.receiver_power_w, s.name.c_str());
    }
  });
}

const CommandRegistrar kRegistrar{"satellite", 81, &setupSatellite};

}  // namespace
}  // namespace ogns::server
