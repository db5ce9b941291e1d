// The dashboard's static files (server/static_files.h): content types, the
// ETag and its 304, no directory traversal (".." and friends answer 404 and
// a symbolic link leaving the directory is not served), API paths never
// static; and the web_dir configuration key.

#include "server/static_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "server/server_config.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;

std::string header(const api::Response& r, const std::string& name) {
  for (const auto& [k, v] : r.headers)
    if (k == name) return v;
  return {};
}

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("ogns_static_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "web" / "js");
    std::ofstream(root_ / "web" / "index.html") << "<!doctype html><title>ogns</title>";
    std::ofstream(root_ / "web" / "js" / "app.js") << "export const x = 1;\n";
    std::ofstream(root_ / "web" / "data.json") << "{}";
    std::ofstream(root_ / "secret.txt") << "not for the browser";
    fs::create_symlink(root_ / "secret.txt", root_ / "web" / "leak.txt");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(StaticFilesTest, ServesTheFilesWithTypesAndRevalidation) {
  const StaticFiles web = StaticFiles::load(root_ / "web");
  EXPECT_EQ(web.size(), 3u);  // index.html, js/app.js, data.json; not the link out
  api::Response r = web.respond("/", nullptr);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(r.body, "<!doctype html><title>ogns</title>");
  EXPECT_EQ(header(r, "Cache-Control"), "no-cache");
  EXPECT_NE(header(r, "Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  const std::string etag = header(r, "ETag");
  ASSERT_EQ(etag.size(), 18u);  // "16 hex digits"
  EXPECT_EQ(web.respond("/index.html", nullptr).body, r.body);
  api::Response again = web.respond("/", &etag);
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  const std::string other = "\"0000000000000000\"";
  EXPECT_EQ(web.respond("/", &other).status, 200);
  r = web.respond("/js/app.js", nullptr);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/javascript; charset=utf-8");
  EXPECT_NE(header(r, "ETag"), etag);
  EXPECT_EQ(web.respond("/data.json", nullptr).content_type, "application/json");
}

TEST_F(StaticFilesTest, NoDirectoryTraversal) {
  const StaticFiles web = StaticFiles::load(root_ / "web");
  for (const char* p : {"/../secret.txt", "/js/../index.html", "/./index.html", "//index.html", "/js/", "/js",
                        "/leak.txt", "/js\\app.js", "/missing.html", "", "index.html"}) {
    const api::Response r = web.respond(p, nullptr);
    EXPECT_EQ(r.status, 404) << p;
    EXPECT_EQ(nlohmann::json::parse(r.body)["error"]["code"], "not_found") << p;
  }
  EXPECT_EQ(web.respond(std::string("/index.html\0x", 13), nullptr).status, 404);
}

TEST_F(StaticFilesTest, ApiPathsAreNeverStatic) {
  EXPECT_FALSE(StaticFiles::isStaticPath("/v1/health"));
  EXPECT_FALSE(StaticFiles::isStaticPath("/v1"));
  EXPECT_FALSE(StaticFiles::isStaticPath("/metrics"));
  EXPECT_TRUE(StaticFiles::isStaticPath("/"));
  EXPECT_TRUE(StaticFiles::isStaticPath("/v1x.html"));
  EXPECT_TRUE(StaticFiles::isStaticPath("/js/app.js"));
}

TEST_F(StaticFilesTest, FindsTheFirstDirectoryWithAnIndexAndRefusesAMissingOne) {
  EXPECT_EQ(StaticFiles::find({root_ / "nowhere", root_ / "web"}), root_ / "web");
  EXPECT_TRUE(StaticFiles::find({root_ / "nowhere", root_}).empty());
  EXPECT_THROW(StaticFiles::load(root_ / "nowhere"), Error);
}

TEST(ServerConfigWebDir, KeyAndEnvironment) {
  ServerConfig c;
  EXPECT_EQ(c.web_dir, "");
  applyConfigJson(c, nlohmann::json{{"web_dir", "/usr/share/ogns/web"}}, "x.json");
  EXPECT_EQ(c.web_dir, "/usr/share/ogns/web");
  ::setenv("OGNS_WEB_DIR", "off", 1);
  applyEnvironment(c);
  ::unsetenv("OGNS_WEB_DIR");
  EXPECT_EQ(c.web_dir, "off");
  EXPECT_EQ(toJson(c)["web_dir"], "off");
  EXPECT_THROW(applyConfigJson(c, nlohmann::json{{"web_dir", 3}}, "x.json"), Error);
}

}  // namespace
}  // namespace ogns::server
