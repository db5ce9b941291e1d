#!/usr/bin/env bash
# systemd-analyze verify on deploy/systemd/*, with ExecStart pointed at the
# binary just built (verify checks that the executable exists).
# Exit 77 (CTest SKIP_RETURN_CODE) when systemd-analyze is not installed.
set -u
src=$1 ogns=$2
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed: skipped"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp "$src"/deploy/systemd/* "$tmp"/
sed -i "s|/usr/local/bin/ogns|$ogns|" "$tmp"/*.service
cd "$tmp"
# Templates are verified as instances (an API replica on port 8081, worker 1).
ln -s ogns-api@.service ogns-api@8081.service
ln -s ogns-worker@.service ogns-worker@1.service
out=$(systemd-analyze verify ./ogns.service ./ogns-reprocess.service ./ogns-reprocess.timer \
        ./ogns-api@8081.service ./ogns-worker@1.service 2>&1)
rc=$?
echo "$out"
# Any output is a finding (unknown keys, bad paths), even with status 0.
if [ $rc -ne 0 ] || [ -n "$out" ]; then echo "systemd units: FAILED"; exit 1; fi
echo "systemd units: verified"
