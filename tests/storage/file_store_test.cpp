// Input files: one ingested row per SHA-256, failed attempts keep only their
// error, the archive streams in chunks and reads back checked, completed
// rows are final (triggers), and `ogns db check` sees a broken archive.

#include "tests/support/test_database.h"
#include "storage/file_store.h"

#include <gtest/gtest.h>

#include <string>

#include "storage/maintenance.h"

namespace ogns::storage {
namespace {

NewInputFile newFile(const std::string& content, const std::string& name = "brdc0800.07n") {
  NewInputFile f;
  f.sha256 = sha256Of(content);
  f.original_name = name;
  f.size_bytes = content.size();
  f.format = "rinex_nav";
  f.format_version = "2.10";
  f.received_by = "test";
  return f;
}

std::int64_t ingest(Database& db, const std::string& content, std::size_t chunk = 4096) {
  return db.transaction([&] {
    FileStore files(db);
    const std::int64_t id = files.beginIngested(newFile(content));
    ArchiveWriter w(db, id, chunk);
    // Written in odd-sized pieces so that chunk boundaries fall inside writes.
    for (std::size_t at = 0; at < content.size(); at += 777) w.write(content.data() + at, std::min<std::size_t>(777, content.size() - at));
    const auto [size, sha] = w.finish();
    IngestCompletion c;
    c.archive_encoding = "gzip";
    c.archive_size = size;
    c.archive_sha256 = sha;
    c.counts = {{"records", 3}, {"duplicates", 1}};
    files.completeIngested(id, c);
    return id;
  });
}

TEST(Sha256, KnownVectorsAndHex) {
  // FIPS 180-4 example "abc".
  EXPECT_EQ(toHex(sha256Of("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(toHex(sha256Of("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  Sha256Digest d{};
  EXPECT_TRUE(sha256FromHex(toHex(sha256Of("abc")), &d));
  EXPECT_EQ(d, sha256Of("abc"));
  EXPECT_FALSE(sha256FromHex("xyz", &d));
  EXPECT_FALSE(sha256FromHex(std::string(64, 'g'), &d));
}

TEST(FileStore, ArchiveStreamsInChunksAndReadsBackChecked) {
  Database db = ogns::test::openTestDatabase();
  std::string content;
  for (int i = 0; i < 3000; ++i) content += "line " + std::to_string(i) + "\n";
  const std::int64_t id = ingest(db, content);
  FileStore files(db);
  const auto rec = files.get(id);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->status, FileStatus::kIngested);
  EXPECT_EQ(rec->archive_size, static_cast<std::int64_t>(content.size()));
  EXPECT_EQ(*rec->archive_sha256, sha256Of(content));
  EXPECT_EQ(rec->counts, (FileCounts{{"duplicates", 1}, {"records", 3}}));
  Statement chunks = db.prepare("SELECT count(*), max(length(data)) FROM file_archive_chunks WHERE file_id = ?");
  chunks.bind(1, id);
  chunks.step();
  EXPECT_EQ(chunks.int64(0), static_cast<std::int64_t>((content.size() + 4095) / 4096));
  EXPECT_EQ(chunks.int64(1), 4096);
  std::string back;
  files.readArchive(id, [&](const unsigned char* p, std::size_t n) { back.append(reinterpret_cast<const char*>(p), n); });
  EXPECT_EQ(back, content);
  EXPECT_TRUE(checkDatabase(db).ok());

  // Damage one chunk behind the store's back: the read and the check both see it.
  const std::vector<unsigned char> zeros(4096, 0);
  db.prepare("UPDATE file_archive_chunks SET data = ? WHERE seq = 1").bindBlob(1, zeros.data(), zeros.size()).run();
  EXPECT_THROW(files.readArchive(id, [](const unsigned char*, std::size_t) {}), Error);
  const CheckReport r = checkDatabase(db);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.problems.back().find("SHA-256"), std::string::npos) << r.problems.back();
}

TEST(FileStore, OneIngestedCopyPerHashAndCompletedRowsAreFinal) {
  Database db = ogns::test::openTestDatabase();
  const std::int64_t id = ingest(db, "same bytes");
  FileStore files(db);
  EXPECT_EQ(files.findIngested(sha256Of("same bytes"))->id, id);
  EXPECT_FALSE(files.findIngested(sha256Of("other bytes")));
  try {
    files.beginIngested(newFile("same bytes"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConflict);
    EXPECT_NE(std::string(e.what()).find("already ingested as file " + std::to_string(id)), std::string::npos);
  }
  // Even SQL that bypasses the store cannot make a second copy or edit a completed row.
  EXPECT_THROW(db.execConstant("INSERT INTO input_files(sha256, original_name, size_bytes, status, received_by) "
                               "SELECT sha256, 'x', 1, 'ingested', 't' FROM input_files"),
               Error);
  EXPECT_THROW(db.execConstant("UPDATE input_files SET original_name = 'renamed'"), Error);
}

TEST(FileStore, FailedAttemptsKeepOnlyTheirError) {
  Database db = ogns::test::openTestDatabase();
  FileStore files(db);
  const Error parse(ErrorCode::kParse, "bad number", {.file = "../../etc/passwd", .line = 12, .column = 5, .field = "af0"});
  const std::int64_t a = files.recordFailure(newFile("broken", "../../etc/passwd"), parse);
  const std::int64_t b = files.recordFailure(newFile("broken", "../../etc/passwd"), parse);
  EXPECT_NE(a, b);  // every attempt is recorded
  const auto rec = files.get(a);
  ASSERT_TRUE(rec && rec->error);
  EXPECT_EQ(rec->status, FileStatus::kFailed);
  EXPECT_EQ(rec->original_name, "../../etc/passwd");  // a label, stored as given
  EXPECT_EQ(rec->error->code, "parse_error");
  EXPECT_EQ(rec->error->line, 12);
  EXPECT_EQ(rec->error->column, 5);
  EXPECT_EQ(rec->error->field, "af0");
  EXPECT_FALSE(rec->archive_sha256);
  EXPECT_FALSE(files.findIngested(sha256Of("broken")));
  // No archive can be attached to a failed attempt, and it cannot be edited.
  Statement q = db.prepare("INSERT INTO file_archive_chunks(file_id, seq, data) VALUES (?, 0, x'00')");
  q.bind(1, a);
  EXPECT_THROW(q.run(), Error);
  EXPECT_THROW(db.execConstant("UPDATE input_files SET status = 'ingested'"), Error);
  auto failed = files.list({0, 10}, FileStatus::kFailed);
  EXPECT_EQ(failed.items.size(), 2u);
  EXPECT_TRUE(files.list({0, 10}, FileStatus::kIngested).items.empty());
  EXPECT_TRUE(checkDatabase(db).ok());
  EXPECT_THROW(files.readArchive(a, [](const unsigned char*, std::size_t) {}), Error);
}

TEST(FileStore, AnIngestNeverCompletedIsAnInvariantViolation) {
  Database db = ogns::test::openTestDatabase();
  FileStore(db).beginIngested(newFile("half"));  // committed without archive: what a buggy caller could do
  const CheckReport r = checkDatabase(db);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.problems[0].find("never completed"), std::string::npos) << r.problems[0];
}

TEST(FileStore, PagingIsKeyset) {
  Database db = ogns::test::openTestDatabase();
  for (int i = 0; i < 5; ++i) ingest(db, "file " + std::to_string(i));
  FileStore files(db);
  auto p1 = files.list({0, 2});
  ASSERT_EQ(p1.items.size(), 2u);
  ASSERT_TRUE(p1.next_after_id);
  auto p2 = files.list({*p1.next_after_id, 2});
  auto p3 = files.list({*p2.next_after_id, 2});
  EXPECT_EQ(p3.items.size(), 1u);
  EXPECT_FALSE(p3.next_after_id);
  EXPECT_LT(p1.items.back().id, p2.items.front().id);
}

}  // namespace
}  // namespace ogns::storage
