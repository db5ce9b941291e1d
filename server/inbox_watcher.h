#pragma once
// Watched inbox directories (issue 20): files that land in a configured
// directory (from the ground station's SFTP, the mission control system) are
// ingested through the one ingest pipeline (api/ingest_pipeline.h: one
// transaction, idempotent by SHA-256) and then moved to done/ or failed/
// inside the inbox; a failed file gets its error next to it in
// failed/NAME.error.json.
//
// When a file is complete. A file is taken when
//   - it was moved (renamed) into the directory (inotify IN_MOVED_TO): the
//     "write elsewhere, then rename" convention, or
//   - its size and mtime have not changed for `stable_s` (our own
//     observation, or an mtime older than that at the first look).
// Names starting with '.' and ending in ".part", ".tmp", ".partial" or
// ".error.json" are never taken (writers in progress); sub-directories are
// ignored. inotify (IN_CLOSE_WRITE, IN_MOVED_TO, IN_CREATE) only wakes the
// scan early: every `rescan_s` the directory is listed again whatever
// inotify said (network file systems deliver no events).
//
// Crash safety. The order is: ingest (commits) -> rename into done/ (or:
// write failed/NAME.error.json, then rename into failed/). A crash before
// the commit leaves nothing in the database and the file in the inbox; a
// crash after it leaves the file in the inbox, and the restart's scan takes
// it again: the pipeline recognises the SHA-256 (already_ingested) and the
// file is moved to done/ once. A name already in done/ or failed/ gets a
// numeric suffix (NAME.1, NAME.2, ...), so nothing is ever overwritten.
// Storage failures (Error kDatabase: disk full, busy) leave the file where
// it is for the next scan.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "api/service.h"
#include "api/source_config.h"

namespace ogns::server {

struct InboxFileOutcome {
  std::string inbox;        // the inbox directory
  std::string name;         // the file's name in it
  std::string moved_to;     // its path now (done/... or failed/...)
  std::string outcome;      // "ingested", "already_ingested", "failed"
  std::optional<std::int64_t> file_id;
  std::string error;        // failed: the message (also in the sidecar)
};

class InboxWatcher {
 public:
  // Checks every inbox: an existing directory that this process can read,
  // write and enter; creates done/ and failed/ in it. Throws
  // Error(kInvalidArgument) naming "inboxes[i].path".
  InboxWatcher(api::DatabaseHandle& db, std::vector<api::InboxConfig> inboxes, api::Metrics* metrics = nullptr);
  ~InboxWatcher();
  InboxWatcher(const InboxWatcher&) = delete;
  InboxWatcher& operator=(const InboxWatcher&) = delete;

  // The watching thread (inotify + periodic rescan); stop() waits for the
  // file in progress to finish.
  void start();
  void stop();

  // One pass over every inbox: files complete at `now` are ingested and
  // moved. Returns what it took (in name order per inbox).
  std::vector<InboxFileOutcome> scanOnce(std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now());
  std::uint64_t filesTaken() const { return taken_.load(); }

 private:
  struct Seen {
    std::uintmax_t size = 0;
    std::int64_t mtime_ns = 0;
    std::chrono::steady_clock::time_point since{};
    bool moved_in = false;
  };
  InboxFileOutcome take(const api::InboxConfig& inbox, const std::string& name);
  void run();
  bool pendingFiles() const;

  api::DatabaseHandle& db_;
  std::vector<api::InboxConfig> inboxes_;
  api::Metrics* metrics_;
  std::map<std::string, Seen> seen_;  // by full path
  std::map<int, std::size_t> watch_to_inbox_;
  int inotify_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop()
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> taken_{0};
  std::mutex scan_mutex_;
  std::thread thread_;
};

// True for names the inbox never takes (writers in progress, sidecars, dot files).
bool inboxIgnores(const std::string& name);

}  // namespace ogns::server
