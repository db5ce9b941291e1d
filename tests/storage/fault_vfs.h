#pragma once
// A fault-injecting SQLite VFS for tests: wraps the default (unix) VFS and,
// when armed, makes writes fail with SQLITE_FULL once a byte budget is
// spent ("disk full"), or xSync / xRead fail with SQLITE_IOERR_FSYNC /
// SQLITE_IOERR_READ ("I/O error"). Everything else is forwarded unchanged,
// including the WAL shared-memory methods. Portable (no tmpfs or root
// needed), deterministic, and it fails the exact operations SQLite checks.
//
//   ogns::test::FaultVfs::install();          // once; registers "ogns_fault"
//   FaultVfs::state().write_budget = 1 << 20;  // then: SQLITE_FULL after 1 MiB
//   Database::open(path, {.vfs = "ogns_fault"});

#include <sqlite3.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <new>

namespace ogns::test {

class FaultVfs {
 public:
  struct State {
    std::atomic<std::int64_t> write_budget{-1};  // bytes still allowed; -1 = unlimited
    std::atomic<bool> fail_sync{false};
    std::atomic<bool> fail_read{false};
    std::atomic<std::int64_t> written{0};
    std::atomic<int> injected{0};  // faults returned so far
    void clear() {
      write_budget = -1;
      fail_sync = false;
      fail_read = false;
    }
  };

  static State& state() {
    static State s;
    return s;
  }

  static constexpr const char* kName = "ogns_fault";

  static void install() {
    static bool done = [] {
      base() = sqlite3_vfs_find(nullptr);
      sqlite3_vfs& v = vfs();
      v = *base();
      v.zName = kName;
      v.szOsFile = static_cast<int>(sizeof(File)) + base()->szOsFile;
      v.xOpen = &xOpen;
      v.pNext = nullptr;
      sqlite3_vfs_register(&v, 0);
      return true;
    }();
    (void)done;
  }

 private:
  struct File {
    sqlite3_file base;         // our methods
    sqlite3_file* real;        // the wrapped file, allocated right after this struct
  };

  static sqlite3_vfs*& base() {
    static sqlite3_vfs* b = nullptr;
    return b;
  }
  static sqlite3_vfs& vfs() {
    static sqlite3_vfs v;
    return v;
  }
  static sqlite3_io_methods& methods() {
    static sqlite3_io_methods m;
    return m;
  }
  static sqlite3_file* real(sqlite3_file* f) { return reinterpret_cast<File*>(f)->real; }

  static int xOpen(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* f, int flags, int* out_flags) {
    File* w = reinterpret_cast<File*>(f);
    w->real = reinterpret_cast<sqlite3_file*>(reinterpret_cast<char*>(f) + sizeof(File));
    const int rc = base()->xOpen(base(), name, w->real, flags, out_flags);
    if (rc != SQLITE_OK) {
      w->base.pMethods = nullptr;
      return rc;
    }
    static bool methods_ready = [&] {
      sqlite3_io_methods& m = methods();
      m = *w->real->pMethods;
      m.xClose = &xClose;
      m.xRead = &xRead;
      m.xWrite = &xWrite;
      m.xTruncate = [](sqlite3_file* x, sqlite3_int64 size) { return real(x)->pMethods->xTruncate(real(x), size); };
      m.xSync = &xSync;
      m.xFileSize = [](sqlite3_file* x, sqlite3_int64* size) { return real(x)->pMethods->xFileSize(real(x), size); };
      m.xLock = [](sqlite3_file* x, int l) { return real(x)->pMethods->xLock(real(x), l); };
      m.xUnlock = [](sqlite3_file* x, int l) { return real(x)->pMethods->xUnlock(real(x), l); };
      m.xCheckReservedLock = [](sqlite3_file* x, int* r) { return real(x)->pMethods->xCheckReservedLock(real(x), r); };
      m.xFileControl = [](sqlite3_file* x, int op, void* a) { return real(x)->pMethods->xFileControl(real(x), op, a); };
      m.xSectorSize = [](sqlite3_file* x) { return real(x)->pMethods->xSectorSize(real(x)); };
      m.xDeviceCharacteristics = [](sqlite3_file* x) { return real(x)->pMethods->xDeviceCharacteristics(real(x)); };
      m.xShmMap = [](sqlite3_file* x, int pg, int sz, int extend, void volatile** p) {
        return real(x)->pMethods->xShmMap(real(x), pg, sz, extend, p);
      };
      m.xShmLock = [](sqlite3_file* x, int off, int n, int fl) { return real(x)->pMethods->xShmLock(real(x), off, n, fl); };
      m.xShmBarrier = [](sqlite3_file* x) { real(x)->pMethods->xShmBarrier(real(x)); };
      m.xShmUnmap = [](sqlite3_file* x, int del) { return real(x)->pMethods->xShmUnmap(real(x), del); };
      m.xFetch = [](sqlite3_file* x, sqlite3_int64 off, int amt, void** p) {
        return real(x)->pMethods->xFetch(real(x), off, amt, p);
      };
      m.xUnfetch = [](sqlite3_file* x, sqlite3_int64 off, void* p) { return real(x)->pMethods->xUnfetch(real(x), off, p); };
      return true;
    }();
    (void)methods_ready;
    w->base.pMethods = &methods();
    return SQLITE_OK;
  }

  static int xClose(sqlite3_file* f) {
    sqlite3_file* r = real(f);
    const int rc = r->pMethods ? r->pMethods->xClose(r) : SQLITE_OK;
    return rc;
  }

  static int xRead(sqlite3_file* f, void* buf, int amt, sqlite3_int64 off) {
    if (state().fail_read) {
      ++state().injected;
      return SQLITE_IOERR_READ;
    }
    return real(f)->pMethods->xRead(real(f), buf, amt, off);
  }

  static int xWrite(sqlite3_file* f, const void* buf, int amt, sqlite3_int64 off) {
    State& s = state();
    const std::int64_t budget = s.write_budget.load();
    if (budget >= 0) {
      if (amt > budget) {
        s.write_budget = 0;
        ++s.injected;
        return SQLITE_FULL;
      }
      s.write_budget = budget - amt;
    }
    s.written += amt;
    return real(f)->pMethods->xWrite(real(f), buf, amt, off);
  }

  static int xSync(sqlite3_file* f, int flags) {
    if (state().fail_sync) {
      ++state().injected;
      return SQLITE_IOERR_FSYNC;
    }
    return real(f)->pMethods->xSync(real(f), flags);
  }
};

}  // namespace ogns::test
