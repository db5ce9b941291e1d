#!/usr/bin/env bash
# Loopback load test of the daemon with wrk (Debian package wrk), issue 7:
# GET throughput and latency on the read routes operators poll (flybys,
# schedules, ...), memory of the daemon before/after, and a 6 MB upload of
# the GRACE-A observation file while the reads continue.
#
#   bench/api_load.sh [BUILD_DIR] [DURATION_S] [PATH ...]
#
# Defaults: build, 60 s, the paths in DEFAULT_PATHS below. Needs the demo
# data loaded by the script itself (a satellite, targets, a TLE, and what the
# routes need) in a fresh database under a temp directory. Prints one line
# per path: requests/s, p50/p99 latency, errors, RSS before/after.
#
# Environment:
#   COLD=1      every request misses the response cache: the start= and
#               end= times of a path (which must end in T06:00:00Z) move
#               by the same whole number of seconds per request, 0..2 h,
#               each wrk thread its own 3,600 offsets (more than the cache's
#               1,024 entries), so each answer is computed over a window of
#               the same length. Other paths are skipped.
#   OGNS_BIN    the binary to run instead of BUILD_DIR/server/ogns (a
#               before/after comparison in one session).
#   SERVE_ARGS  extra flags for `ogns serve` (e.g. --read-connections 0).
#   UPLOAD=0    skip the reads-during-upload phase.
#   WRK_THREADS, WRK_CONNECTIONS  wrk's -t and -c (default 2 and 32).
set -euo pipefail
build=${1:-build}
duration=${2:-60}
shift $(( $# > 2 ? 2 : $# )) || true
ogns=$(realpath "${OGNS_BIN:-$build/server/ogns}")
root=$(cd "$(dirname "$0")/.." && pwd)
data=$root/../shared/data
work=$(mktemp -d /tmp/ogns_load.XXXX)
pid=
trap '[ -n "$pid" ] && kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true; rm -rf "$work"' EXIT
command -v wrk >/dev/null || { echo "wrk missing: sudo apt-get install wrk (or deploy/install-deps.sh)"; exit 2; }

db=$work/ogns.db
"$ogns" db --db "$db" migrate >/dev/null
admin=$("$ogns" token --db "$db" create --role admin --name load | grep -o 'ogns_[A-Za-z0-9_-]*' | head -1)
port=$(( 20000 + RANDOM % 20000 ))
"$ogns" serve --db "$db" --port "$port" --threads 2 --workers 1 --log-level warn ${SERVE_ARGS:-} >"$work/serve.log" 2>&1 &
pid=$!
base=http://127.0.0.1:$port
for _ in $(seq 50); do curl -sf "$base/v1/health" >/dev/null && break; sleep 0.1; done
auth=(-H "Authorization: Bearer $admin" -H 'Content-Type: application/json')

# Seed: GRACE-A, the thesis's three targets, and the day's data when present.
curl -sf "${auth[@]}" -d '{"name":"GRACE-A","norad_id":27391}' "$base/v1/satellites" >/dev/null
for t in '{"name":"Halifax","lat_deg":44.6488,"lon_deg":-63.5752}' \
         '{"name":"Rio de Janeiro","lat_deg":-22.9068,"lon_deg":-43.1729}' \
         '{"name":"Mumbai","lat_deg":19.0760,"lon_deg":72.8777}'; do
  curl -sf "${auth[@]}" -d "$t" "$base/v1/targets" >/dev/null
done
if [ -f "$root/bench/api_load_seed.sh" ]; then . "$root/bench/api_load_seed.sh"; fi

if [ $# -gt 0 ]; then paths=("$@"); else paths=(${DEFAULT_PATHS:-/v1/health /v1/targets /v1/satellites/1}); fi
cat >"$work/auth.lua" <<LUA
wrk.headers["Authorization"] = "Bearer $admin"
done = function(summary, latency, requests)
  io.write(string.format("RESULT %.1f %.3f %.3f %.3f %d %d\n", summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout + summary.errors.status,
    summary.requests))
end
LUA
script=$work/auth.lua
if [ "${COLD:-0}" = 1 ]; then
  script=$work/cold.lua
  cp "$work/auth.lua" "$script"
  cat >>"$script" <<'LUA'
-- start= and end= moved by k s (same window length): every request misses the cache.
local threads = 0
setup = function(thread) thread:set("first", threads * 3600); threads = threads + 1 end
local k = nil
request = function()
  if k == nil then k = 0 end
  k = (k + 1) % 3600
  local s = k + (first or 0)
  local hms = string.format("T%02d:%02d:%02dZ", 6 + math.floor(s / 3600), math.floor(s / 60) % 60, s % 60)
  local p = string.gsub(wrk.path, "(=%d%d%d%d%-%d%d%-%d%d)T06:00:00Z", "%1" .. hms)
  return wrk.format(nil, p)
end
LUA
fi
rss() { awk '/VmRSS/ {print $2}' /proc/$pid/status; }
printf '%-48s %10s %8s %8s %8s %7s %9s %9s\n' path req/s p50_ms p99_ms max_ms errors rss0_kB rss1_kB
for p in "${paths[@]}"; do
  code=$(curl -s -o /dev/null -w '%{http_code}' -H "Authorization: Bearer $admin" "$base$p")
  [ "$code" = 200 ] || { echo "$p answers $code, not 200: fix the seed or the path"; exit 1; }
  if [ "${COLD:-0}" = 1 ] && ! grep -q 'start=[0-9-]*T06:00:00Z.*end=[0-9-]*T06:00:00Z' <<<"$p"; then echo "$p: no start=/end= at T06:00:00Z to vary, skipped (COLD=1)"; continue; fi
  r0=$(rss)
  line=$(wrk -t${WRK_THREADS:-2} -c${WRK_CONNECTIONS:-32} -d"${duration}s" --latency -s "$script" "$base$p" | grep '^RESULT')
  r1=$(rss)
  read -r _ rps p50 p99 mx err n <<<"$line"
  printf '%-48s %10s %8s %8s %8s %7s %9s %9s\n' "$p" "$rps" "$p50" "$p99" "$mx" "$err" "$r0" "$r1"
done

# Reads (cached, as a console polls) while a 6 MB observation file is uploaded.
obs=$data/grace-a-2007-080/graa0800.07o
if [ -f "$obs.gz" ] && [ "${UPLOAD:-1}" = 1 ]; then
  gunzip -c "$obs.gz" >"$work/graa0800.07o"
  p=${paths[0]}
  ( sleep 2; t0=$(date +%s.%N)
    code=$(curl -s -o "$work/upload.json" -w '%{http_code}' -H "Authorization: Bearer $admin" \
      --data-binary @"$work/graa0800.07o" "$base/v1/files?name=graa0800.07o&satellite=GRACE-A")
    echo "upload of $(stat -c %s "$work/graa0800.07o") bytes answered $code in $(echo "$(date +%s.%N) - $t0" | bc) s" \
      >"$work/upload.txt" ) &
  up=$!
  line=$(wrk -t2 -c32 -d10s --latency -s "$work/auth.lua" "$base$p" | grep '^RESULT')
  wait $up
  read -r _ rps p50 p99 mx err n <<<"$line"
  printf '%-48s %10s %8s %8s %8s %7s   (10 s, during the upload)\n' "$p" "$rps" "$p50" "$p99" "$mx" "$err"
  cat "$work/upload.txt"
fi
