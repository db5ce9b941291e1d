#pragma once
// JSON of input-file records and ingest results, shared by POST/GET
// /v1/files and `ogns ingest --json` (one encoding everywhere). Times are
// ISO 8601 UTC; sizes in bytes; SHA-256 as 64 lower-case hex digits.

#include <nlohmann/json.hpp>

#include <string>

#include "api/ingest_pipeline.h"
#include "storage/file_store.h"

namespace ogns::api {

nlohmann::json toJson(const storage::InputFileRecord& f);
// {"outcome", "message", "file": {...}}
nlohmann::json toJson(const IngestResult& r);
// One line for humans: "ingested as file 3: RINEX 2.10 observation, 8640 records, ..."
std::string describe(const IngestResult& r);

}  // namespace ogns::api
