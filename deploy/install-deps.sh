#!/usr/bin/env bash
# Installs every Debian package ogns needs to build, test and benchmark.
# Idempotent and non-interactive: packages already present are skipped, so a
# second run does no network work at all.
#
# Boost is Debian's default libboost-dev (1.74: header-only Asio and Beast).
# Do not add libboost1.81-dev: on Debian 12 it removes packages the machine
# relies on.
set -euo pipefail

pkgs=(
  # build
  build-essential cmake pkg-config
  # core: linear algebra, time scales / Earth rotation, geodesy
  libeigen3-dev liberfa-dev libgeographiclib-dev
  # ingest: gzip input
  zlib1g-dev
  # ingest: CCSDS OMM XML (libexpat)
  libexpat1-dev
  # storage
  libsqlite3-dev sqlite3
  # storage: the PostgreSQL backend (libpq), and the server + pg_dump for its tests and `ogns db backup` (issue 18)
  libpq-dev postgresql postgresql-client
  # server / api (libssl-dev: HTTPS in the daemon through Boost.Beast's ssl_stream, and SHA-256)
  libboost-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libcli11-dev libssl-dev
  # server: HTTP(S) client of scheduled sources (issue 20)
  libcurl4-openssl-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # reference peers used by tests and benchmarks (read in place, never copied)
  python3 python3-sgp4 python3-skyfield python3-erfa python3-numpy rtklib
  # tools for load tests and timing
  curl wrk hyperfine
  # real clients' checks of the daemon (tests/clients): promtool check metrics on /metrics
  prometheus
  # libFuzzer targets (make fuzz-build)
  clang libclang-rt-dev
  # the dashboard's end-to-end test (tests/browser): headless Chromium, driven by playwright-core from web/
  chromium
)

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The OpenAPI validator of tests/clients (npm, pinned by its package-lock.json),
# with the machine's Node.js and npm; skipped (and the test skips) without npm.
npm_clients() {
  local dir
  dir="$(cd "$(dirname "$0")/.." && pwd)/tests/clients"
  if [ -f "$dir/node_modules/@apidevtools/swagger-parser/package.json" ]; then return 0; fi
  if ! command -v npm >/dev/null; then
    echo "install-deps: npm missing: the OpenAPI validator test (tests/clients) will skip"
    return 0
  fi
  echo "install-deps: npm ci in tests/clients (the OpenAPI validator)"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
}

# The dashboard's vendored libraries (d3-geo, topojson-client, world-atlas,
# uPlot: copied into the served directory at build time) and playwright-core
# for its browser test, pinned by web/package-lock.json. Without npm the
# dashboard is served without its maps and plots and the browser test skips.
npm_web() {
  local dir
  dir="$(cd "$(dirname "$0")/.." && pwd)/web"
  # npm ci writes node_modules/.package-lock.json: newer than the lockfile = up to date.
  if [ "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]; then return 0; fi
  if ! command -v npm >/dev/null; then
    echo "install-deps: npm missing: the dashboard's maps and plots and its browser test (web/) are unavailable"
    return 0
  fi
  echo "install-deps: npm ci in web/ (the dashboard's libraries and playwright-core)"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  npm_clients
  npm_web
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_clients
npm_web
echo "install-deps: done"
