#pragma once
// The ingest pipeline: one file in, its records in the stores, atomically.
//
//   1. SHA-256 of the bytes (streamed). Already ingested -> a no-op that
//      returns the earlier file id (outcome kAlreadyIngested).
//   2. Format from the content (ingest/format_detect.h; gzip transparent).
//   3. One transaction (BEGIN IMMEDIATE ... COMMIT): the input_files row,
//      the records streamed from the ingest reader into the stores (one
//      record at a time: memory does not grow with the file), the raw bytes
//      archived (gzip; gzip input kept as is), the counts, the completed row.
//   4. Any failure of the file (unknown format, a parse error naming
//      file:line:column:field, no satellite to attach observations to)
//      rolls all of that back and leaves one 'failed' row with the error
//      (outcome kFailed). Storage failures (disk full, I/O error, busy) are
//      thrown as Error(kDatabase): nothing was committed and nothing can be
//      recorded reliably, the message says what to do.
//
// Which satellite an observation / truth file belongs to: the explicit
// `satellite` option (name or NORAD id), else the file's own name for it
// (RINEX MARKER NAME, GRACE L1B satellite) matched against satellites.name
// (exactly, else ignoring case, blanks, '-' and '_': "GRACE A" = "GRACE-A"),
// else the file fails with Error(kUnprocessable) saying how to tell it.
// SP3 files: GNSS satellites go to the precise orbit/clock store; LEO ids
// ('L09') are our satellite's reference orbit and need that satellite too.
//
// Lives in api/ because it joins ingest/ (readers) and storage/ (stores);
// `ogns ingest` and POST /v1/files both call it.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/error.h"
#include "storage/database.h"
#include "storage/file_store.h"

namespace ogns::api {

struct IngestOptions {
  std::optional<std::string> satellite{};  // satellite name or NORAD id the data belongs to
  std::string original_name{};             // label stored with the file (default: the path as given)
  std::string received_by = "cli";       // 'cli' or the API token name
  // Called every `progress_every` records with (records read, decoded bytes read).
  std::function<void(std::int64_t records, std::uint64_t bytes)> progress{};
  std::int64_t progress_every = 2000;
  int archive_gzip_level = 1;            // zlib level for non-gzip input (1 = fastest; see bench/RESULTS.md)
};

enum class IngestOutcome { kIngested, kAlreadyIngested, kFailed };
const char* ingestOutcomeName(IngestOutcome o);  // "ingested", "already_ingested", "failed"

struct IngestResult {
  IngestOutcome outcome = IngestOutcome::kFailed;
  storage::InputFileRecord file;  // the new row, the earlier ingested row, or the failure record
  std::optional<Error> error;     // kFailed: why
};

// Throws Error(kIo) when the file cannot be read at all (nothing recorded)
// and Error(kDatabase) for storage failures (nothing committed).
IngestResult ingestFile(storage::Database& db, const std::string& path, const IngestOptions& options = {});

}  // namespace ogns::api
