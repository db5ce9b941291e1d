#!/usr/bin/env bash
# Thesis Tables 13/14 (RDEKF sensitivity to the measurement interval) on our
# data, by one command: `bash bench/rdekf_sweep.sh` (after `make build`).
#
# Writes, next to this script:
#   rdekf_sweep_<set>_<span>.csv   one row per model and interval (ogns rdekf-sweep --csv)
#   rdekf_sweep_<set>_<span>.md    the markdown tables with the thesis's columns
# for
#   thesis : the thesis's measurement set-up (raw L1 C/A, no antenna offset)
#   ours   : P1/P2 ionosphere-free, carrier-smoothed 300 s while the receiver
#            tracks, GPS antenna 0.45 m above the centre of mass
# on GRACE-A 2007-03-21 over the whole day and over the first 3 h (the
# thesis's span), and `ours` on GRACE-B 2010-07-27 over the whole day.
# Models: TB, TBJ2 (thesis) and our best (JGM-3 20x20 + Sun/Moon).
# Initial condition of every run: SPS position + carrier-phase velocity of
# the first epochs (`--ic sps-tdcp`, the rdekf-sweep default).
# About 6 minutes of CPU on one core; OGNS_SWEEP_THREADS=2 halves the wall time.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
ogns="${OGNS_BIN:-$root/build/server/ogns}"
cd "$root"  # relative paths in the markdown
data="${OGNS_SHARED_DATA:-../shared/data}"
threads="${OGNS_SWEEP_THREADS:-1}"
[ -x "$ogns" ] || { echo "build first: make build (no $ogns)" >&2; exit 1; }
A="$data/grace-a-2007-080"
B="$data/grace-b-2010-208"
ours=(--observable if-p1p2 --carrier-smoothing 300 --antenna-up 0.45)
thesis=(--thesis)  # raw C1, no antenna offset, no carrier smoothing (core/orbit/rdekf_recommended.h)

sweep() {  # name title args...
  local name="$1" title="$2"
  shift 2
  echo "== $name" >&2
  "$ogns" rdekf-sweep --models tb,tbj2,best --threads "$threads" --title "$title" \
    --csv "$here/rdekf_sweep_$name.csv" --markdown "$here/rdekf_sweep_$name.md" "$@"
}

gracea=(--obs "$A/graa0800.07o.gz" --nav "$A/brdc0800.07n.gz" --truth "$A/GRAA_07_080.sp3.gz")
graceb=(--obs "$B/GRCB2080.10D" --sp3 "$B/COD15941.EPH" --sp3 "$B/COD15942.EPH" --sp3 "$B/COD15943.EPH"
        --truth "$B/grcb_truth.csv")

sweep grace_a_thesis_day "GRACE-A 2007-03-21, whole day, thesis measurement set-up (raw C1)" "${gracea[@]}" "${thesis[@]}"
sweep grace_a_thesis_3h "GRACE-A 2007-03-21, first 3 h, thesis measurement set-up (raw C1)" "${gracea[@]}" "${thesis[@]}" --span 3
sweep grace_a_ours_day "GRACE-A 2007-03-21, whole day, iono-free carrier-smoothed" "${gracea[@]}" "${ours[@]}"
sweep grace_a_ours_3h "GRACE-A 2007-03-21, first 3 h, iono-free carrier-smoothed" "${gracea[@]}" "${ours[@]}" --span 3
sweep grace_b_ours_day "GRACE-B 2010-07-27, whole day, iono-free carrier-smoothed (SP3 ephemeris)" "${graceb[@]}" "${ours[@]}"
echo "written: $here/rdekf_sweep_*.{csv,md}" >&2
