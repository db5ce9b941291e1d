#!/usr/bin/python3
"""Peer for ogns's exact flyby search: Skyfield's EarthSatellite.find_events.

Debian python3-skyfield (1.45) with Debian python3-sgp4 (pure Python: its
sgp4.api.accelerated is False), run offline: the timescale is
load.timescale(builtin=True) (Skyfield's bundled leap seconds and UT1 table).

Selects the first N near-Earth satellites of a TLE file (mean motion above
11.25 rev/day, i.e. periods below 128 min, that SGP4 initialises without
error), searches each for passes over one site, and prints a JSON summary
(satellite-days, CPU and wall seconds, ms per satellite-day, events, the
UT1-UTC Skyfield used) on stdout. With --events FILE it also writes every
event as CSV: norad,event,seconds_since_start,refined_seconds (event 0 rise,
1 culmination, 2 set; seconds on the TT scale since --start).

find_events refines its events to half a second, but its own altitude at a
reported rise or set can be off the horizon by a tenth of a degree (seen on
this catalog: a set reported 5 s after the moment its own altitude crosses
zero). With --refine, each rise/set is re-found by bisection to 0.5 ms on
Skyfield's own altitude, (satellite - site).at(t).altaz(), in a +/-20 s
bracket around the reported time (refined_seconds; empty when there is no
sign change there), outside the timed section. Skyfield's geometry is then
compared with ogns's, not its root finder.

Run from the repository root, e.g.
  /usr/bin/python3 bench/flyby_skyfield_peer.py /usr/share/rtklib/TLE_20201201txt.txt \
      --sats 200 --lat 44.6488 --lon -63.5752 --start 2020-12-01T00:00:00 --days 4
"""

import argparse
import json
import sys
import time


def main():
    p = argparse.ArgumentParser()
    p.add_argument("tle")
    p.add_argument("--sats", type=int, default=200)
    p.add_argument("--lat", type=float, required=True)
    p.add_argument("--lon", type=float, required=True)
    p.add_argument("--start", required=True, help="UTC, YYYY-MM-DDThh:mm:ss")
    p.add_argument("--days", type=float, default=1.0)
    p.add_argument("--mask", type=float, default=0.0)
    p.add_argument("--events", help="write the events to this CSV file")
    p.add_argument("--refine", action="store_true", help="re-find rise/set on Skyfield's altitude (untimed)")
    a = p.parse_args()

    from sgp4.api import Satrec, accelerated
    from skyfield.api import EarthSatellite, load, wgs84

    ts = load.timescale(builtin=True)
    lines = [l.rstrip("\n") for l in open(a.tle)]
    sats = []
    i = 0
    while i < len(lines) and len(sats) < a.sats:
        if lines[i].startswith("1 ") and i + 1 < len(lines) and lines[i + 1].startswith("2 "):
            l1, l2 = lines[i], lines[i + 1]
            rec = Satrec.twoline2rv(l1, l2)
            i += 2
            if rec.error != 0 or rec.no_kozai * 1440.0 / (2 * 3.141592653589793) <= 11.25:
                continue
            sats.append(EarthSatellite(l1, l2, None, ts))
        else:
            i += 1
    y, mo, d = (int(x) for x in a.start[:10].split("-"))
    hh, mm, ss = (float(x) for x in a.start[11:19].split(":"))
    t0 = ts.utc(y, mo, d, hh, mm, ss)
    t1 = ts.tt_jd(t0.tt + a.days)
    site = wgs84.latlon(a.lat, a.lon)

    rows = []
    cpu0, wall0 = time.process_time(), time.perf_counter()
    found = []
    for s in sats:
        t, ev = s.find_events(site, t0, t1, altitude_degrees=a.mask)
        found.append((s, t, ev))
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0

    def altitude(s, sec):
        return (s - site).at(ts.tt_jd(t0.tt + sec / 86400.0)).altaz()[0].degrees - a.mask

    def refine(s, sec):
        lo, hi = sec - 20.0, sec + 20.0
        glo, ghi = altitude(s, lo), altitude(s, hi)
        if (glo > 0) == (ghi > 0):
            return None
        while hi - lo > 5e-4:
            mid = 0.5 * (lo + hi)
            gm = altitude(s, mid)
            if (gm > 0) == (glo > 0):
                lo, glo = mid, gm
            else:
                hi = mid
        return 0.5 * (lo + hi)

    for s, t, ev in found:
        for ti, e in zip(t.tt, ev):
            sec = (ti - t0.tt) * 86400.0
            r = refine(s, sec) if a.refine and e != 1 else None
            rows.append((s.model.satnum, int(e), sec, r))

    if a.events:
        with open(a.events, "w") as f:
            f.write("norad,event,seconds_since_start,refined_seconds\n")
            for n, e, sec, r in rows:
                f.write("%d,%d,%.6f,%s\n" % (n, e, sec, "" if r is None else "%.6f" % r))
    sat_days = len(sats) * a.days
    json.dump({
        "peer": "skyfield %s find_events, python3-sgp4 accelerated=%s" % (__import__("skyfield").__version__,
                                                                        accelerated),
        "satellites": [s.model.satnum for s in sats],
        "satellite_days": sat_days,
        "cpu_s": cpu,
        "wall_s": wall,
        "cpu_ms_per_satellite_day": 1e3 * cpu / sat_days if sat_days else 0.0,
        "wall_ms_per_satellite_day": 1e3 * wall / sat_days if sat_days else 0.0,
        "events": len(rows),
        "rises": sum(1 for r in rows if r[1] == 0),
        "dut1_s": float(t0.dut1),
    }, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
