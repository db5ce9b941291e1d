#include "server/source_runner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "api/ingest_pipeline.h"
#include "core/error.h"
#include "server/source_http_client.h"
#include "storage/job_store.h"
#include "storage/sha256.h"
#include "storage/source_fetch_store.h"

namespace ogns::server {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, "configuration: " + why, {.field = key});
}

double nowUnix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The first line of a secret file, without its line end.
std::optional<std::string> readSecretFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line.empty()) return std::nullopt;
  return line;
}

std::optional<std::string> readSecretEnv(const std::string& name) {
  const char* v = std::getenv(name.c_str());
  if (!v || !*v) return std::nullopt;
  return std::string(v);
}

// The secret named by (file, env), or Error naming `key`.
std::optional<std::string> secret(const std::optional<std::string>& file, const std::optional<std::string>& env,
                                  const std::string& key) {
  if (file) {
    auto v = readSecretFile(*file);
    if (!v) bad(key + "_file", "cannot read a secret from '" + *file + "' (missing, unreadable or empty)");
    return v;
  }
  if (env) {
    auto v = readSecretEnv(*env);
    if (!v) bad(key + "_env", "environment variable " + *env + " is not set (or empty)");
    return v;
  }
  return std::nullopt;
}

bool isGzipUrlOrMagic(const std::string& url, const std::string& path) {
  const std::string p = url.substr(0, url.find('?'));
  // (.Z is Unix compress, not gzip: the pipeline says it cannot read it.)
  if (p.size() > 3 && p.compare(p.size() - 3, 3, ".gz") == 0) return true;
  std::ifstream in(path, std::ios::binary);
  unsigned char m[2] = {0, 0};
  in.read(reinterpret_cast<char*>(m), 2);
  return in.gcount() == 2 && m[0] == 0x1f && m[1] == 0x8b;
}

}  // namespace

std::string gzipProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot read the download";
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) return "zlib inflateInit2 failed";
  std::vector<unsigned char> ibuf(1 << 16), obuf(1 << 16);
  std::uint64_t read_total = 0;
  bool in_member = true, ended = false;
  std::string problem;
  while (problem.empty()) {
    if (zs.avail_in == 0) {
      in.read(reinterpret_cast<char*>(ibuf.data()), static_cast<std::streamsize>(ibuf.size()));
      const auto got = static_cast<uInt>(in.gcount());
      if (got == 0) break;
      read_total += got;
      zs.next_in = ibuf.data();
      zs.avail_in = got;
    }
    if (!in_member) {
      // After a member's end only another member may follow (gzip allows several).
      if (zs.avail_in >= 1 && zs.next_in[0] != 0x1f) {
        problem = "bytes after the end of the gzip stream (not a gzip member)";
        break;
      }
      inflateReset(&zs);
      in_member = true;
    }
    zs.next_out = obuf.data();
    zs.avail_out = static_cast<uInt>(obuf.size());
    const int rc = inflate(&zs, Z_NO_FLUSH);
    if (rc == Z_STREAM_END) {
      in_member = false;
      ended = true;
    } else if (rc == Z_OK || rc == Z_BUF_ERROR) {
      ended = false;
    } else {
      problem = std::string("corrupt gzip: ") + (zs.msg ? zs.msg : "inflate error " + std::to_string(rc));
    }
  }
  inflateEnd(&zs);
  if (problem.empty() && (in_member || !ended)) {
    problem = "truncated gzip: the stream ends after " + std::to_string(read_total) +
              " bytes without its end (incomplete download); nothing stored";
  }
  return problem;
}

SourceRunner::SourceRunner(std::vector<api::SourceConfig> sources, std::string spool_dir)
    : sources_(std::move(sources)), spool_dir_(std::move(spool_dir)) {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    const api::SourceConfig& s = sources_[i];
    const std::string key = "sources[" + std::to_string(i) + "]";
    secret(s.auth.password_file, s.auth.password_env, key + ".auth.password");
    secret(s.auth.token_file, s.auth.token_env, key + ".auth.token");
    if (s.ca_file && ::access(s.ca_file->c_str(), R_OK) != 0) bad(key + ".ca_file", "cannot read '" + *s.ca_file + "'");
  }
  if (!sources_.empty()) {
    std::error_code ec;
    fs::create_directories(spool_dir_, ec);
    if (ec || ::access(spool_dir_.c_str(), W_OK) != 0) bad("spool_dir", "cannot create or write '" + spool_dir_ + "'");
  }
}

const api::SourceConfig* SourceRunner::find(const std::string& name) const {
  for (const auto& s : sources_)
    if (s.name == name) return &s;
  return nullptr;
}

Json SourceRunner::run(api::DatabaseHandle& db, const std::string& name,
                       const std::function<void(double, const std::string&)>& progress) const {
  const api::SourceConfig* s = find(name);
  if (!s) throw Error(ErrorCode::kNotFound, "no source named '" + name + "' in the configuration", {.field = "source"});
  const double t0 = nowUnix();
  const std::vector<std::string> urls = api::sourceUrls(*s, static_cast<std::int64_t>(t0));
  Json out = {{"source", s->name}, {"urls", urls.size()}, {"ingested", 0}, {"already_ingested", 0},
              {"not_modified", 0},  {"failed", 0},          {"fetches", Json::array()}};
  for (std::size_t i = 0; i < urls.size(); ++i) {
    if (progress) progress(static_cast<double>(i) / static_cast<double>(urls.size()), "fetching " + urls[i]);
    Json f = fetchOne(db, *s, urls[i]);
    out[f["outcome"].get<std::string>()] = out[f["outcome"].get<std::string>()].get<int>() + 1;
    out["fetches"].push_back(std::move(f));
  }
  const std::string cutoff = api::isoFromUnix(t0 - 86400.0 * s->retention_days);
  const int pruned = db.with([&](storage::Database& d) { return storage::SourceFetchStore(d).prune(s->name, cutoff); });
  if (pruned) out["pruned_fetch_records"] = pruned;
  if (progress) progress(1.0, "done");
  return out;
}

Json SourceRunner::fetchOne(api::DatabaseHandle& db, const api::SourceConfig& s, const std::string& url) const {
  storage::SourceFetchRecord rec;
  rec.source = s.name;
  rec.url = url;
  rec.started_at = api::isoFromUnix(nowUnix());
  const auto held = db.with([&](storage::Database& d) { return storage::SourceFetchStore(d).lastGood(url); });

  HttpGetRequest req;
  req.url = url;
  static std::atomic<unsigned> seq{0};
  req.dest_path = (fs::path(spool_dir_) / (s.name + "." + std::to_string(getpid()) + "." + std::to_string(++seq) + ".part")).string();
  req.timeout_s = s.timeout_s;
  req.connect_timeout_s = s.connect_timeout_s;
  req.max_bytes = s.max_bytes;
  req.ca_file = s.ca_file;
  if (held) {
    req.if_none_match = held->etag;
    req.if_modified_since = held->last_modified;
  }
  // Secrets: read now (rotated files take effect at the next run), held
  // only in this request.
  req.username = s.auth.username;
  req.password = secret(s.auth.password_file, s.auth.password_env, "auth.password");
  req.bearer_token = secret(s.auth.token_file, s.auth.token_env, "auth.token");
  req.auth_to_redirects = s.auth.send_to_redirects;
  struct Remove {
    std::string p;
    ~Remove() {
      std::error_code ec;
      fs::remove(p, ec);
    }
  } cleanup{req.dest_path};

  HttpGetResult res;
  for (rec.attempts = 1;; ++rec.attempts) {
    res = httpGet(req);
    const bool retryable = (!res.error.empty() && !res.too_large) || res.status >= 500 || res.status == 429;
    if (!retryable || rec.attempts > s.retries) break;
    const double wait = std::min(300.0, s.backoff_s * std::pow(2.0, rec.attempts - 1));
    spdlog::warn("source {}: {} {}; retry {} of {} in {:.1f} s", s.name, url,
                 res.responded ? "HTTP " + std::to_string(res.status) : res.error, rec.attempts, s.retries, wait);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
  if (res.responded) rec.http_status = res.status;
  rec.bytes = res.bytes;
  const std::string tries = rec.attempts == 1 ? "1 attempt" : std::to_string(rec.attempts) + " attempts";
  std::optional<std::string> failure;
  if (!res.error.empty() && (res.too_large || !res.responded || res.status == 200)) {
    failure = res.error + (res.too_large ? "" : " (after " + tries + ")");
  } else if (res.status == 304) {
    if (held) {
      rec.outcome = storage::FetchOutcome::kNotModified;
      rec.etag = held->etag;
      rec.last_modified = held->last_modified;
      rec.file_id = held->file_id;
      rec.sha256 = held->sha256;
    } else {
      failure = "HTTP 304 to an unconditional request";
    }
  } else if (res.status != 200) {
    failure = "HTTP " + std::to_string(res.status) + " (after " + tries + ")";
  } else if (res.bytes == 0) {
    failure = "empty body (HTTP 200 with no bytes)";
  } else {
    rec.sha256 = storage::sha256File(req.dest_path).sha256;
    rec.etag = res.etag;
    rec.last_modified = res.last_modified;
    if (isGzipUrlOrMagic(url, req.dest_path)) {
      const std::string g = gzipProblem(req.dest_path);
      if (!g.empty()) failure = g;
    }
    if (!failure) {
      api::IngestOptions opt;
      opt.satellite = s.satellite;
      opt.original_name = url;
      opt.received_by = "source:" + s.name;
      const api::IngestResult r = db.with([&](storage::Database& d) { return api::ingestFile(d, req.dest_path, opt); });
      if (r.outcome == api::IngestOutcome::kFailed) {
        failure = std::string("ingest failed: ") + (r.error ? r.error->what() : "unknown error");
        if (r.file.id) rec.file_id = r.file.id;
      } else {
        rec.outcome = r.outcome == api::IngestOutcome::kIngested ? storage::FetchOutcome::kIngested
                                                                 : storage::FetchOutcome::kAlreadyIngested;
        rec.file_id = r.file.id;
      }
    }
  }
  if (failure) {
    rec.outcome = storage::FetchOutcome::kFailed;
    rec.error = *failure;
    rec.etag.reset();
    rec.last_modified.reset();
  }
  rec.finished_at = api::isoFromUnix(nowUnix());
  rec.id = db.with([&](storage::Database& d) { return storage::SourceFetchStore(d).add(rec); });
  if (failure) spdlog::warn("source {}: {} failed: {}", s.name, url, *failure);
  else spdlog::info("source {}: {} {} ({} bytes, {})", s.name, url, storage::fetchOutcomeName(rec.outcome), rec.bytes, tries);
  Json j = {{"fetch_id", rec.id}, {"url", url}, {"outcome", storage::fetchOutcomeName(rec.outcome)},
            {"attempts", rec.attempts}, {"bytes", rec.bytes}};
  j["http_status"] = rec.http_status ? Json(*rec.http_status) : Json(nullptr);
  if (rec.file_id) j["file_id"] = *rec.file_id;
  if (rec.sha256) j["sha256"] = storage::toHex(*rec.sha256);
  if (rec.error) j["error"] = *rec.error;
  return j;
}

void SourceRunner::registerJob(api::JobRegistry& registry) const {
  registry.add("source_fetch", [this](const Json& params, api::JobContext& ctx) -> Json {
    if (!params.is_object() || !params.contains("source") || !params["source"].is_string()) {
      throw Error(ErrorCode::kInvalidArgument, "source_fetch needs {\"source\": NAME}", {.field = "source"});
    }
    return run(*ctx.service().db, params["source"].get<std::string>(),
               [&](double f, const std::string& m) { ctx.progress(f, m); });
  });
}

std::vector<std::int64_t> SourceScheduler::tick(double now_unix) {
  std::vector<std::int64_t> queued;
  for (const api::SourceConfig& s : runner_.sources()) {
    if (!s.enabled) continue;
    auto p = pending_.find(s.name);
    if (p != pending_.end()) {
      const auto job = svc_.db->with([&](storage::Database& d) { return storage::JobStore(d).get(p->second); });
      if (job && (job->status == storage::JobStatus::kQueued || job->status == storage::JobStatus::kRunning)) continue;
      pending_.erase(p);
    }
    const Json st = svc_.db->with([&](storage::Database& d) { return api::sourceStatusJson(d, s, now_unix); });
    double due = now_unix;
    if (st["next_run"].is_string()) due = api::unixFromIso(st["next_run"].get<std::string>()).value_or(now_unix);
    if (auto l = last_queued_.find(s.name); l != last_queued_.end()) due = std::max(due, l->second + s.every_s);
    if (due > now_unix + 0.001) continue;  // next_run is ISO text to the millisecond
    const auto job = svc_.db->with([&](storage::Database& d) {
      return storage::JobStore(d).enqueue("source_fetch", Json{{"source", s.name}}.dump(), "scheduler");
    });
    pending_[s.name] = job.id;
    last_queued_[s.name] = now_unix;
    queued.push_back(job.id);
    spdlog::info("source {}: run queued as job {}", s.name, job.id);
  }
  return queued;
}

void SourceScheduler::start() {
  if (runner_.sources().empty() || thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      lock.unlock();
      try {
        tick(nowUnix());
      } catch (const std::exception& e) {
        spdlog::error("source scheduler: {}", e.what());
      }
      lock.lock();
      cv_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; });
    }
  });
}

void SourceScheduler::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

}  // namespace ogns::server
