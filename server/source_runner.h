#pragma once
// Scheduled sources (issue 20): fetch each configured URL (api/source_config.h)
// with server/source_http_client.h, check it, ingest it through the one
// pipeline (api/ingest_pipeline.h), and record every fetch in
// source_fetches (storage/source_fetch_store.h).
//
// One fetch of one URL:
//   1. The newest good fetch of the URL gives the validators: the request is
//      conditional (If-None-Match: its ETag, If-Modified-Since: its
//      Last-Modified). 304 -> outcome not_modified, nothing downloaded.
//   2. A timeout, a refused connection, HTTP 5xx or 429 is retried up to
//      `retries` times after backoff_s, 2 backoff_s, 4 backoff_s, ... (300 s
//      at most); other 4xx are final (404: not published yet).
//   3. The body is checked before anything is stored: not empty, within
//      max_bytes, and a gzip body (a .gz URL or the 1f 8b magic) must inflate
//      to its end with a good CRC (a truncated download is refused: the
//      fetch is recorded failed, no file is ingested).
//   4. Ingest with original_name = the URL and received_by = "source:NAME"
//      (that, and source_fetches.file_id, is the file's provenance); an
//      already held SHA-256 is outcome already_ingested.
// Credentials are read (file or environment) for each run, passed to
// libcurl, and never logged or stored; URLs in the log and the database
// never carry them.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "api/job_runner.h"
#include "api/service.h"
#include "api/source_config.h"

namespace ogns::server {

class SourceRunner {
 public:
  // Checks what the configuration parser could not: the spool directory
  // can be made, credential files are readable and non-empty, credential
  // variables are set, CA files readable. Throws Error(kInvalidArgument)
  // naming the key ("sources[2].auth.password_env").
  SourceRunner(std::vector<api::SourceConfig> sources, std::string spool_dir);

  const std::vector<api::SourceConfig>& sources() const { return sources_; }
  const api::SourceConfig* find(const std::string& name) const;

  // Runs one source now: every URL of sourceUrls(now) in turn. Returns
  // {"source", "urls", "ingested", "already_ingested", "not_modified",
  //  "failed", "fetches": [...]} . `progress(fraction, message)` is called per URL
  // (a job's progress; it may throw Error(kCancelled)). Throws Error(kNotFound)
  // for an unknown name, Error(kDatabase) for storage failures.
  nlohmann::json run(api::DatabaseHandle& db, const std::string& name,
                     const std::function<void(double, const std::string&)>& progress = {}) const;

  // The job kind "source_fetch" ({"source": NAME}) on this runner.
  void registerJob(api::JobRegistry& registry) const;

 private:
  nlohmann::json fetchOne(api::DatabaseHandle& db, const api::SourceConfig& s, const std::string& url) const;
  std::vector<api::SourceConfig> sources_;
  std::string spool_dir_;
};

// The daemon's clock for sources: every second, each enabled source whose
// next run (api::sourceStatusJson: last start + every) has come is queued as
// a "source_fetch" job (not again while that job is queued or running).
class SourceScheduler {
 public:
  SourceScheduler(api::ServiceContext& svc, const SourceRunner& runner) : svc_(svc), runner_(runner) {}
  ~SourceScheduler() { stop(); }
  void start();
  void stop();
  // One look at the clock; returns the job ids queued.
  std::vector<std::int64_t> tick(double now_unix);

 private:
  api::ServiceContext& svc_;
  const SourceRunner& runner_;
  std::map<std::string, std::int64_t> pending_;  // source -> its queued job
  std::map<std::string, double> last_queued_;    // source -> when this process last queued it [Unix s]
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

// Is the file a complete gzip stream (all members inflate to their end,
// CRC and length good, nothing after)? Returns the problem, or empty.
std::string gzipProblem(const std::string& path);

}  // namespace ogns::server
