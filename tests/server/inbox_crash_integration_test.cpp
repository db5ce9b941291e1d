// Crash safety of the watched inbox with the real daemon: `ogns serve` with
// one inbox is killed with SIGKILL while it ingests a drop of 40 files
// (two of ~8 MB that take a while, 35 small, 3 bad), three times as files
// move (after 1, 3 and 8 more have left the inbox), then restarted and left to finish. Every file must end in
// done/ or failed/ exactly once (no copy, no NAME.1 twin, none left
// behind), each failed file with its sidecar, the database must hold each
// good file once, and `ogns db check` must pass.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "storage/database.h"
#include "tests/server/inbox_omm_fixture.h"

namespace ogns::server {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string ognsBinary() {
  const char* dir = std::getenv("OGNS_BINARY_DIR");
  return dir ? std::string(dir) + "/server/ogns" : std::string();
}

pid_t spawn(const std::string& bin, const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    std::vector<const char*> argv{"ogns"};
    for (const auto& a : args) argv.push_back(a.c_str());
    argv.push_back(nullptr);
    execv(bin.c_str(), const_cast<char* const*>(argv.data()));
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> files(const fs::path& d) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(d))
    if (e.is_regular_file()) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

TEST(InboxCrashIntegration, SigkillDuringInboxIngestLosesAndDuplicatesNothing) {
  const std::string bin = ognsBinary();
  if (bin.empty() || !fs::exists(bin)) GTEST_SKIP() << "ogns binary not found (OGNS_BINARY_DIR unset: run through ctest)";
  const fs::path dir = fs::temp_directory_path() / ("ogns_inbox_crash_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "in");
  fs::create_directories(dir / "stage");
  const std::string db = (dir / "ogns.db").string(), log = (dir / "serve.log").string(), cfg = (dir / "ogns.jsonc").string();
  {
    std::ofstream c(cfg);
    c << "// inbox crash test\n{\"job_workers\": 0, \"inboxes\": [{\"path\": \"" << (dir / "in").string()
      << "\", \"stable_s\": 0.2, \"rescan_s\": 0.5}]}\n";
  }
  std::set<std::string> good, bad;
  auto stage = [&](const std::string& name, const std::string& text) {
    std::ofstream o(dir / "stage" / name, std::ios::binary);
    o << text;
  };
  stage("a-big-0.json", test::ommArray(100000000, 20000));
  stage("a-big-1.json", test::ommArray(100100000, 20000));
  good = {"a-big-0.json", "a-big-1.json"};
  for (int i = 0; i < 35; ++i) {
    const std::string n = "s" + std::to_string(100 + i) + ".json";
    stage(n, test::ommArray(500000 + i * 10, 5));
    good.insert(n);
  }
  for (int i = 0; i < 3; ++i) {
    const std::string n = "m-bad-" + std::to_string(i) + ".txt";
    stage(n, "not a format ogns reads " + std::to_string(i) + "\n");
    bad.insert(n);
  }
  for (const auto& n : files(dir / "stage")) fs::rename(dir / "stage" / n, dir / "in" / n);

  const std::vector<std::string> serve = {"serve", "--config", cfg, "--db", db, "--port", "0", "--log-level", "info"};
  // Each kill is driven by progress, not by a fixed delay (which on a quiet
  // machine lands after the whole drop is ingested, and on a loaded one
  // before the daemon starts): round r kills as soon as 1 / 3 / 8 more files
  // have left the inbox since its start, so files are always still waiting.
  auto count = [&](const fs::path& d) { return fs::is_directory(d) ? files(d).size() : std::size_t{0}; };
  auto handled = [&] { return count(dir / "in" / "done") + count(dir / "in" / "failed"); };
  auto servingLines = [&] {
    std::ifstream in(log);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) n += line.find(" serving on ") != std::string::npos;
    return n;
  };
  const std::size_t kill_after[3] = {1, 3, 8};
  int killed_mid_way = 0;
  for (int round = 0; round < 3; ++round) {
    const std::size_t at_start = handled();
    const pid_t pid = spawn(bin, serve, log);
    const auto t0 = std::chrono::steady_clock::now();
    while (handled() < at_start + kill_after[round] && std::chrono::steady_clock::now() - t0 < 60s)
      std::this_thread::sleep_for(1ms);
    const std::size_t before = files(dir / "in").size();
    kill(pid, SIGKILL);
    waitExit(pid);
    if (before > 0) ++killed_mid_way;
  }
  EXPECT_GE(killed_mid_way, 1) << "every kill came after the inbox was empty: the test checked nothing";
  // The last start: left to finish, then stopped cleanly (SIGTERM only once
  // it serves, so the signal meets its handler, not the default action).
  const int serving_before = servingLines();
  const pid_t pid = spawn(bin, serve, log);
  const auto t0 = std::chrono::steady_clock::now();
  while ((!files(dir / "in").empty() || servingLines() == serving_before) && std::chrono::steady_clock::now() - t0 < 60s)
    std::this_thread::sleep_for(50ms);
  kill(pid, SIGTERM);
  EXPECT_EQ(waitExit(pid), 0);

  EXPECT_TRUE(files(dir / "in").empty());
  const auto done = files(dir / "in" / "done");
  const auto failed = files(dir / "in" / "failed");
  EXPECT_EQ(std::set<std::string>(done.begin(), done.end()), good);
  std::set<std::string> want_failed = bad;
  for (const auto& b : bad) want_failed.insert(b + ".error.json");
  EXPECT_EQ(std::set<std::string>(failed.begin(), failed.end()), want_failed);
  {
    storage::Database d = storage::Database::open(db);
    storage::Statement q = d.prepare("SELECT count(*), count(DISTINCT sha256) FROM input_files WHERE status = 'ingested'");
    q.step();
    EXPECT_EQ(q.int64(0), static_cast<std::int64_t>(good.size()));
    EXPECT_EQ(q.int64(1), static_cast<std::int64_t>(good.size()));
    storage::Statement e = d.prepare("SELECT count(*) FROM element_sets");
    e.step();
    EXPECT_EQ(e.int64(0), 2 * 20000 + 35 * 5);
  }
  EXPECT_EQ(waitExit(spawn(bin, {"db", "--db", db, "check"}, log)), 0) << "ogns db check failed; see " << log;
  std::printf("killed mid-way %d of 3 times; log %s\n", killed_mid_way, log.c_str());
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace ogns::server
