#!/usr/bin/env bash
# CTest entry of the dashboard's end-to-end test (dashboard_e2e.mjs, issue 17).
#   tests/browser/run_dashboard_e2e.sh OGNS_BINARY OUT_DIR
# Skips (77) when node is missing; the script itself skips without chromium
# or playwright-core (deploy/install-deps.sh installs both).
set -euo pipefail
command -v node >/dev/null || { echo "SKIP: node missing (Debian nodejs)"; exit 77; }
mkdir -p "$2"
exec node "$(dirname "$0")/dashboard_e2e.mjs" "$1" "$2"
