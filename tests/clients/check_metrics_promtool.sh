#!/usr/bin/env bash
# Issue 19 item 8: a real Prometheus client accepts GET /metrics. Starts
# `ogns serve` on a fresh database, makes requests that fill every family
# (HTTP counters and histograms, the response cache's hits, misses and stale
# recomputations, a job count, an ingest), then runs `promtool check metrics`
# on the scraped text: it must print nothing (no lint problem) and exit 0.
#   tests/clients/check_metrics_promtool.sh SOURCE_DIR OGNS_BINARY
# Skips (exit 77) only when promtool (Debian `prometheus`, in
# deploy/install-deps.sh) or curl is missing.
set -euo pipefail
src=$1
command -v promtool >/dev/null || { echo "SKIP: promtool missing (Debian package prometheus; deploy/install-deps.sh installs it)"; exit 77; }
command -v curl >/dev/null || { echo "SKIP: curl missing (deploy/install-deps.sh installs it)"; exit 77; }
# A scheduled source (issue 20) so the ogns_source_* families are scraped
# too: not scheduled (enabled false), run once by hand against a closed
# loopback port, so it fails fast with no outside network.
cfg=$(mktemp /tmp/ogns_prom_cfg.XXXX.jsonc)
printf '{"sources": [{"name": "closed-port", "url": "http://127.0.0.1:9/brdc{ddd}0.{yy}n.gz", "enabled": false, "retries": 0, "connect_timeout_s": 2}]}\n' >"$cfg"
export OGNS_CONFIG=$cfg
. "$src/tests/clients/daemon.sh" "$2"
rm -f "$cfg"
auth=(-H "Authorization: Bearer $token")
job=$(curl -sf "${auth[@]}" -X POST "$base/v1/sources/closed-port/run" | sed -n 's/.*"job":{[^}]*"id":\([0-9]*\).*/\1/p')
for _ in $(seq 50); do
  curl -sf "${auth[@]}" "$base/v1/jobs/$job" | grep -q '"status":"\(succeeded\|failed\)"' && break
  sleep 0.1
done

# Traffic: cacheable GETs twice (miss, hit), a write in between (stale), a 404
# and an ingest that fails (an ingest counter with outcome=error).
curl -sf "${auth[@]}" "$base/v1/satellites" >/dev/null
curl -sf "${auth[@]}" "$base/v1/satellites" >/dev/null
curl -sf "${auth[@]}" -X POST -H 'Content-Type: application/json' \
  -d '{"name":"PROM-1","norad_id":99001}' "$base/v1/satellites" >/dev/null || true
curl -sf "${auth[@]}" "$base/v1/satellites" >/dev/null
curl -s "${auth[@]}" "$base/v1/no-such-route" >/dev/null
printf 'not a known format\n' >"$work/junk.txt"
curl -s "${auth[@]}" -X POST --data-binary @"$work/junk.txt" "$base/v1/files?name=junk.txt" >/dev/null || true

curl -sf "${auth[@]}" "$base/metrics" -o "$work/metrics.txt"
for family in ogns_http_requests_total ogns_http_request_duration_seconds ogns_response_cache_requests_total ogns_source_up; do
  grep -q "^# TYPE $family " "$work/metrics.txt" || { echo "FAIL: /metrics has no family $family"; cat "$work/metrics.txt"; exit 1; }
done
if ! out=$(promtool check metrics <"$work/metrics.txt" 2>&1); then
  echo "FAIL: promtool check metrics rejects /metrics:"; echo "$out"; exit 1
fi
if [ -n "$out" ]; then
  echo "FAIL: promtool check metrics reports problems in /metrics:"; echo "$out"; exit 1
fi
echo "promtool check metrics: /metrics clean ($(grep -c '^# TYPE' "$work/metrics.txt") families, $(grep -vc '^#' "$work/metrics.txt") samples; $(promtool --version 2>&1 | head -1))"
