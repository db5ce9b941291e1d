// `ogns station add|list|contacts`: ground stations (issue 16) on the
// database directly, as POST/GET /v1/ground-stations and
// GET /v1/ground-stations/{id}/contacts do (same fields and limits, an audit
// entry with actor 'cli').

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/planning_service.h"
#include "core/error.h"
#include "server/command_registry.h"
#include "server/database_path.h"
#include "storage/audit_log.h"
#include "storage/database.h"
#include "storage/paging.h"
#include "storage/ground_station_store.h"

namespace ogns::server {
namespace {

struct StationFlags {
  std::string db = "var/ogns.db";
  std::string name;
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0, mask_deg = 5.0;
  std::string satellite, start, end, source = "sgp4";
  std::optional<std::int64_t> run;
  bool json = false;
};

void setupStation(CLI::App& app) {
  auto f = std::make_shared<StationFlags>();
  CLI::App* cmd = app.add_subcommand("station", "Create and list ground stations, and their contacts (as /v1/ground-stations).\n"
                                                "Example: ogns station add --name Halifax-GS --lat 44.65 --lon -63.57 --mask 10");
  cmd->require_subcommand(1);
  cmd->fallthrough();
  cmd->add_option("--db", f->db, "SQLite database file or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();

  CLI::App* add = cmd->add_subcommand("add", "Create a ground station");
  add->add_option("--name", f->name, "Name (unique)")
      ->required()
      ->check([](const std::string& s) { return s.empty() || s.size() > 100 ? "1 to 100 characters" : ""; });
  add->add_option("--lat", f->lat_deg, "Geodetic latitude [deg] (-90..90)")->required()->check(CLI::Range(-90.0, 90.0));
  add->add_option("--lon", f->lon_deg, "Longitude [deg] (-180..180)")->required()->check(CLI::Range(-180.0, 180.0));
  add->add_option("--height", f->height_m, "Height above the WGS-84 ellipsoid [m] (-500..9000)")->check(CLI::Range(-500.0, 9000.0));
  add->add_option("--mask", f->mask_deg, "Elevation mask of a contact [deg] (0..90)")->capture_default_str()->check(CLI::Range(0.0, 90.0));
  add->add_flag("--json", f->json, "Print the record as JSON");
  add->callback([f] {
    storage::Database db = openDatabase(f->db);
    storage::GroundStationRecord s;
    s.name = f->name;
    s.lat_deg = f->lat_deg;
    s.lon_deg = f->lon_deg <= -180.0 ? f->lon_deg + 360.0 : f->lon_deg;
    s.height_m = f->height_m;
    s.min_elevation_deg = f->mask_deg;
    const storage::GroundStationRecord out = db.transaction([&] {
      storage::GroundStationRecord created = storage::GroundStationStore(db).create(s);
      storage::AuditEntry a;
      a.actor = "cli";
      a.action = "station add";
      a.object = "ground_station:" + std::to_string(created.id);
      a.status = 201;
      a.details = api::toJson(created).dump();
      storage::AuditLog(db).append(a);
      return created;
    });
    if (f->json) std::cout << api::toJson(out).dump() << "\n";
    else std::cout << "ground station " << out.id << " '" << out.name << "' created\n";
  });

  CLI::App* list = cmd->add_subcommand("list", "List ground stations");
  list->add_flag("--json", f->json, "JSON output");
  list->callback([f] {
    storage::Database db = openDatabase(f->db);
    storage::GroundStationStore store(db);
    const std::vector<storage::GroundStationRecord> all = storage::listAll(store);
    if (f->json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& s : all) out.push_back(api::toJson(s));
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << "id     lat_deg     lon_deg height_m  mask  name\n";
    for (const auto& s : all) {
      std::printf("%-4lld %10.5f %11.5f %8.1f %5.1f  %s\n", static_cast<long long>(s.id), s.lat_deg, s.lon_deg, s.height_m,
                  s.min_elevation_deg, s.name.c_str());
    }
  });

  CLI::App* contacts = cmd->add_subcommand("contacts", "Contact windows of a satellite over a station (above its mask)");
  contacts->add_option("--name", f->name, "Station name")->required();
  contacts->add_option("--satellite", f->satellite, "Satellite id, name or NORAD id")->required();
  contacts->add_option("--start", f->start, "ISO 8601 UTC")->required();
  contacts->add_option("--end", f->end, "ISO 8601 UTC")->required();
  contacts->add_option("--source", f->source, "sgp4 | od")->capture_default_str();
  contacts->add_option("--run", f->run, "OD run id (source od)");
  contacts->add_flag("--json", f->json, "JSON output");
  contacts->callback([f] {
    storage::Database db = openDatabase(f->db);
    const auto s = storage::GroundStationStore(db).findByName(f->name);
    if (!s) throw Error(ErrorCode::kNotFound, "no ground station named '" + f->name + "'", {.field = "--name", .got = f->name});
    std::map<std::string, std::string> q{{"satellite", f->satellite}, {"start", f->start}, {"end", f->end}, {"source", f->source}};
    if (f->run) q["run"] = std::to_string(*f->run);
    const nlohmann::json j = api::stationContactsJson(db, *s, q);
    if (f->json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "station " << s->name << " (mask " << s->min_elevation_deg << " deg), " << j["ephemeris"].get<std::string>()
              << ": " << j["count"].get<std::size_t>() << " contacts\n";
    for (const auto& c : j["items"]) {
      std::printf("  %s .. %s  %6.1f s  max elevation %5.1f deg\n", c["rise"].get<std::string>().c_str(),
                  c["set"].get<std::string>().c_str(), c["duration_s"].get<double>(), c["max_elevation_deg"].get<double>());
    }
  });
}

const CommandRegistrar kRegistrar{"station", 83, &setupStation};

}  // namespace
}  // namespace ogns::server
