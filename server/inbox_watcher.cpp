#include "server/inbox_watcher.h"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "api/ingest_pipeline.h"
#include "api/ingest_pipeline_json.h"
#include "core/error.h"

namespace ogns::server {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// dir/name, or dir/name.1, dir/name.2, ... when taken.
fs::path uniqueTarget(const fs::path& dir, const std::string& name) {
  fs::path p = dir / name;
  for (int n = 1; fs::exists(p) || fs::exists(dir / (p.filename().string() + ".error.json")); ++n) {
    p = dir / (name + "." + std::to_string(n));
  }
  return p;
}

void writeFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw Error(ErrorCode::kIo, "cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::int64_t mtimeNs(const struct stat& st) {
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
}

}  // namespace

bool inboxIgnores(const std::string& name) {
  return name.empty() || name[0] == '.' || endsWith(name, ".part") || endsWith(name, ".tmp") ||
         endsWith(name, ".partial") || endsWith(name, ".error.json");
}

InboxWatcher::InboxWatcher(api::DatabaseHandle& db, std::vector<api::InboxConfig> inboxes, api::Metrics* metrics)
    : db_(db), inboxes_(std::move(inboxes)), metrics_(metrics) {
  for (std::size_t i = 0; i < inboxes_.size(); ++i) {
    const std::string key = "inboxes[" + std::to_string(i) + "].path";
    const std::string& p = inboxes_[i].path;
    std::error_code ec;
    if (!fs::is_directory(p, ec)) {
      throw Error(ErrorCode::kInvalidArgument, "configuration: inbox '" + p + "' is not an existing directory", {.field = key});
    }
    if (::access(p.c_str(), R_OK | W_OK | X_OK) != 0) {
      throw Error(ErrorCode::kInvalidArgument,
                  "configuration: inbox '" + p + "' is not readable and writable by this process: " + std::strerror(errno),
                  {.field = key});
    }
    for (const char* sub : {"done", "failed"}) {
      fs::create_directories(fs::path(p) / sub, ec);
      if (ec) {
        throw Error(ErrorCode::kInvalidArgument, "configuration: cannot create " + (fs::path(p) / sub).string() + ": " + ec.message(),
                    {.field = key});
      }
    }
  }
}

InboxWatcher::~InboxWatcher() { stop(); }

void InboxWatcher::start() {
  if (inboxes_.empty() || thread_.joinable()) return;
  inotify_fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (inotify_fd_ < 0) {
    spdlog::warn("inbox: inotify unavailable ({}); rescanning every few seconds only", std::strerror(errno));
  } else {
    for (std::size_t i = 0; i < inboxes_.size(); ++i) {
      const int wd = inotify_add_watch(inotify_fd_, inboxes_[i].path.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE);
      if (wd < 0) spdlog::warn("inbox {}: inotify watch failed ({}); rescans only", inboxes_[i].path, std::strerror(errno));
      else watch_to_inbox_[wd] = i;
    }
  }
  wake_fd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
  for (const auto& b : inboxes_) {
    spdlog::info("inbox {}: watching (satellite {}, complete after {} s stable, rescan every {} s)", b.path,
                 b.satellite.value_or("from the file"), b.stable_s, b.rescan_s);
  }
}

void InboxWatcher::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  const std::uint64_t one = 1;
  if (wake_fd_ >= 0) [[maybe_unused]] auto n = ::write(wake_fd_, &one, sizeof one);
  thread_.join();
  if (inotify_fd_ >= 0) ::close(inotify_fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
  inotify_fd_ = wake_fd_ = -1;
}

bool InboxWatcher::pendingFiles() const { return !seen_.empty(); }

void InboxWatcher::run() {
  double rescan = 3600.0, stable = 3600.0;
  for (const auto& b : inboxes_) {
    rescan = std::min(rescan, b.rescan_s);
    stable = std::min(stable, b.stable_s);
  }
  // Files waiting to become stable are looked at 4 times per stable period
  // (between 50 ms and 1 s); otherwise the next rescan or an event wakes us.
  const double tick = std::clamp(stable / 4.0, 0.05, 1.0);
  while (!stopping_) {
    try {
      scanOnce(Clock::now());
    } catch (const std::exception& e) {
      spdlog::error("inbox scan: {}", e.what());
    }
    const double wait_s = pendingFiles() ? std::min(tick, rescan) : rescan;
    pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {inotify_fd_, POLLIN, 0}};
    const int nfds = inotify_fd_ >= 0 ? 2 : 1;
    const int rc = ::poll(fds, static_cast<nfds_t>(nfds), static_cast<int>(wait_s * 1000.0));
    if (rc > 0 && nfds == 2 && (fds[1].revents & POLLIN)) {
      alignas(inotify_event) char buf[16384];
      for (;;) {
        const ssize_t len = ::read(inotify_fd_, buf, sizeof buf);
        if (len <= 0) break;
        for (char* p = buf; p < buf + len;) {
          const auto* ev = reinterpret_cast<const inotify_event*>(p);
          if ((ev->mask & IN_MOVED_TO) && ev->len > 0) {
            auto it = watch_to_inbox_.find(ev->wd);
            if (it != watch_to_inbox_.end()) {
              std::lock_guard<std::mutex> lock(scan_mutex_);
              Seen& s = seen_[(fs::path(inboxes_[it->second].path) / ev->name).string()];
              s.moved_in = true;
              s.since = Clock::now();
            }
          }
          p += sizeof(inotify_event) + ev->len;
        }
      }
    }
  }
}

std::vector<InboxFileOutcome> InboxWatcher::scanOnce(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(scan_mutex_);
  std::vector<InboxFileOutcome> out;
  const auto wall_now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
  std::map<std::string, Seen> still;
  for (const api::InboxConfig& inbox : inboxes_) {
    std::vector<std::string> names;
    std::error_code ec;
    for (fs::directory_iterator it(inbox.path, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (!inboxIgnores(name)) names.push_back(name);
    }
    if (ec) {
      spdlog::warn("inbox {}: cannot list: {}", inbox.path, ec.message());
      continue;
    }
    std::sort(names.begin(), names.end());
    const auto stable_ns = static_cast<std::int64_t>(inbox.stable_s * 1e9);
    for (const std::string& name : names) {
      if (stopping_ && thread_.joinable()) break;
      const std::string path = (fs::path(inbox.path) / name).string();
      struct stat st {};
      if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
      auto prev = seen_.find(path);
      Seen s;
      s.size = static_cast<std::uintmax_t>(st.st_size);
      s.mtime_ns = mtimeNs(st);
      s.since = now;
      bool complete = false;
      if (prev != seen_.end() && prev->second.size == s.size && prev->second.mtime_ns == s.mtime_ns) {
        s.since = prev->second.since;
        s.moved_in = prev->second.moved_in;
        complete = s.moved_in || now - s.since >= std::chrono::nanoseconds(stable_ns);
      } else if (prev != seen_.end() && prev->second.moved_in && prev->second.mtime_ns == 0) {
        complete = true;  // announced by IN_MOVED_TO before its first stat: renamed in whole
      }
      // A file older than the stable period at the first look (a restart) is complete.
      if (!complete && prev == seen_.end()) complete = wall_now_ns - s.mtime_ns >= stable_ns;
      if (!complete) {
        still[path] = s;
        continue;
      }
      try {
        InboxFileOutcome o = take(inbox, name);
        if (!o.outcome.empty()) out.push_back(std::move(o));
        else still[path] = s;  // left in place (storage failure): try again later
      } catch (const std::exception& e) {
        spdlog::error("inbox {}: {}: {}", inbox.path, name, e.what());
        still[path] = s;
      }
    }
  }
  seen_ = std::move(still);
  return out;
}

InboxFileOutcome InboxWatcher::take(const api::InboxConfig& inbox, const std::string& name) {
  const fs::path dir(inbox.path);
  const std::string path = (dir / name).string();
  InboxFileOutcome o;
  o.inbox = inbox.path;
  o.name = name;
  api::IngestOptions opt;
  opt.satellite = inbox.satellite;
  opt.original_name = name;
  opt.received_by = "inbox:" + inbox.path;
  api::IngestResult r;
  try {
    r = db_.with([&](storage::Database& db) { return api::ingestFile(db, path, opt); });
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kDatabase) {
      spdlog::error("inbox {}: {} left in place, storage failure (retried at the next scan): {}", inbox.path, name, e.what());
      return {};
    }
    if (!fs::exists(path)) return {};  // taken away meanwhile
    r.outcome = api::IngestOutcome::kFailed;
    r.error = e;
  }
  if (metrics_) metrics_->recordIngest(r.file.format.value_or("unknown"), r.outcome != api::IngestOutcome::kFailed);
  o.outcome = api::ingestOutcomeName(r.outcome);
  if (r.outcome != api::IngestOutcome::kFailed) {
    const fs::path target = uniqueTarget(dir / "done", name);
    fs::rename(path, target);
    o.moved_to = target.string();
    o.file_id = r.file.id;
    spdlog::info("inbox {}: {} {} as file {} -> {}", inbox.path, name, o.outcome, r.file.id, target.string());
  } else {
    const fs::path target = uniqueTarget(dir / "failed", name);
    nlohmann::json side = api::toJson(r);
    side["inbox"] = inbox.path;
    side["name"] = name;
    if (r.error) {
      side["error"] = {{"code", errorCodeName(r.error->code())},
                       {"message", r.error->message()},
                       {"where", r.error->what()}};
      o.error = r.error->what();
    }
    // The sidecar first: a crash between the two leaves the file in the
    // inbox (taken again, the sidecar rewritten), never a failed file without its error.
    writeFileAtomically(target.string() + ".error.json", side.dump(2) + "\n");
    fs::rename(path, target);
    o.moved_to = target.string();
    if (r.file.id) o.file_id = r.file.id;
    spdlog::warn("inbox {}: {} failed -> {}: {}", inbox.path, name, target.string(), o.error);
  }
  ++taken_;
  return o;
}

}  // namespace ogns::server
