#include "storage/file_store.h"

#include <cstring>

namespace ogns::storage {

namespace {

constexpr const char* kCols =
    "id, sha256, original_name, size_bytes, format, format_version, format_description, gzip_input, satellite_id, "
    "status, received_at, received_by, error_code, error_message, error_file, error_line, error_column, "
    "error_field, record_count, first_time_gps, last_time_gps, archive_encoding, archive_size, archive_sha256";

Sha256Digest digestFrom(const Statement& q, int col) {
  Sha256Digest d{};
  const auto b = q.blob(col);
  if (b.size() != d.size()) throw Error(ErrorCode::kDatabase, "stored SHA-256 is not 32 bytes (run 'ogns db check')");
  std::memcpy(d.data(), b.data(), d.size());
  return d;
}

InputFileRecord read(const Statement& q) {
  InputFileRecord r;
  r.id = q.int64(0);
  r.sha256 = digestFrom(q, 1);
  r.original_name = q.text(2);
  r.size_bytes = static_cast<std::uint64_t>(q.int64(3));
  r.format = q.optText(4);
  r.format_version = q.optText(5);
  r.format_description = q.optText(6);
  r.gzip_input = q.int64(7) != 0;
  r.satellite_id = q.optInt64(8);
  r.status = q.text(9) == "ingested" ? FileStatus::kIngested : FileStatus::kFailed;
  r.received_at = q.text(10);
  r.received_by = q.text(11);
  if (!q.isNull(13)) {
    FileError e;
    e.code = q.optText(12).value_or("");
    e.message = q.text(13);
    e.file = q.optText(14).value_or("");
    e.line = q.optInt64(15).value_or(0);
    e.column = static_cast<int>(q.optInt64(16).value_or(0));
    e.field = q.optText(17).value_or("");
    r.error = e;
  }
  r.record_count = q.int64(18);
  r.first_time_gps = q.optReal(19);
  r.last_time_gps = q.optReal(20);
  r.archive_encoding = q.optText(21);
  r.archive_size = q.optInt64(22);
  if (!q.isNull(23)) r.archive_sha256 = digestFrom(q, 23);
  return r;
}

void loadCounts(Database& db, InputFileRecord& r) {
  Statement q = db.prepare("SELECT name, value FROM input_file_counts WHERE file_id = ? ORDER BY name");
  q.bind(1, r.id);
  while (q.step()) r.counts.emplace_back(q.text(0), q.int64(1));
}

void bindNew(Statement& q, const NewInputFile& f) {
  q.bindBlob(1, f.sha256.data(), f.sha256.size())
      .bind(2, f.original_name)
      .bind(3, static_cast<std::int64_t>(f.size_bytes))
      .bind(4, f.format)
      .bind(5, f.format_version)
      .bind(6, f.format_description)
      .bind(7, f.gzip_input ? 1 : 0)
      .bind(8, f.satellite_id)
      .bind(9, f.received_by);
}

}  // namespace

const char* fileStatusName(FileStatus s) { return s == FileStatus::kIngested ? "ingested" : "failed"; }

// --- ArchiveWriter -----------------------------------------------------------
ArchiveWriter::ArchiveWriter(Database& db, std::int64_t file_id, std::size_t chunk_bytes)
    : insert_(db.prepare("INSERT INTO file_archive_chunks(file_id, seq, data) VALUES (?, ?, ?)")),
      file_id_(file_id),
      chunk_bytes_(chunk_bytes < 4096 ? 4096 : chunk_bytes) {
  buf_.reserve(chunk_bytes_);
}

void ArchiveWriter::write(const void* data, std::size_t size) {
  if (finished_) throw Error(ErrorCode::kInternal, "ArchiveWriter::write after finish");
  const auto* p = static_cast<const unsigned char*>(data);
  hash_.update(p, size);
  total_ += static_cast<std::int64_t>(size);
  while (size > 0) {
    const std::size_t n = std::min(size, chunk_bytes_ - buf_.size());
    buf_.insert(buf_.end(), p, p + n);
    p += n;
    size -= n;
    if (buf_.size() == chunk_bytes_) flush();
  }
}

void ArchiveWriter::flush() {
  if (buf_.empty()) return;
  insert_.reset();
  insert_.bind(1, file_id_).bind(2, seq_++).bindBlob(3, buf_.data(), buf_.size());
  insert_.run();
  buf_.clear();
}

std::pair<std::int64_t, Sha256Digest> ArchiveWriter::finish() {
  flush();
  finished_ = true;
  return {total_, hash_.finish()};
}

// --- FileStore ---------------------------------------------------------------
std::optional<InputFileRecord> FileStore::findIngested(const Sha256Digest& sha256) const {
  Statement q = db_.prepare(std::string("SELECT ") + kCols +
                            " FROM input_files WHERE sha256 = ? AND status = 'ingested'");
  q.bindBlob(1, sha256.data(), sha256.size());
  if (!q.step()) return std::nullopt;
  InputFileRecord r = read(q);
  loadCounts(db_, r);
  return r;
}

std::optional<InputFileRecord> FileStore::get(std::int64_t id) const {
  Statement q = db_.prepare(std::string("SELECT ") + kCols + " FROM input_files WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  InputFileRecord r = read(q);
  loadCounts(db_, r);
  return r;
}

Page<InputFileRecord> FileStore::list(const PageRequest& page, std::optional<FileStatus> status) const {
  const int limit = clampLimit(page.limit);
  Statement q = db_.prepare(std::string("SELECT ") + kCols +
                            " FROM input_files WHERE id > ? AND (? IS NULL OR status = ?) ORDER BY id LIMIT ?");
  q.bind(1, page.after_id);
  if (status) {
    q.bind(2, fileStatusName(*status)).bind(3, fileStatusName(*status));
  } else {
    q.bindNull(2).bindNull(3);
  }
  q.bind(4, limit + 1);
  Page<InputFileRecord> out;
  while (q.step()) out.items.push_back(read(q));
  if (static_cast<int>(out.items.size()) > limit) {
    out.items.pop_back();
    out.next_after_id = out.items.back().id;
  }
  return out;
}

std::int64_t FileStore::beginIngested(const NewInputFile& f) {
  if (auto existing = findIngested(f.sha256)) {
    throw Error(ErrorCode::kConflict, "already ingested as file " + std::to_string(existing->id),
                {.file = f.original_name, .got = toHex(f.sha256)});
  }
  Statement q = db_.prepare(
      "INSERT INTO input_files(sha256, original_name, size_bytes, format, format_version, format_description, "
      "gzip_input, satellite_id, received_by, status) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, 'ingested') RETURNING id");
  bindNew(q, f);
  q.step();
  return q.int64(0);
}

void FileStore::completeIngested(std::int64_t id, const IngestCompletion& c) {
  Statement ins = db_.prepare("INSERT INTO input_file_counts(file_id, name, value) VALUES (?, ?, ?)");
  for (const auto& [name, value] : c.counts) {
    ins.reset();
    ins.bind(1, id).bind(2, name).bind(3, value);
    ins.run();
  }
  Statement q = db_.prepare(
      "UPDATE input_files SET archive_encoding = ?, archive_size = ?, archive_sha256 = ?, record_count = ?, "
      "first_time_gps = ?, last_time_gps = ? WHERE id = ? AND status = 'ingested' AND archive_sha256 IS NULL");
  q.bind(1, c.archive_encoding)
      .bind(2, c.archive_size)
      .bindBlob(3, c.archive_sha256.data(), c.archive_sha256.size())
      .bind(4, c.record_count)
      .bind(5, c.first_time_gps)
      .bind(6, c.last_time_gps)
      .bind(7, id);
  q.run();
  if (db_.changes() != 1) {
    throw Error(ErrorCode::kInternal, "input file " + std::to_string(id) + " is not an ingest in progress");
  }
}

std::int64_t FileStore::recordFailure(const NewInputFile& f, const Error& error) {
  Statement q = db_.prepare(
      "INSERT INTO input_files(sha256, original_name, size_bytes, format, format_version, format_description, "
      "gzip_input, satellite_id, received_by, status, error_code, error_message, error_file, error_line, "
      "error_column, error_field) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, 'failed', ?, ?, ?, ?, ?, ?) RETURNING id");
  bindNew(q, f);
  const ErrorContext& c = error.context();
  q.bind(10, errorCodeName(error.code()))
      .bind(11, error.message().empty() ? std::string("failed") : error.message())
      .bind(12, c.file.empty() ? f.original_name : c.file);
  if (c.line > 0) q.bind(13, c.line); else q.bindNull(13);
  if (c.column > 0) q.bind(14, c.column); else q.bindNull(14);
  if (!c.field.empty()) q.bind(15, c.field); else q.bindNull(15);
  q.step();
  return q.int64(0);
}

void FileStore::readArchive(std::int64_t id, const std::function<void(const unsigned char*, std::size_t)>& sink) const {
  const auto rec = get(id);
  if (!rec || !rec->archive_sha256) {
    throw Error(ErrorCode::kNotFound, "no archived copy of file " + std::to_string(id) +
                                          " (failed attempts keep only their error)", {.field = "id"});
  }
  Statement q = db_.prepare("SELECT seq, data FROM file_archive_chunks WHERE file_id = ? ORDER BY seq");
  q.bind(1, id);
  Sha256 h;
  std::int64_t expected_seq = 0, total = 0;
  while (q.step()) {
    if (q.int64(0) != expected_seq++) {
      throw Error(ErrorCode::kDatabase, "archive of file " + std::to_string(id) + " misses chunk " +
                                            std::to_string(expected_seq - 1) + " (run 'ogns db check')");
    }
    const std::span<const unsigned char> bytes = q.blobView(1);
    const unsigned char* p = bytes.data();
    const std::size_t n = bytes.size();
    h.update(p, n);
    total += static_cast<std::int64_t>(n);
    sink(p, n);
  }
  if (total != rec->archive_size || h.finish() != *rec->archive_sha256) {
    throw Error(ErrorCode::kDatabase, "archive of file " + std::to_string(id) +
                                          " does not match its recorded SHA-256 (run 'ogns db check'; restore a backup)");
  }
}

}  // namespace ogns::storage
