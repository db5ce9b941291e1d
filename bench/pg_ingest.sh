#!/usr/bin/env bash
# SQLite vs PostgreSQL through the CLI (issue 18): `ogns ingest` of the
# GRACE-A day (RINEX obs, 8,640 epochs) and of the RTKLIB TLE catalog
# (20,348 sets) into a fresh database of each backend, process start, open
# and migration included; then `ogns db check` on each. PostgreSQL runs on a
# throwaway cluster (tests/support/pg_test_cluster.sh: Unix socket; fsync
# off, so its commit cost is below a production server's).
# Usage: bench/pg_ingest.sh build/ogns [runs]
set -euo pipefail
ogns=$(realpath "${1:?path to the ogns binary}")
runs=${2:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
obs="$root/../shared/data/grace-a-2007-080/graa0800.07o.gz"
tle=/usr/share/rtklib/TLE_20201201txt.txt
dir=/tmp/ogns-pgbench-$$
work=$(mktemp -d)
trap 'bash "$root/tests/support/pg_test_cluster.sh" stop "$dir" >/dev/null; rm -rf "$work"' EXIT
bash "$root/tests/support/pg_test_cluster.sh" start "$dir"
url="postgresql://ogns@/postgres?host=$dir"
psql_="psql -X -q -h $dir -U ogns postgres"
cat >"$work/prep_sqlite.sh" <<P
rm -f $work/b.db*; $ogns satellite --db $work/b.db add --name GRACE-A >/dev/null
P
cat >"$work/prep_pg.sh" <<P
$psql_ -c 'DROP SCHEMA public CASCADE; CREATE SCHEMA public' >/dev/null; $ogns satellite --db '$url' add --name GRACE-A >/dev/null
P
for f in "$obs" "$tle"; do
  hyperfine -N --runs "$runs" --export-markdown "$work/$(basename "$f").md" \
    --prepare "bash $work/prep_sqlite.sh" -n "sqlite $(basename "$f")" "$ogns ingest --quiet --db $work/b.db $f" \
    --prepare "bash $work/prep_pg.sh" -n "postgresql $(basename "$f")" "$ogns ingest --quiet --db $url $f"
  cat "$work/$(basename "$f").md"
done
"$ogns" db check --db "$work/b.db"
"$ogns" db check --db "$url"
