#pragma once
// The persistent job queue. Jobs survive restarts: on startup, jobs left
// 'running' by a crash are marked 'interrupted' and re-queued (up to
// max_attempts), or failed with a reason; nothing stays 'running' forever.
// Claiming is one UPDATE ... RETURNING, so two workers never take one job.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.h"
#include "storage/paging.h"

namespace ogns::storage {

enum class JobStatus { kQueued, kRunning, kSucceeded, kFailed, kCancelled, kInterrupted };
const char* jobStatusName(JobStatus s);
std::optional<JobStatus> parseJobStatus(const std::string& s);

struct JobRecord {
  std::int64_t id = 0;
  std::string kind;
  JobStatus status = JobStatus::kQueued;
  std::string params;  // JSON text
  double progress = 0.0;
  std::optional<std::string> message;
  std::optional<std::string> result;  // JSON text
  bool cancel_requested = false;
  int attempts = 0;
  std::string created_by;
  std::string created_at;
  std::optional<std::string> started_at, finished_at;
};

struct RecoveryReport {
  int requeued = 0;
  int failed = 0;
};

class JobStore {
 public:
  explicit JobStore(Database& db) : db_(db) {}
  JobRecord enqueue(const std::string& kind, const std::string& params_json, const std::string& created_by);
  std::optional<JobRecord> get(std::int64_t id) const;
  Page<JobRecord> list(const PageRequest& page, std::optional<JobStatus> status = std::nullopt) const;
  // Atomically takes the oldest queued job (status -> running, attempts + 1).
  std::optional<JobRecord> claimNext();
  // Claims one queued job by id (a CLI running the job it queued itself);
  // nullopt when it is no longer queued (a daemon's worker took it).
  std::optional<JobRecord> claim(std::int64_t id);
  // The newest `limit` jobs of one kind, newest first (GET /v1/reprocessing).
  std::vector<JobRecord> latest(const std::string& kind, int limit) const;
  void setProgress(std::int64_t id, double progress, const std::string& message);
  void finish(std::int64_t id, JobStatus final_status, const std::string& message,
              const std::optional<std::string>& result_json);
  // Queued jobs are cancelled at once; running ones get cancel_requested and
  // stop at their next progress check. Finished jobs: Error(kConflict).
  JobRecord requestCancel(std::int64_t id);
  bool cancelRequested(std::int64_t id) const;
  // At startup: running -> interrupted; re-queued when attempts < max_attempts.
  RecoveryReport recoverAfterRestart(int max_attempts = 3);

 private:
  Database& db_;
};

}  // namespace ogns::storage
