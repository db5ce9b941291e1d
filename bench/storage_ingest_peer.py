#!/usr/bin/python3
"""Peer for BM_IngestTleCatalog (bench/storage_ingest_bench.cpp): the same
20,348-TLE catalog parsed by python-sgp4 (Debian python3-sgp4, Satrec.twoline2rv)
and inserted with Python's sqlite3 into a table with the same columns, one
transaction, WAL and synchronous=FULL, the unique (norad_id, epoch) index.
No hashing and no archive (ogns does both), so this is a lower bound for a
Python implementation. Prints the median of N runs (default 5) in ms.

  /usr/bin/python3 bench/storage_ingest_peer.py [runs]
"""
import os
import sqlite3
import statistics
import sys
import tempfile
import time

from sgp4.api import Satrec

CATALOG = "/usr/share/rtklib/TLE_20201201txt.txt"


def run_once(lines):
    fd, path = tempfile.mkstemp(suffix=".db")
    os.close(fd)
    os.remove(path)
    t0 = time.perf_counter()
    db = sqlite3.connect(path, isolation_level=None)
    db.execute("PRAGMA journal_mode=WAL")
    db.execute("PRAGMA synchronous=FULL")
    db.execute("CREATE TABLE element_sets (id INTEGER PRIMARY KEY, norad_id INTEGER NOT NULL, epoch_jd REAL,"
               " epoch_frac REAL, name TEXT, n REAL, e REAL, i REAL, raan REAL, argp REAL, m REAL, bstar REAL,"
               " ndot REAL, nddot REAL, line1 TEXT, line2 TEXT)")
    db.execute("CREATE UNIQUE INDEX by_object_epoch ON element_sets(norad_id, epoch_jd, epoch_frac)")
    rows = []
    name = ""
    it = iter(lines)
    for line in it:
        if line.startswith("1 "):
            l1, l2 = line, next(it)
            s = Satrec.twoline2rv(l1, l2)
            rows.append((s.satnum, s.jdsatepoch, s.jdsatepochF, name, s.no_kozai, s.ecco, s.inclo, s.nodeo, s.argpo,
                         s.mo, s.bstar, s.ndot, s.nddot, l1, l2))
        else:
            name = line.strip()
    db.execute("BEGIN IMMEDIATE")
    db.executemany("INSERT OR IGNORE INTO element_sets(norad_id, epoch_jd, epoch_frac, name, n, e, i, raan, argp, m,"
                   " bstar, ndot, nddot, line1, line2) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)", rows)
    db.execute("COMMIT")
    db.close()
    ms = (time.perf_counter() - t0) * 1e3
    for ext in ("", "-wal", "-shm"):
        if os.path.exists(path + ext):
            os.remove(path + ext)
    return ms, len(rows)


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    with open(CATALOG) as f:
        lines = [l.rstrip("\n") for l in f if l.strip()]
    times = []
    n = 0
    for _ in range(runs):
        ms, n = run_once(lines)
        times.append(ms)
    print(f"python-sgp4 + sqlite3: {n} sets, median {statistics.median(times):.0f} ms over {runs} runs "
          f"(min {min(times):.0f}, max {max(times):.0f})")


if __name__ == "__main__":
    main()
