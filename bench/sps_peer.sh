#!/usr/bin/env bash
# Side by side with RTKLIB on the GRACE-A day (2007-03-21), same session,
# same (uncompressed) files: whole processes, read + solve + write, timed by
# hyperfine (medians of repeated runs; the machine is shared), then both
# solutions evaluated by the same `ogns eval` against the JPL truth orbit.
#   usage: RUNS=15 bench/sps_peer.sh [BUILD_DIR]     (from the repository root)
# Peers: rnx2rtkp (Debian rtklib 2.4.3) single point, broadcast, troposphere
# off, mask 0, GPS only, as ../shared/tools/rtklib-spp.sh: "l1" = C/A only,
# "iflc" = P1/P2 iono-free. ogns: `ogns sps` defaults (best mode: P1/P2
# iono-free smoothed with the iono-free phase, RAIM/FDE, TDCP velocity).
set -euo pipefail
build=${1:-build}
ogns="$build/server/ogns"
runs=${RUNS:-10}
data=${OGNS_SHARED_DATA:-../shared/data}
d="$data/grace-a-2007-080"
command -v hyperfine >/dev/null || { echo "hyperfine missing: apt-get install -y hyperfine" >&2; exit 2; }
command -v rnx2rtkp >/dev/null || { echo "rnx2rtkp missing: apt-get install -y rtklib" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
zcat "$d/graa0800.07o.gz" > "$tmp/graa0800.07o"
zcat "$d/brdc0800.07n.gz" > "$tmp/brdc0800.07n"
conf() {  # conf FILE FREQ IONO
  cat > "$1" <<CONF
pos1-posmode       =single
pos1-frequency     =$2
pos1-soltype       =forward
pos1-elmask        =0
pos1-ionoopt       =$3
pos1-tropopt       =off
pos1-sateph        =brdc
pos1-navsys        =1
out-solformat      =xyz
out-timesys        =gpst
out-timeform       =tow
out-timendec       =6
CONF
}
conf "$tmp/l1.conf" l1 off
conf "$tmp/iflc.conf" l1+l2 dual-freq
echo "== machine: $(lscpu | grep 'Model name' | sed 's/ \+/ /g'); commit $(git rev-parse --short HEAD); load $(cut -d' ' -f1-3 /proc/loadavg)"
hyperfine -N --warmup 2 --runs "$runs" --export-json "$tmp/h.json" \
  -n ogns-sps "$ogns sps --obs $tmp/graa0800.07o --nav $tmp/brdc0800.07n --out $tmp/ogns.csv -q" \
  -n rtklib-l1 "rnx2rtkp -k $tmp/l1.conf -o $tmp/rtk_l1.pos $tmp/graa0800.07o $tmp/brdc0800.07n" \
  -n rtklib-iflc "rnx2rtkp -k $tmp/iflc.conf -o $tmp/rtk_iflc.pos $tmp/graa0800.07o $tmp/brdc0800.07n"
/usr/bin/python3 - "$tmp/h.json" <<'PY'
import json, sys, statistics
r = {x["command"]: x for x in json.load(open(sys.argv[1]))["results"]}
print("\n| command | median wall | mean user CPU | runs |\n|---|---:|---:|---:|")
for k, x in r.items():
    print(f"| {k} | {statistics.median(x['times'])*1e3:.1f} ms | {x['user']*1e3:.1f} ms | {len(x['times'])} |")
o = statistics.median(r["ogns-sps"]["times"])
for k in ("rtklib-l1", "rtklib-iflc"):
    print(f"speed-up vs {k}: {statistics.median(r[k]['times'])/o:.1f}x wall (median), {r[k]['user']/r['ogns-sps']['user']:.1f}x user CPU")
PY
echo
echo "| solution | epochs | pos RMSE [m] | mean | p95 | max | > 30 m | vel RMSE [m/s] |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for s in ogns.csv rtk_l1.pos rtk_iflc.pos; do
  "$ogns" eval --json --truth "$d/GRAA_07_080.sp3.gz" --solution "$tmp/$s" | /usr/bin/python3 -c "
import json, sys; j = json.load(sys.stdin)
v = '%.4f' % j['vel_rmse_mps'] if j['vel_epochs'] else '-'
print('| $s | %d | %.3f | %.3f | %.3f | %.2f | %d | %s |' % (j['epochs'], j['pos_rmse_m'], j['pos_mean_m'], j['pos_p95_m'], j['pos_max_m'], j['above_threshold'], v))"
done
