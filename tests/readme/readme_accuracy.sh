#!/usr/bin/env bash
# Issue 19 item 2: the README's accuracy commands give the README's figures.
# Runs the ```sh block between <!-- accuracy:begin --> and <!-- accuracy:end -->
# in README.md: each command follows a comment
#   # check: filter 2.15 (what)          (run by default)
#   # check-slow: smoother 1.11 (what)   (run with the argument 'all')
# and the printed "filter|smoother 3D position RMSE X m" must round to the
# figure at the digits written (|X - figure| <= half a unit of the last digit).
# Lines whose data is absent are skipped with a message; exit 77 when all are.
#   tests/readme/readme_accuracy.sh SOURCE_DIR OGNS_BINARY [fast|all]
set -euo pipefail
src=$(cd "$1" && pwd)
ogns=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
which=${3:-fast}
shared=${OGNS_SHARED_DATA:-$src/../shared/data}
work=$(mktemp -d /tmp/ogns_accuracy.XXXX)
trap 'rm -rf "$work"' EXIT

block=$(awk '/<!-- accuracy:begin -->/{on=1; next} /<!-- accuracy:end -->/{on=0} on' "$src/README.md" | sed -n '/^```sh/,/^```/p' | grep -v '^```')
[ -n "$block" ] || { echo "README.md has no accuracy block between <!-- accuracy:begin --> and <!-- accuracy:end -->"; exit 1; }
mkdir -p "$work/repo/build/server" "$work/shared"
ln -s "$ogns" "$work/repo/build/server/ogns"
[ -d "$shared" ] && ln -s "$(cd "$shared" && pwd)" "$work/shared/data"
cd "$work/repo"

ran=0 skipped=0 pending=""
while IFS= read -r line; do
  [ -z "$line" ] && continue
  if [[ "$line" == export* ]]; then eval "$line"; continue; fi
  if [[ "$line" =~ ^#\ (check|check-slow):\ (filter|smoother)\ ([0-9.]+) ]]; then
    kind=${BASH_REMATCH[1]} row=${BASH_REMATCH[2]} figure=${BASH_REMATCH[3]}
    pending="$kind $row $figure"
    continue
  fi
  [[ "$line" == \#* ]] && continue
  [ -n "$pending" ] || { echo "FAIL: command without a '# check:' line before it: $line"; exit 1; }
  read -r kind row figure <<<"$pending"
  pending=""
  if [ "$kind" = check-slow ] && [ "$which" != all ]; then
    echo "skip (slow): $row $figure  ${line:0:100}"
    continue
  fi
  why=""
  read -ra words <<<"$line"
  for word in "${words[@]}"; do
    eval "w=\"${word//\"/}\""
    case "$w" in ../shared/*) [ -e "$w" ] || why="absent here: $w" ;; esac
    [ -n "$why" ] && break
  done
  if [ -n "$why" ]; then
    skipped=$((skipped + 1))
    echo "SKIP $row $figure  ($why)"
    continue
  fi
  out=$(bash -o pipefail -c "$line -q" 2>&1) || { echo "FAIL: $line"; echo "$out" | tail -20; exit 1; }
  got=$(grep -E "^$row +3D position RMSE" <<<"$out" | awk '{print $5}')
  [ -n "$got" ] || { echo "FAIL: no '$row 3D position RMSE' line from: $line"; echo "$out" | tail -20; exit 1; }
  decimals=${figure#*.}
  ok=$(awk -v g="$got" -v f="$figure" -v d="${#decimals}" 'BEGIN { h = 0.5 * 10 ^ (-d); print (g - f <= h + 1e-9 && f - g <= h + 1e-9) ? 1 : 0 }')
  if [ "$ok" != 1 ]; then
    echo "FAIL: $row RMSE $got m, the README says $figure m: $line"
    exit 1
  fi
  ran=$((ran + 1))
  echo "ok   $row $got m (README $figure m)  ${line:0:100}"
done <<<"$block"
echo "README accuracy commands: $ran checked, $skipped skipped"
[ "$ran" -gt 0 ] || [ "$skipped" -eq 0 ] || exit 77
