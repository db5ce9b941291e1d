#include "api/ingest_pipeline_json.h"

#include <cstdio>

#include "core/time/instant.h"
#include "storage/sha256.h"

namespace ogns::api {

using Json = nlohmann::json;

namespace {
Json isoOrNull(const std::optional<double>& gps_s) {
  if (!gps_s) return nullptr;
  return Instant::fromGpsSeconds(*gps_s).toIso8601(3);
}
template <class T>
Json opt(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}
}  // namespace

Json toJson(const storage::InputFileRecord& f) {
  Json counts = Json::object();
  for (const auto& [name, value] : f.counts) counts[name] = value;
  Json error = nullptr;
  if (f.error) {
    error = {{"code", f.error->code}, {"message", f.error->message}, {"file", f.error->file},
             {"line", f.error->line > 0 ? Json(f.error->line) : Json(nullptr)},
             {"column", f.error->column > 0 ? Json(f.error->column) : Json(nullptr)},
             {"field", f.error->field.empty() ? Json(nullptr) : Json(f.error->field)}};
  }
  Json archive = nullptr;
  if (f.archive_sha256) {
    archive = {{"encoding", *f.archive_encoding}, {"size_bytes", *f.archive_size},
               {"sha256", storage::toHex(*f.archive_sha256)}};
  }
  return {{"id", f.id},
          {"sha256", storage::toHex(f.sha256)},
          {"original_name", f.original_name},
          {"size_bytes", f.size_bytes},
          {"format", opt(f.format)},
          {"format_version", opt(f.format_version)},
          {"format_description", opt(f.format_description)},
          {"gzip_input", f.gzip_input},
          {"satellite_id", opt(f.satellite_id)},
          {"status", storage::fileStatusName(f.status)},
          {"received_at", f.received_at},
          {"received_by", f.received_by},
          {"error", error},
          {"record_count", f.record_count},
          {"first_time", isoOrNull(f.first_time_gps)},
          {"last_time", isoOrNull(f.last_time_gps)},
          {"archive", archive},
          {"counts", counts}};
}

std::string describe(const IngestResult& r) {
  const storage::InputFileRecord& f = r.file;
  const std::string what = f.format_description.value_or(f.format.value_or("unknown format"));
  switch (r.outcome) {
    case IngestOutcome::kIngested: {
      std::string s = "ingested as file " + std::to_string(f.id) + ": " + what + ", " +
                      std::to_string(f.record_count) + " records";
      if (f.satellite_id) s += ", satellite id " + std::to_string(*f.satellite_id);
      if (f.first_time_gps && f.last_time_gps) {
        s += ", " + Instant::fromGpsSeconds(*f.first_time_gps).toIso8601(0) + " .. " +
             Instant::fromGpsSeconds(*f.last_time_gps).toIso8601(0);
      }
      for (const auto& [name, value] : f.counts) {
        if (value != 0 && name.find("duplicate") != std::string::npos) s += ", " + std::to_string(value) + " " + name;
      }
      return s;
    }
    case IngestOutcome::kAlreadyIngested:
      return "already ingested as file " + std::to_string(f.id) + " (same SHA-256 " + storage::toHex(f.sha256).substr(0, 16) +
             "...; received " + f.received_at + "): nothing changed";
    case IngestOutcome::kFailed:
      return "failed (recorded as file " + std::to_string(f.id) + "): " +
             (r.error ? std::string(r.error->what()) : f.error ? f.error->message : std::string("unknown error"));
  }
  return {};
}

Json toJson(const IngestResult& r) {
  return {{"outcome", ingestOutcomeName(r.outcome)}, {"message", describe(r)}, {"file", toJson(r.file)}};
}

}  // namespace ogns::api
