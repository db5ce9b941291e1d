#!/usr/bin/env bash
# Issue 8: the README's curl commands work as written against a started
# daemon. Starts `ogns serve --demo` (what `make run` does) on a fresh
# database in a temp directory and a free loopback port, then runs every line
# of the README's API tour (the ```sh block between <!-- tour:begin --> and
# <!-- tour:end -->) in order, in one bash shell: `export` lines set OGNS and
# TOKEN, every `curl` line must exit 0 (the tour uses `curl -sf`, so an HTTP
# error fails) and print something. The only rewriting: the README's
# 127.0.0.1:8080 becomes the test's port and var/demo/token the test's token
# file.
#   tests/readme/readme_curl_tour.sh SOURCE_DIR OGNS_BINARY
# Over HTTPS (issue 18, tests/security/https_checks.sh tour): the environment
#   TOUR_SCHEME=https             the README's http:// becomes https://
#   TOUR_CURL_FLAGS="--cacert F"  added to every curl of the tour and of the start-up wait
#   TOUR_SERVE_ARGS="--tls-cert F --tls-key K"   added to `ogns serve`
set -euo pipefail
src=$1
ogns=$2
scheme=${TOUR_SCHEME:-http}
read -r -a curl_flags <<<"${TOUR_CURL_FLAGS:-}"
read -r -a serve_args <<<"${TOUR_SERVE_ARGS:-}"
command -v curl >/dev/null || { echo "curl missing (deploy/install-deps.sh installs it)"; exit 77; }
work=$(mktemp -d /tmp/ogns_readme.XXXX)
pid=
cleanup() { [ -n "$pid" ] && kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT

tour=$(awk '/<!-- tour:begin -->/{on=1; next} /<!-- tour:end -->/{on=0} on' "$src/README.md" | sed -n '/^```sh/,/^```/p' | grep -v '^```')
[ -n "$tour" ] || { echo "README.md has no tour between <!-- tour:begin --> and <!-- tour:end -->"; exit 1; }
ncurl=$(grep -c '^curl ' <<<"$tour" || true)
[ "$ncurl" -ge 10 ] || { echo "the tour has only $ncurl curl lines"; exit 1; }

for attempt in 1 2 3 4 5; do
  port=$(( 20000 + RANDOM % 20000 ))
  "$ogns" serve --db "$work/ogns.db" --port "$port" --demo --log-level warn ${serve_args[@]+"${serve_args[@]}"} >"$work/serve.out" 2>&1 &
  pid=$!
  for _ in $(seq 300); do
    curl -sf ${curl_flags[@]+"${curl_flags[@]}"} "$scheme://127.0.0.1:$port/v1/health" >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.2
  done
  curl -sf ${curl_flags[@]+"${curl_flags[@]}"} "$scheme://127.0.0.1:$port/v1/health" >/dev/null 2>&1 && break
  kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; pid=
  grep -q "address already in use\|Address already in use" "$work/serve.out" || { cat "$work/serve.out"; exit 1; }
done
[ -n "$pid" ] || { echo "could not start the daemon"; cat "$work/serve.out"; exit 1; }
grep -q "demo loaded" "$work/serve.out" || { echo "the daemon did not say the demo was loaded:"; cat "$work/serve.out"; exit 1; }

script=$(sed -e "s|http://127\.0\.0\.1:8080|$scheme://127.0.0.1:$port|g" -e "s|127\.0\.0\.1:8080|127.0.0.1:$port|g" \
              -e "s|var/demo/token|$work/demo/token|g" <<<"$tour")
# Extra curl flags (a CA file for HTTPS) on every curl of the tour.
if [ -n "${TOUR_CURL_FLAGS:-}" ]; then script=$(sed -e "s|^curl |curl $TOUR_CURL_FLAGS |" <<<"$script"); fi
n=0
while IFS= read -r line; do
  [ -z "$line" ] && continue
  case "$line" in
    \#*) continue ;;
    export*) eval "$line"; continue ;;
  esac
  n=$((n + 1))
  if ! out=$(bash -o pipefail -c "$line" 2>&1); then
    echo "FAIL: README tour line $n: $line"
    echo "$out" | head -20
    exit 1
  fi
  [ -n "$out" ] || { echo "FAIL: README tour line $n printed nothing: $line"; exit 1; }
  printf 'ok %2d  %s\n' "$n" "${line:0:140}"
done <<<"$script"
echo "all $n README tour commands ran ($scheme)"
