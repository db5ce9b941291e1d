#!/usr/bin/env bash
# Accuracy of `ogns sps` variants on the real days, every one evaluated by
# `ogns eval` against the truth orbit (raw figures over all epochs; the
# thesis-style 99.95th-percentile cut beside them). Deterministic: one run
# each. Prints the markdown tables of bench/RESULTS.md ("SPS").
#   usage: bench/sps_accuracy.sh [BUILD_DIR]     (from the repository root)
set -euo pipefail
build=${1:-build}
ogns="$build/server/ogns"
data=${OGNS_SHARED_DATA:-../shared/data}
a="$data/grace-a-2007-080" b="$data/grace-b-2010-208" g="$data/ground"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "== machine: $(lscpu | grep 'Model name' | sed 's/ \+/ /g'); commit $(git rev-parse --short HEAD)"

row() {  # row LABEL TRUTH -- sps arguments...
  local label=$1 truth=$2; shift 3
  "$ogns" sps "$@" --out "$tmp/s.csv" --json > "$tmp/s.json"
  "$ogns" eval --json --truth "$truth" --solution "$tmp/s.csv" > "$tmp/e.json"
  /usr/bin/python3 - "$label" "$tmp/s.json" "$tmp/e.json" <<'PY'
import json, sys
s, e = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
q = s["quality"]
v = "%.4f" % e["vel_rmse_mps"] if e["vel_epochs"] else "-"
cut = e["outliers_removed"]["position"]["rmse"]
print(f"| {sys.argv[1]} | {e['epochs']} | {e['pos_rmse_m']:.3f} | {e['pos_p95_m']:.2f} | {e['pos_max_m']:.2f} | "
      f"{e['above_threshold']} | {cut:.3f} | {v} | {q['validated']}/{q['validated_after_exclusion']}/"
      f"{q['unvalidated']}/{q['raim_failed']}/{q['no_solution']} | {s['satellites_excluded']} |")
PY
}
hdr() {
  echo
  echo "$1"
  echo
  echo "| variant | epochs | pos RMSE [m] | p95 | max | > 30 m | RMSE, 99.95 % cut | vel RMSE [m/s] | quality v/x/u/f/n | excluded sat-epochs |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|"
}

A=(--obs "$a/graa0800.07o.gz" --nav "$a/brdc0800.07n.gz")
T="$a/GRAA_07_080.sp3.gz"
hdr "GRACE-A 2007-03-21, broadcast ephemeris, truth GRAA_07_080.sp3 (L09)"
row "thesis (Algorithm 3.2, C1, Euler velocity)" "$T" -- "${A[@]}" --mode thesis
row "best (default): if-p1p2, iono-free smoothing 360, TDCP iono-free" "$T" -- "${A[@]}"
row "c1, no smoothing" "$T" -- "${A[@]}" --observable c1 --smoothing none
row "c1, Hatch 10 epochs" "$T" -- "${A[@]}" --observable c1 --smoothing hatch
row "c1, Hatch 60 epochs" "$T" -- "${A[@]}" --observable c1 --smoothing hatch --window 60
row "c1, divergence-free 360" "$T" -- "${A[@]}" --observable c1 --smoothing divergence-free
row "p1, divergence-free 360" "$T" -- "${A[@]}" --observable p1 --smoothing divergence-free
row "if-p1p2, no smoothing" "$T" -- "${A[@]}" --smoothing none
row "if-p1p2, iono-free 30" "$T" -- "${A[@]}" --window 30
row "if-p1p2, iono-free 100" "$T" -- "${A[@]}" --window 100
row "if-p1p2, iono-free 1000" "$T" -- "${A[@]}" --window 1000
row "if-p1p2, GRAPHIC (C1+L1)/2 as carrier" "$T" -- "${A[@]}" --smoothing graphic
row "if-c1p2, iono-free 360" "$T" -- "${A[@]}" --observable if-c1p2
row "best, equal weights" "$T" -- "${A[@]}" --weighting equal
row "best, sigma floor 0.5 m" "$T" -- "${A[@]}" --sigma-floor 0.5
row "best, sigma floor 2 m" "$T" -- "${A[@]}" --sigma-floor 2
row "best, P_fa 1e-2" "$T" -- "${A[@]}" --pfa 1e-2
row "best, P_fa 1e-5" "$T" -- "${A[@]}" --pfa 1e-5
row "best, no exclusion memory" "$T" -- "${A[@]}" --no-exclusion-memory
row "best, RAIM off" "$T" -- "${A[@]}" --no-raim
row "best, elevation mask 0 deg" "$T" -- "${A[@]}" --elevation-mask 0
row "best, velocity by corrected finite differences" "$T" -- "${A[@]}" --velocity fd
row "best, TDCP on the L1 phase" "$T" -- "${A[@]}" --tdcp-phase l1
row "best, CODE SP3 + 30 s clocks instead of broadcast" "$T" -- --obs "$a/graa0800.07o.gz" --sp3 "$a/cod14193.sp3.gz" --clk "$a/cod14193.clk.gz"

B=(--obs "$b/GRCB2080.10D" --sp3 "$b/COD15941.EPH" "$b/COD15942.EPH" "$b/COD15943.EPH")
hdr "GRACE-B 2010-07-27, CODE SP3 orbits and clocks, truth grcb_truth.csv"
row "best (default)" "$b/grcb_truth.csv" -- "${B[@]}"
row "if-p1p2, no smoothing" "$b/grcb_truth.csv" -- "${B[@]}" --smoothing none
row "c1, divergence-free 360" "$b/grcb_truth.csv" -- "${B[@]}" --observable c1
row "thesis" "$b/grcb_truth.csv" -- "${B[@]}" --mode thesis

echo
echo "ARL1 2015-07-19 01:00-02:00 (arlm200b.15o, 120 epochs, ground): mean and RMS offsets from the references"
echo
echo "| run | fixes | mean offset from PRSolve's weighted average [m] | 3D RMS about the station [m] | mean offset from the station [m] |"
echo "|---|---:|---:|---:|---:|"
arl() {  # arl LABEL sps arguments...
  local label=$1; shift
  "$ogns" sps --obs "$g/arlm200b.15o" "$@" --out "$tmp/a.csv" -q
  /usr/bin/python3 - "$label" "$tmp/a.csv" <<'PY'
import sys, math
rows = [l.split(",") for l in open(sys.argv[2]) if l[0].isdigit()]
p = [(float(r[2]), float(r[3]), float(r[4])) for r in rows if r[2]]
prs = (-740290.5139, -5457071.6954, 3207245.7728)  # PRSolve_Required.exp, weighted average
sta = (-740289.9180, -5457071.7340, 3207245.5420)  # RINEX header APPROX POSITION XYZ
m = [sum(x[k] for x in p) / len(p) for k in range(3)]
off = lambda a, b: math.dist(a, b)
rms = math.sqrt(sum(off(x, sta) ** 2 for x in p) / len(p))
print(f"| {sys.argv[1]} | {len(p)} | {off(m, prs):.3f} | {rms:.3f} | {off(m, sta):.3f} |")
PY
}
arl "SP3 (test_input_sp3_nav_2015_200.sp3), if-p1p2" --sp3 "$g/test_input_sp3_nav_2015_200.sp3" --observable if-p1p2
arl "SP3, if-p1p2, no smoothing (as PRSolve)" --sp3 "$g/test_input_sp3_nav_2015_200.sp3" --observable if-p1p2 --smoothing none
arl "broadcast arlm200a.15n, if-p1p2" --nav "$g/arlm200a.15n" --observable if-p1p2
arl "broadcast arlm200a.15n, c1 + Klobuchar + Saastamoinen" --nav "$g/arlm200a.15n" --observable c1
arl "broadcast arlm200a.15n, c1, no Klobuchar" --nav "$g/arlm200a.15n" --observable c1 --no-klobuchar
arl "broadcast arlm200a.15n, c1, no troposphere" --nav "$g/arlm200a.15n" --observable c1 --no-troposphere
