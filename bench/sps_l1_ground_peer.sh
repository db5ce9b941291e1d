#!/usr/bin/env bash
# Single-frequency (C1 only) ground SPS side by side with RTKLIB's L1
# single-point solution on the same files (issue 19 item 3): ARL1
# (arlm200b.15o with arlm200a.15n, see bench/RESULTS.md "SPS") and GSI 0759
# (07590920.05o/.05n). Both with the broadcast Klobuchar ionosphere, the
# Saastamoinen troposphere, a 10 deg elevation mask and elevation-dependent
# weights (ogns sps defaults on the ground; RTKLIB: the settings of
# ../shared/tools/rtklib-spp.sh with pos1-ionoopt=brdc, pos1-tropopt=saas,
# pos1-elmask=10 and its default sigma^2 = a^2 + b^2/sin^2 e weights).
# Figure: 3D RMS about the RINEX header's APPROX POSITION XYZ over every
# epoch with a solution. Prints a markdown table.
#   usage: bench/sps_l1_ground_peer.sh [BUILD_DIR]      (from the repository root)
set -euo pipefail
build=${1:-build}
ogns="$build/server/ogns"
g=${OGNS_SHARED_DATA:-../shared/data}/ground
command -v rnx2rtkp >/dev/null || { echo "rnx2rtkp missing: apt-get install -y rtklib" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "== machine: $(lscpu | grep 'Model name' | sed 's/ \+/ /g'); commit $(git rev-parse --short HEAD)"
cat > "$tmp/spp.conf" <<CONF
pos1-posmode       =single
pos1-frequency     =l1
pos1-soltype       =forward
pos1-elmask        =10
pos1-ionoopt       =brdc
pos1-tropopt       =saas
pos1-sateph        =brdc
pos1-navsys        =1
out-solformat      =xyz
out-timesys        =gpst
out-timeform       =tow
out-timendec       =6
CONF
# C1-only copies of the observation files for RTKLIB (so that it cannot use
# P1 or the second frequency): the other types blanked.
c1only() {  # c1only IN OUT
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys
src, dst = sys.argv[1], sys.argv[2]
lines = open(src).read().splitlines()
out, types, i = [], [], 0
while True:
    l = lines[i]; out.append(l); i += 1
    if "# / TYPES OF OBSERV" in l:
        if not types:
            n = int(l[:6]); types = l[6:60].split()
        else:
            types += l[6:60].split()
    if "END OF HEADER" in l:
        break
keep = types.index("C1")
per_line = 5
rows = (len(types) + per_line - 1) // per_line
while i < len(lines):
    l = lines[i]; out.append(l); i += 1
    flag = int(l[26:29]) if len(l) > 28 and l[26:29].strip() else 0
    nsat = int(l[29:32])
    if flag > 1:  # event records: copy their lines
        for _ in range(nsat): out.append(lines[i]); i += 1
        continue
    more = (nsat - 1) // 12
    for _ in range(more): out.append(lines[i]); i += 1
    for _ in range(nsat):
        vals = []
        for r in range(rows):
            t = lines[i].ljust(80); i += 1
            vals += [t[k * 16:(k + 1) * 16] for k in range(per_line)]
        vals = [v if j == keep else " " * 16 for j, v in enumerate(vals[:len(types)])]
        for r in range(rows):
            out.append("".join(vals[r * per_line:(r + 1) * per_line]).rstrip())
open(dst, "w").write("\n".join(out) + "\n")
PY
}
rms() {  # rms FILE(ogns csv | rtklib pos) X Y Z KIND
  /usr/bin/python3 - "$@" <<'PY'
import sys, math
f, x, y, z, kind = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
p = []
for l in open(f):
    if kind == "ogns":
        if not l[0].isdigit(): continue
        r = l.split(",")
        if r[2]: p.append((float(r[2]), float(r[3]), float(r[4])))
    else:
        if l.startswith("%"): continue
        r = l.split()
        p.append((float(r[2]), float(r[3]), float(r[4])))
d = [math.dist(q, (x, y, z)) for q in p]
print(f"{len(p)} {math.sqrt(sum(v * v for v in d) / len(d)):.3f}")
PY
}
echo
echo "| station, file | ogns sps --observable c1: fixes, 3D RMS [m] | RTKLIB rnx2rtkp L1: fixes, 3D RMS [m] |"
echo "|---|---:|---:|"
run() {  # run LABEL OBS NAV X Y Z
  local label=$1 obs=$2 nav=$3 x=$4 y=$5 z=$6
  "$ogns" sps --obs "$obs" --nav "$nav" --observable c1 --out "$tmp/o.csv" -q
  c1only "$obs" "$tmp/c1.obs"
  rnx2rtkp -k "$tmp/spp.conf" -o "$tmp/r.pos" "$tmp/c1.obs" "$nav" 2>/dev/null
  read -r on orms < <(rms "$tmp/o.csv" "$x" "$y" "$z" ogns)
  read -r rn rrms < <(rms "$tmp/r.pos" "$x" "$y" "$z" rtklib)
  echo "| $label | $on, **$orms** | $rn, $rrms |"
}
run "ARL1 2015-07-19 01-02 h, arlm200b.15o + arlm200a.15n" "$g/arlm200b.15o" "$g/arlm200a.15n" \
  -740289.9180 -5457071.7340 3207245.5420
run "ARL1 2015-07-19 00-01 h, arlm200a.15o + arlm200a.15n" "$g/arlm200a.15o" "$g/arlm200a.15n" \
  -740289.9180 -5457071.7340 3207245.5420
run "GSI 0759 2005-04-02 00-01 h, 07590920.05o + .05n" "$g/07590920.05o" "$g/07590920.05n" \
  -3976219.5082 3382372.5671 3652512.9849
