#include "storage/maintenance.h"

#include <filesystem>

#include "core/error.h"
#include "storage/file_store.h"

namespace ogns::storage {

void backupDatabase(Database& db, const std::string& path) {
  if (std::filesystem::exists(path)) {
    throw Error(ErrorCode::kConflict, "backup target exists; choose a new file name", {.file = path});
  }
  if (db.backend() == Backend::kPostgres) {
    db.backendConnection().backupTo(path);
    return;
  }
  sqlite3* dest = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &dest, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = dest ? sqlite3_errmsg(dest) : sqlite3_errstr(rc);
    if (dest) sqlite3_close_v2(dest);
    throw Error(ErrorCode::kIo, "cannot create the backup file: " + msg, {.file = path});
  }
  sqlite3_backup* b = sqlite3_backup_init(dest, "main", db.handle(), "main");
  if (!b) {
    const std::string msg = sqlite3_errmsg(dest);
    sqlite3_close_v2(dest);
    throw Error(ErrorCode::kDatabase, "backup init failed: " + msg, {.file = path});
  }
  // Copy in steps so a busy daemon is not blocked for the whole copy.
  do {
    rc = sqlite3_backup_step(b, 256);
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) sqlite3_sleep(20);
  } while (rc == SQLITE_OK || rc == SQLITE_BUSY || rc == SQLITE_LOCKED);
  sqlite3_backup_finish(b);
  const int final_rc = sqlite3_errcode(dest);
  sqlite3_close_v2(dest);
  if (rc != SQLITE_DONE || (final_rc != SQLITE_OK && final_rc != SQLITE_DONE)) {
    std::filesystem::remove(path);
    throw Error(ErrorCode::kDatabase, std::string("backup failed: ") + sqlite3_errstr(rc), {.file = path});
  }
}

CheckReport checkDatabase(Database& db) {
  CheckReport r;
  r.schema_version = db.schemaVersion();
  r.latest_schema_version = Database::latestSchemaVersion();
  if (r.schema_version != r.latest_schema_version) {
    r.problems.push_back("schema version " + std::to_string(r.schema_version) + ", this build expects " +
                         std::to_string(r.latest_schema_version) + " (run 'ogns db migrate')");
  }
  // PostgreSQL has no PRAGMA integrity_check / foreign_key_check: it
  // enforces every foreign key on every statement (none can be violated),
  // and page damage is the server's to detect (initdb --data-checksums,
  // pg_amcheck); the ogns invariants below run on both backends.
  if (db.backend() == Backend::kSqlite) {
    Statement q = db.prepare("PRAGMA integrity_check");
    while (q.step()) {
      const std::string line = q.text(0);
      if (line != "ok") r.problems.push_back("integrity_check: " + line);
    }
  }
  if (db.backend() == Backend::kSqlite) {
    Statement q = db.prepare("PRAGMA foreign_key_check");
    while (q.step()) {
      r.problems.push_back("foreign key violation in table " + q.text(0) + " rowid " + std::to_string(q.int64(1)) +
                           " -> " + q.text(2));
    }
  }
  struct Invariant {
    int min_version;
    const char* sql;
    const char* what;
  };
  // Each query counts violations. The file invariants are what "atomic
  // ingest" means: no ingested row without its completed archive and
  // counts, no data without an ingested file, no data of a failed attempt.
  const Invariant invariants[] = {
      {2, "SELECT count(*) FROM jobs WHERE status IN ('succeeded','failed','cancelled') AND finished_at IS NULL",
       "finished jobs without finished_at"},
      {2, "SELECT count(*) FROM jobs WHERE status = 'running' AND started_at IS NULL", "running jobs without started_at"},
      {2, "SELECT count(*) FROM api_tokens WHERE length(token_hash) != 32", "tokens whose hash is not SHA-256"},
      {3, "SELECT count(*) FROM input_files WHERE status = 'ingested' AND archive_sha256 IS NULL",
       "ingested files whose ingest never completed (no archive checksum)"},
      {3, "SELECT count(*) FROM input_files f WHERE status = 'ingested' AND archive_size != "
          "(SELECT coalesce(sum(length(data)), 0) FROM file_archive_chunks c WHERE c.file_id = f.id)",
       "ingested files whose archive size differs from the stored chunks"},
      {3, "SELECT count(*) FROM (SELECT file_id FROM file_archive_chunks GROUP BY file_id "
          "HAVING count(*) != max(seq) + 1 OR min(seq) != 0) a",
       "archives with missing chunks"},
      {3, "SELECT count(*) FROM input_files WHERE status = 'failed' AND (archive_sha256 IS NOT NULL OR "
          "EXISTS (SELECT 1 FROM file_archive_chunks c WHERE c.file_id = input_files.id) OR "
          "EXISTS (SELECT 1 FROM input_file_counts n WHERE n.file_id = input_files.id))",
       "failed attempts with an archive or counts (a failed file keeps only its error)"},
      {4, "SELECT count(*) FROM (SELECT file_id FROM obs_epochs UNION ALL SELECT file_id FROM gps_ephemerides "
          "UNION ALL SELECT file_id FROM precise_orbit_samples UNION ALL SELECT file_id FROM precise_clock_samples "
          "UNION ALL SELECT file_id FROM truth_states UNION ALL SELECT file_id FROM obs_type_sets "
          "UNION ALL SELECT file_id FROM nav_file_info UNION ALL SELECT file_id FROM precise_file_info) d "
          "LEFT JOIN input_files f ON f.id = d.file_id WHERE f.id IS NULL OR f.status != 'ingested'",
       "GNSS data rows without an ingested file"},
      {8, "SELECT count(*) FROM eop_rows d LEFT JOIN input_files f ON f.id = d.file_id "
          "WHERE f.id IS NULL OR f.status != 'ingested'",
       "Earth orientation rows without an ingested file"},
      // Attitude telemetry and AEM files keep their records in the archive only
      // (parsed on demand, api/attitude_run_service.h): no rows to count.
      // From schema 8 on, an IERS EOP file's records are its eop_rows.
      {8, "SELECT count(*) FROM input_files f WHERE status = 'ingested' "
          "AND coalesce(format, '') NOT IN ('attitude_telemetry_csv', 'ccsds_aem') AND record_count != "
          "(SELECT count(*) FROM eop_rows WHERE file_id = f.id) + "
          "(SELECT count(*) FROM obs_epochs WHERE file_id = f.id) + "
          "(SELECT count(*) FROM gps_ephemerides WHERE file_id = f.id) + "
          "(SELECT count(*) FROM precise_orbit_samples WHERE file_id = f.id) + "
          "(SELECT count(*) FROM precise_clock_samples WHERE file_id = f.id) + "
          "(SELECT count(*) FROM truth_states WHERE file_id = f.id) + "
          "(SELECT count(*) FROM element_sets WHERE file_id = f.id)",
       "ingested files whose record count differs from their stored rows"},
      {5, "SELECT count(*) FROM od_run_inputs i JOIN input_files f ON f.id = i.file_id WHERE f.status != 'ingested'",
       "run inputs that are not ingested files"},
      {5, "SELECT count(*) FROM schedules s WHERE NOT EXISTS (SELECT 1 FROM od_runs r WHERE r.id = s.run_id)",
       "schedules without their run"},
      {5, "SELECT count(*) FROM od_runs r WHERE r.status = 'succeeded' AND r.method IN ('sps', 'rdekf') "
          "AND NOT EXISTS (SELECT 1 FROM od_run_inputs i WHERE i.run_id = r.id AND i.role = 'observations')",
       "succeeded SPS/RDEKF runs that list no observation file (provenance lost)"},
      {5, "SELECT count(*) FROM flybys f JOIN od_runs r ON r.id = f.run_id WHERE r.method != 'flyby'",
       "flybys stored under a run that is not a flyby prediction"},
      {8, "SELECT count(*) FROM attitude_runs r WHERE NOT EXISTS "
          "(SELECT 1 FROM attitude_run_inputs i WHERE i.run_id = r.id AND i.role = 'telemetry')",
       "attitude runs that list no telemetry file (provenance lost)"},
      {8, "SELECT count(*) FROM attitude_runs r WHERE r.samples != (SELECT count(*) FROM attitude_states s WHERE s.run_id = r.id)",
       "attitude runs whose sample count differs from their stored states"},
      {6, "SELECT count(*) FROM element_sets e LEFT JOIN input_files f ON f.id = e.file_id "
          "WHERE f.id IS NULL OR f.status != 'ingested'",
       "element sets without an ingested file"},
  };
  for (const Invariant& inv : invariants) {
    if (r.schema_version < inv.min_version) continue;
    Statement q = db.prepare(inv.sql);  // sql-constant: the constant table above
    q.step();
    if (q.int64(0) != 0) r.problems.push_back(std::to_string(q.int64(0)) + " " + inv.what);
  }
  // The archived bytes still hash to what was recorded at ingest.
  if (r.schema_version >= 3) {
    Statement q = db.prepare("SELECT id FROM input_files WHERE status = 'ingested' AND archive_sha256 IS NOT NULL");
    FileStore files(db);
    while (q.step()) {
      try {
        files.readArchive(q.int64(0), [](const unsigned char*, std::size_t) {});
      } catch (const Error& e) {
        r.problems.push_back("file " + std::to_string(q.int64(0)) + ": " + e.message());
      }
    }
  }
  return r;
}

}  // namespace ogns::storage
