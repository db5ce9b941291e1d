// `ogns target add|list|import`: ground targets on the database directly, as
// POST/GET /v1/targets do (same fields and limits, an audit entry with actor
// 'cli'). `import` reads a target list (core/flyby/target_list.h, e.g.
// tests/data/targets/cities23.csv) in one transaction: a name already stored
// with the same values is left as it is (so importing a list twice is a
// no-op that says so), a name stored with other values is an error naming the
// row unless --update replaces it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/codecs.h"
#include "core/error.h"
#include "core/flyby/target_list.h"
#include "server/command_registry.h"
#include "server/database_path.h"
#include "server/flyby_inputs.h"
#include "storage/audit_log.h"
#include "storage/database.h"
#include "storage/paging.h"
#include "storage/target_store.h"

namespace ogns::server {
namespace {

// The database is created (and migrated) when missing, its directory too, as `ogns ingest` does.
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct TargetFlags {
  std::string db = "var/ogns.db";
  std::string name;
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0, mask_deg = 0.0;
  std::optional<double> sun_deg;
  std::string file;
  bool update = false;
  bool json = false;
};

void audit(storage::Database& db, const char* action, const storage::TargetRecord& t, int status) {
  storage::AuditEntry a;
  a.actor = "cli";
  a.action = action;
  a.object = "target:" + std::to_string(t.id);
  a.status = status;
  a.details = api::toJson(t).dump();
  storage::AuditLog(db).append(a);
}

storage::TargetRecord recordOf(const Target& t) {
  storage::TargetRecord r;
  r.name = t.name;
  r.lat_deg = t.site.lat_rad * kDegPerRad;
  r.lon_deg = t.site.lon_rad * kDegPerRad;
  if (r.lon_deg > 180.0) r.lon_deg -= 360.0;
  r.height_m = t.site.height_m;
  r.min_elevation_deg = t.min_elevation_rad * kDegPerRad;
  if (t.min_sun_elevation_rad) r.min_sun_elevation_deg = *t.min_sun_elevation_rad * kDegPerRad;
  return r;
}

bool sameValues(const storage::TargetRecord& a, const storage::TargetRecord& b) {
  auto eq = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x)); };
  const bool sun = a.min_sun_elevation_deg.has_value() == b.min_sun_elevation_deg.has_value() &&
                   (!a.min_sun_elevation_deg || eq(*a.min_sun_elevation_deg, *b.min_sun_elevation_deg));
  return eq(a.lat_deg, b.lat_deg) && eq(a.lon_deg, b.lon_deg) && eq(a.height_m, b.height_m) &&
         eq(a.min_elevation_deg, b.min_elevation_deg) && sun;
}

void printTarget(const storage::TargetRecord& t) {
  std::printf("%-4lld %10.5f %11.5f %8.1f %6.1f %6s  %s\n", static_cast<long long>(t.id), t.lat_deg, t.lon_deg,
              t.height_m, t.min_elevation_deg,
              t.min_sun_elevation_deg ? std::to_string(*t.min_sun_elevation_deg).substr(0, 6).c_str() : "-",
              t.name.c_str());
}

void setupTarget(CLI::App& app) {
  auto f = std::make_shared<TargetFlags>();
  CLI::App* cmd = app.add_subcommand("target", "Create, list and import ground targets (as POST/GET /v1/targets).\n"
                                               "Example: ogns target add --name Berlin --lat 52.52 --lon 13.405");
  cmd->require_subcommand(1);
  cmd->fallthrough();  // --db may follow the action: `ogns target add --db F ...`
  cmd->add_option("--db", f->db, "SQLite database file or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();

  CLI::App* add = cmd->add_subcommand("add", "Create a target");
  add->add_option("--name", f->name, "Name (unique, no comma)")
      ->required()
      ->check([](const std::string& s) { return s.empty() || s.size() > 100 ? "1 to 100 characters" : ""; });
  add->add_option("--lat", f->lat_deg, "Geodetic latitude [deg] (-90..90, north positive)")
      ->required()
      ->check(CLI::Range(-90.0, 90.0));
  add->add_option("--lon", f->lon_deg, "Longitude [deg] (-180..180, east positive)")
      ->required()
      ->check(CLI::Range(-180.0, 180.0));
  add->add_option("--height", f->height_m, "Height above the WGS-84 ellipsoid [m] (-500..9000)")
      ->check(CLI::Range(-500.0, 9000.0));
  add->add_option("--mask", f->mask_deg, "Elevation mask [deg] (0..90)")->check(CLI::Range(0.0, 90.0));
  add->add_option("--sun", f->sun_deg, "Daylight only: minimum Sun elevation at the target [deg] (-90..90)")
      ->check(CLI::Range(-90.0, 90.0));
  add->add_flag("--json", f->json, "Print the record as JSON");
  add->callback([f] {
    storage::Database db = openDatabase(f->db);
    storage::TargetRecord t;
    t.name = f->name;
    t.lat_deg = f->lat_deg;
    t.lon_deg = f->lon_deg <= -180.0 ? f->lon_deg + 360.0 : f->lon_deg;
    t.height_m = f->height_m;
    t.min_elevation_deg = f->mask_deg;
    t.min_sun_elevation_deg = f->sun_deg;
    const storage::TargetRecord out = db.transaction([&] {
      storage::TargetRecord created = storage::TargetStore(db).create(t);
      audit(db, "target add", created, 201);
      return created;
    });
    if (f->json) {
      std::cout << api::toJson(out).dump() << "\n";
    } else {
      std::cout << "target " << out.id << " '" << out.name << "' created\n";
    }
  });

  CLI::App* list = cmd->add_subcommand("list", "List targets");
  list->add_flag("--json", f->json, "JSON output");
  list->callback([f] {
    storage::Database db = openDatabase(f->db);
    storage::TargetStore store(db);
    const std::vector<storage::TargetRecord> all = storage::listAll(store);
    if (f->json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& t : all) out.push_back(api::toJson(t));
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << "id     lat_deg     lon_deg height_m  mask    sun  name\n";
    for (const auto& t : all) printTarget(t);
  });

  CLI::App* import = cmd->add_subcommand(
      "import", "Import a target list (name,lat_deg,lon_deg[,height_m,mask_deg,sun_deg]) in one transaction");
  import->add_option("file", f->file, "Target list file (e.g. tests/data/targets/cities23.csv)")->required();
  import->add_option("--mask", f->mask_deg, "Elevation mask [deg] for rows without their own (default 0)")
      ->check(CLI::Range(0.0, 90.0));
  import->add_flag("--update", f->update, "Replace stored targets of the same name whose values differ");
  import->add_flag("--json", f->json, "Print the counts as JSON");
  import->callback([f] {
    const std::vector<Target> targets = flyby::readTargets(f->file, f->mask_deg);
    storage::Database db = openDatabase(f->db);
    std::int64_t created = 0, unchanged = 0, updated = 0;
    db.transaction([&] {
      storage::TargetStore store(db);
      for (const Target& t : targets) {
        storage::TargetRecord r = recordOf(t);
        if (auto old = store.findByName(r.name)) {
          if (sameValues(*old, r)) {
            ++unchanged;
            continue;
          }
          if (!f->update) {
            throw Error(ErrorCode::kConflict,
                        "target '" + r.name + "' is stored with other values (id " + std::to_string(old->id) +
                            "); --update replaces it",
                        {.file = f->file, .field = "name", .got = r.name});
          }
          r.id = old->id;
          audit(db, "target import (update)", store.update(r), 200);
          ++updated;
          continue;
        }
        audit(db, "target import", store.create(r), 201);
        ++created;
      }
    });
    if (f->json) {
      std::cout << nlohmann::json{{"file", f->file}, {"rows", targets.size()}, {"created", created},
                                  {"updated", updated}, {"unchanged", unchanged}}
                       .dump()
                << "\n";
    } else {
      std::cout << "imported " << f->file << ": " << created << " created, " << updated << " updated, " << unchanged
                << " unchanged (of " << targets.size() << " rows)\n";
    }
  });
}

const CommandRegistrar kRegistrar{"target", 82, &setupTarget};

}  // namespace
}  // namespace ogns::server
