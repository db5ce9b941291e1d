// /v1/files without sockets: the server's spooled body is a file given in
// Request::body_file. Raw and multipart uploads, 201 / 200 (already
// ingested, the earlier id) / 422 with the failure record's id, paging,
// roles, and path-traversal names stored as labels.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "tests/support/test_database.h"
#include "api/ingest_pipeline_multipart.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/satellite_store.h"
#include "storage/token_store.h"
#include "tests/support/test_data.h"

namespace ogns::api {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class FilesRoutes : public ::testing::Test {
 protected:
  FilesRoutes() : svc_({":memory:"}, ogns::test::openTestDatabase(), std::chrono::system_clock::now()) {
    svc_.context().db->with([&](storage::Database& db) {
      storage::TokenStore t(db);
      viewer_ = t.create("viewer", storage::Role::kViewer).secret;
      operator_ = t.create("ops-console", storage::Role::kOperator).secret;
      storage::SatelliteRecord s;
      s.name = "GRACE-A";
      storage::SatelliteStore(db).create(s);
    });
    dir_ = fs::temp_directory_path() /
           ("ogns_files_routes_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~FilesRoutes() override { fs::remove_all(dir_); }

  std::string spool(const std::string& bytes) {
    const fs::path p = dir_ / ("body-" + std::to_string(++n_));
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  static std::string fileText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  Response upload(const std::string& bytes, std::map<std::string, std::string> query = {},
                  const std::string& content_type = "application/octet-stream", const std::string* token = nullptr) {
    Request r;
    r.method = "POST";
    r.path = "/v1/files";
    r.query = std::move(query);
    r.body_file = spool(bytes);
    r.headers["content-type"] = content_type;
    r.headers["authorization"] = "Bearer " + (token ? *token : operator_);
    return svc_.handle(r);
  }
  Response get(const std::string& path, std::map<std::string, std::string> query = {}) {
    Request r;
    r.method = "GET";
    r.path = path;
    r.query = std::move(query);
    r.headers["authorization"] = "Bearer " + viewer_;
    return svc_.handle(r);
  }
  static Json body(const Response& r) { return Json::parse(r.body); }

  Service svc_;
  std::string viewer_, operator_;
  fs::path dir_;
  int n_ = 0;
};

TEST_F(FilesRoutes, RawUploadThenTheSameBytesAgain) {
  const std::string bytes = fileText(ogns::test::testData("obs/graa_head.07o"));
  const Response a = upload(bytes, {{"name", "graa_head.07o"}});
  ASSERT_EQ(a.status, 201) << a.body;
  const Json ja = body(a);
  EXPECT_EQ(ja["outcome"], "ingested");
  EXPECT_EQ(ja["file"]["original_name"], "graa_head.07o");
  EXPECT_EQ(ja["file"]["received_by"], "ops-console");
  EXPECT_EQ(ja["file"]["status"], "ingested");
  EXPECT_EQ(ja["file"]["archive"]["encoding"], "gzip");
  const std::int64_t id = ja["file"]["id"];
  bool location = false;
  for (const auto& [k, v] : a.headers) location = location || (k == "Location" && v == "/v1/files/" + std::to_string(id));
  EXPECT_TRUE(location);

  const Response b = upload(bytes, {{"name", "copy.07o"}});
  ASSERT_EQ(b.status, 200) << b.body;
  EXPECT_EQ(body(b)["outcome"], "already_ingested");
  EXPECT_EQ(body(b)["file"]["id"], id);

  const Response show = get("/v1/files/" + std::to_string(id));
  ASSERT_EQ(show.status, 200);
  EXPECT_GT(body(show)["counts"]["epochs_stored"].get<int>(), 0);
  EXPECT_EQ(get("/v1/files/999").status, 404);
}

TEST_F(FilesRoutes, MultipartUploadWithSatelliteField) {
  const std::string file = fileText(ogns::test::testData("obs/graa_head.07o"));
  const std::string boundary = "----ognsBoundary7MA4YWxkTrZu0gW";
  std::string b;
  b += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"satellite\"\r\n\r\nGRACE-A\r\n";
  b += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"file\"; filename=\"graa_head.07o\"\r\n";
  b += "Content-Type: application/octet-stream\r\n\r\n" + file + "\r\n--" + boundary + "--\r\n";
  const Response r = upload(b, {}, "multipart/form-data; boundary=" + boundary);
  ASSERT_EQ(r.status, 201) << r.body;
  const Json j = body(r);
  EXPECT_EQ(j["file"]["original_name"], "graa_head.07o");
  EXPECT_EQ(j["file"]["size_bytes"], file.size());  // the part's bytes, not the form
  // The same file raw is the same bytes.
  EXPECT_EQ(upload(file).status, 200);
}

TEST_F(FilesRoutes, FailuresAre422WithTheRecordIdAndNamesAreLabelsOnly) {
  // A name with a directory part is refused before anything is stored (the
  // bad-input campaign of issue 7); the name is a label, never a path.
  const Response trav = upload("not a gnss file\n", {{"name", "../../../etc/passwd"}});
  ASSERT_EQ(trav.status, 400) << trav.body;
  EXPECT_EQ(body(trav)["error"]["details"]["field"], "name");
  EXPECT_EQ(body(get("/v1/files"))["items"].size(), 0u);
  EXPECT_FALSE(fs::exists("/etc/passwd.ogns"));  // nothing was written anywhere by that name

  const Response r = upload("not a gnss file\n", {{"name", "notes.txt"}});
  ASSERT_EQ(r.status, 422) << r.body;
  const Json j = body(r);
  EXPECT_EQ(j["error"]["code"], "parse_error");
  EXPECT_EQ(j["error"]["details"]["file"], "notes.txt");
  const std::int64_t id = j["error"]["details"]["file_id"];
  EXPECT_EQ(j["file"]["status"], "failed");
  const Json shown = body(get("/v1/files/" + std::to_string(id)));
  EXPECT_EQ(shown["original_name"], "notes.txt");
  EXPECT_EQ(shown["error"]["field"], "format");

  // Observations of an unknown satellite: 422 that says how to tell it.
  std::string text = fileText(ogns::test::testData("obs/graa_head.07o"));
  text.replace(text.find("GRACE A     "), 12, "MYSAT-1     ");
  const Response u = upload(text);
  ASSERT_EQ(u.status, 422);
  EXPECT_EQ(body(u)["error"]["code"], "unprocessable");
  EXPECT_NE(body(u)["error"]["message"].get<std::string>().find("?satellite="), std::string::npos);
  EXPECT_EQ(upload(text, {{"satellite", "GRACE-A"}}).status, 201);

  const Json failed = body(get("/v1/files", {{"status", "failed"}}));
  EXPECT_EQ(failed["items"].size(), 2u);
  const Json page = body(get("/v1/files", {{"limit", "1"}}));
  EXPECT_EQ(page["items"].size(), 1u);
  EXPECT_FALSE(page["next"].is_null());
  EXPECT_EQ(get("/v1/files", {{"status", "nope"}}).status, 400);
}

TEST_F(FilesRoutes, RolesAndEmptyBodies) {
  EXPECT_EQ(upload("x", {}, "application/octet-stream", &viewer_).status, 403);
  const Response empty = upload("");
  EXPECT_EQ(empty.status, 400);
  EXPECT_NE(body(empty)["error"]["message"].get<std::string>().find("--data-binary"), std::string::npos);
  const Response bad = upload("--x\r\nContent-Disposition: form-data; name=\"a\"\r\n\r\nb\r\n--x--\r\n", {},
                              "multipart/form-data; boundary=x");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(body(bad)["error"]["message"].get<std::string>().find("no file part"), std::string::npos);
}

TEST(Multipart, StreamsLargePartsAcrossBufferBoundaries) {
  const fs::path dir = fs::temp_directory_path() / "ogns_multipart_test";
  fs::create_directories(dir);
  // 3 MiB of content containing near-misses of the delimiter.
  std::string content;
  for (int i = 0; content.size() < (3u << 20); ++i) content += "line " + std::to_string(i) + "\r\n--bound\r\n-";
  const std::string body = "preamble\r\n--boundary\r\nContent-Disposition: form-data; name=\"file\"; filename=\"a b.txt\"\r\n\r\n" +
                           content + "\r\n--boundary--\r\nepilogue";
  { std::ofstream(dir / "body", std::ios::binary) << body; }
  const MultipartUpload up = extractMultipartFile((dir / "body").string(), "boundary", (dir / "out").string());
  EXPECT_EQ(up.filename, "a b.txt");
  std::ifstream in(dir / "out", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), content);
  EXPECT_EQ(*multipartBoundary("multipart/form-data; boundary=\"quoted b\""), "quoted b");
  EXPECT_FALSE(multipartBoundary("application/octet-stream"));
  { std::ofstream(dir / "cut", std::ios::binary) << body.substr(0, body.size() / 2); }
  EXPECT_THROW(extractMultipartFile((dir / "cut").string(), "boundary", (dir / "out2").string()), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ogns::api
