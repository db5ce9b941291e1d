#pragma once
// Input files: provenance rows, reader counts and the archived raw bytes.
//
// Every file offered for ingest gets a row: status 'ingested' (one per
// SHA-256 of the bytes as received; a second offer of the same bytes finds
// it with findIngested() and changes nothing) or 'failed' (one per attempt:
// the error with file:line:column:field, nothing else — no archive, no
// data). The ingest sequence, all inside one transaction (api/ingest_pipeline):
//   beginIngested() -> ArchiveWriter (raw bytes, gzip) -> data stores ->
//   completeIngested() (archive checksum, record count, time span, counts).
// After completeIngested() the row is final (a trigger refuses updates).
//
// Archive: in the database, in 1 MiB chunks (file_archive_chunks). Chosen
// over a directory of files keyed by hash because then the raw bytes are
// inside the same transaction as their row and data (a crash can leave
// neither an archive without its row nor a row without its archive, and no
// orphan files to collect), `ogns db backup` copies them with everything
// else, and nothing outside the database needs permissions or fsync
// discipline. Chunks (rather than one BLOB written by incremental I/O) need
// no size in advance — the gzip size of a plain input is known only at the
// end — and keep memory at one chunk whatever the file size. Input that is
// already gzip is kept byte for byte ('gzip-as-received'); other input is
// gzip-compressed by the pipeline ('gzip'). Original names are labels only:
// nothing in ogns turns them into paths.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "storage/database.h"
#include "storage/paging.h"
#include "storage/sha256.h"

namespace ogns::storage {

enum class FileStatus { kIngested, kFailed };
const char* fileStatusName(FileStatus s);

struct FileError {
  std::string code;     // ogns::errorCodeName ("parse_error", ...)
  std::string message;
  std::string file;     // as named by the reader (the original name)
  std::int64_t line = 0;
  int column = 0;
  std::string field;
};

using FileCounts = std::vector<std::pair<std::string, std::int64_t>>;

struct InputFileRecord {
  std::int64_t id = 0;
  Sha256Digest sha256{};
  std::string original_name;
  std::uint64_t size_bytes = 0;
  std::optional<std::string> format, format_version, format_description;
  bool gzip_input = false;
  std::optional<std::int64_t> satellite_id;
  FileStatus status = FileStatus::kIngested;
  std::string received_at, received_by;
  std::optional<FileError> error;
  std::int64_t record_count = 0;
  std::optional<double> first_time_gps, last_time_gps;  // [GPS s]
  std::optional<std::string> archive_encoding;          // 'gzip-as-received' | 'gzip'
  std::optional<std::int64_t> archive_size;             // bytes stored
  std::optional<Sha256Digest> archive_sha256;           // of the bytes stored
  FileCounts counts;                                    // filled by get() / findIngested()
};

// What is known about a file before it is parsed.
struct NewInputFile {
  Sha256Digest sha256{};
  std::string original_name;
  std::uint64_t size_bytes = 0;
  std::optional<std::string> format, format_version, format_description;
  bool gzip_input = false;
  std::optional<std::int64_t> satellite_id;
  std::string received_by = "cli";
};

struct IngestCompletion {
  std::string archive_encoding;
  std::int64_t archive_size = 0;
  Sha256Digest archive_sha256{};
  std::int64_t record_count = 0;
  std::optional<double> first_time_gps, last_time_gps;
  FileCounts counts;
};

// Streams the archived bytes into file_archive_chunks in chunks of
// `chunk_bytes`, hashing what it stores.
class ArchiveWriter {
 public:
  ArchiveWriter(Database& db, std::int64_t file_id, std::size_t chunk_bytes = 1 << 20);
  void write(const void* data, std::size_t size);
  // Flushes the last chunk; returns the size and SHA-256 of everything stored.
  std::pair<std::int64_t, Sha256Digest> finish();

 private:
  void flush();
  Statement insert_;
  std::int64_t file_id_;
  std::size_t chunk_bytes_;
  std::vector<unsigned char> buf_;
  std::int64_t seq_ = 0;
  std::int64_t total_ = 0;
  Sha256 hash_;
  bool finished_ = false;
};

class FileStore {
 public:
  explicit FileStore(Database& db) : db_(db) {}

  std::optional<InputFileRecord> findIngested(const Sha256Digest& sha256) const;
  std::optional<InputFileRecord> get(std::int64_t id) const;
  Page<InputFileRecord> list(const PageRequest& page, std::optional<FileStatus> status = std::nullopt) const;

  // Inside the ingest transaction: the row that the archive and data rows
  // reference. Throws Error(kConflict) when these bytes are already ingested.
  std::int64_t beginIngested(const NewInputFile& f);
  void completeIngested(std::int64_t id, const IngestCompletion& c);
  // A failed attempt: the row and its error, nothing else. Returns its id.
  std::int64_t recordFailure(const NewInputFile& f, const Error& error);

  // Reads the archived bytes back chunk by chunk (as stored: gzip) and checks
  // them against the recorded SHA-256. Throws Error(kNotFound) for a file
  // without archive, Error(kDatabase) when the bytes do not match.
  void readArchive(std::int64_t id, const std::function<void(const unsigned char*, std::size_t)>& sink) const;

 private:
  Database& db_;
};

}  // namespace ogns::storage
