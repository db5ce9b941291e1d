// `ogns ingest FILE... [--satellite NAME] [--json]`: stores files in the
// database through the ingest pipeline (api/ingest_pipeline.h), one
// transaction per file. The same bytes again are a no-op that prints the
// earlier file id; a malformed file leaves only its error record and makes
// the exit status 1; storage failures (disk full, busy, I/O) stop at once.

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "api/ingest_pipeline.h"
#include "api/ingest_pipeline_json.h"
#include "core/error.h"
#include "server/command_registry.h"
#include "server/database_path.h"
#include "storage/database.h"

namespace ogns::server {
namespace {

struct IngestFlags {
  std::vector<std::string> files;
  std::string db = "var/ogns.db";
  std::string satellite;
  bool json = false;
  bool quiet = false;
};

void runIngest(const IngestFlags& f) {
  ensureDatabaseDir(f.db);
  storage::Database db = storage::Database::open(f.db);
  const bool progress = !f.quiet && isatty(STDERR_FILENO) != 0;
  nlohmann::json results = nlohmann::json::array();
  int failed = 0;
  for (const std::string& path : f.files) {
    api::IngestOptions o;
    if (!f.satellite.empty()) o.satellite = f.satellite;
    o.original_name = path;
    o.received_by = "cli";
    auto last = std::chrono::steady_clock::now();
    if (progress) {
      o.progress = [&](std::int64_t records, std::uint64_t bytes) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::milliseconds(500)) return;
        last = now;
        std::fprintf(stderr, "\r%s: %lld records, %.1f MB read   ", path.c_str(), static_cast<long long>(records),
                     static_cast<double>(bytes) / 1e6);
        std::fflush(stderr);
      };
    }
    const auto t0 = std::chrono::steady_clock::now();
    const api::IngestResult r = api::ingestFile(db, path, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (progress) std::fprintf(stderr, "\r\033[K");
    if (r.outcome == api::IngestOutcome::kFailed) ++failed;
    if (f.json) {
      nlohmann::json j = api::toJson(r);
      j["path"] = path;
      j["seconds"] = s;
      results.push_back(std::move(j));
    } else {
      std::printf("%s: %s (%.2f s)\n", path.c_str(), api::describe(r).c_str(), s);
    }
  }
  if (f.json) std::cout << results.dump(2) << "\n";
  if (failed > 0) {
    if (!f.json) {
      std::fprintf(stderr, "ogns: %d of %zu file(s) failed; each failure is recorded with its error "
                           "('ogns db check' is unaffected; fix the file and ingest it again)\n",
                   failed, f.files.size());
    }
    throw CommandExit{1};
  }
}

void setupIngest(CLI::App& app) {
  auto f = std::make_shared<IngestFlags>();
  CLI::App* cmd = app.add_subcommand(
      "ingest",
      "Store GNSS/orbit files in the database: format detected from the content, records parsed and stored with\n"
      "the raw file (gzip) and its SHA-256 in one transaction per file. The same file again changes nothing and\n"
      "prints the earlier file id; a malformed file is recorded with its error (file:line:column:field) and\n"
      "nothing else. Formats: RINEX obs 2/3/4 and Hatanaka, GRACE GPS1B/GNV1B, truth CSV, RINEX nav, SP3,\n"
      "RINEX clock, TLE (2/3-line), OMM (KVN, XML, CSV, JSON); plain or .gz.\n"
      "Observation files need their satellite: the file's marker name is matched against the registered\n"
      "satellites (\"GRACE A\" = \"GRACE-A\"), or pass --satellite.\n"
      "Example: ogns ingest --db var/ogns.db --satellite GRACE-A graa0800.07o.gz brdc0800.07n.gz");
  cmd->add_option("files", f->files, "Files to ingest (plain or gzip)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--db", f->db, "SQLite database file (created and migrated when missing) or postgresql:// URL; env OGNS_DB")->envname("OGNS_DB")->capture_default_str();
  cmd->add_option("--satellite", f->satellite,
                  "Satellite (registered name or NORAD id) that observation / truth files belong to");
  cmd->add_flag("--json", f->json, "JSON output: one object per file with outcome, file record and counts");
  cmd->add_flag("--quiet", f->quiet, "No progress lines on stderr");
  cmd->callback([f] { runIngest(*f); });
}

const CommandRegistrar kRegistrar{"ingest", 35, &setupIngest};

}  // namespace
}  // namespace ogns::server
