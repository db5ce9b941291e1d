#!/usr/bin/env bash
# Layering check (../shared/docs/architecture.md, conventions.md practice 1).
# Fails when a layer includes what it must not:
#   core/     no Asio/Beast, sqlite3, spdlog, nlohmann-json, zlib, CLI11; no file
#             or stream I/O, no clocks, no console output.
#   ingest/   no SQL, no HTTP, no JSON service code.
#   storage/  no HTTP, no JSON.
#   api/      no sockets or threads (Asio/Beast), no logging.
# and, inside core/, that every include runs down the order of its directories
# (../shared/docs/architecture.md, issue 19 item 9):
#   math, time -> frames -> gnss | sgp4 -> orbit -> flyby | eval -> attitude -> adcs -> imaging -> sim | ogns
#   (attitude takes its orbit through flyby's ephemeris interface; adcs: ADCS
#   dynamics and control, on top of attitude; issue 15; imaging: target-pointing
#   profiles, slews and imaging plans, on top of flyby and attitude; issue 16)
#   (eval: metrics vs truth, on top of orbit)
# Directories on one level (gnss and sgp4; flyby and eval; sim and ogns)
# must not include each other. A new core/ directory must be added to the table.
set -u
root=${1:-.}
cd "$root" || exit 2
fail=0

check() {  # check DIR REGEX WHY
  local dir=$1 re=$2 why=$3
  [ -d "$dir" ] || return 0
  local hits
  hits=$(grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' "$re" "$dir" 2>/dev/null | grep -v 'layering-ok')
  if [ -n "$hits" ]; then
    echo "LAYERING VIOLATION in $dir/: $why"
    echo "$hits" | head -20
    fail=1
  fi
}

inc='#[[:space:]]*include[[:space:]]*[<"]'
check core "${inc}(boost/asio|boost/beast|sqlite3|spdlog|nlohmann|zlib|CLI/)" "core/ may use Eigen, ERFA, GeographicLib and the standard library only"
check core "${inc}(fstream|filesystem|iostream|thread|mutex|future)[>\"]" "core/ must not do file or console I/O or own threads"
check core "std::(ifstream|ofstream|fstream|cout|cerr|clog)|\b(fopen|fread|fwrite|popen|open)\(|std::filesystem|system_clock|steady_clock|high_resolution_clock|\bstd::time\(|gettimeofday|clock_gettime" "core/ must not read files, print or read clocks"
check ingest "${inc}(sqlite3|boost/beast|boost/asio|nlohmann|spdlog)" "ingest/ parses formats into core types; no SQL, HTTP, JSON or logging"
check storage "${inc}(boost/beast|boost/asio|nlohmann|spdlog)" "storage/ must not speak HTTP or JSON or log"
check api "${inc}(boost/beast|boost/asio|spdlog|thread)[>/\"]" "api/ handlers are pure: no sockets, threads or logging"

# --- the order inside core/ --------------------------------------------------
# allowed[DIR] = the core/ directories DIR's files may include (besides DIR
# itself and the top-level core/*.h such as core/error.h).
declare -A allowed=(
  [math]=""
  [time]="math"
  [frames]="math time"
  [gnss]="math time frames"
  [sgp4]="math time frames"
  [orbit]="math time frames gnss sgp4"
  [attitude]="math time frames gnss sgp4 orbit flyby"
  [flyby]="math time frames gnss sgp4 orbit"
  [eval]="math time frames gnss sgp4 orbit"
  [adcs]="math time frames gnss sgp4 orbit flyby attitude"
  [imaging]="math time frames gnss sgp4 orbit flyby attitude adcs"
  [sim]="math time frames gnss sgp4 orbit attitude flyby adcs imaging"
  [ogns]="math time frames gnss sgp4 orbit attitude flyby adcs imaging"
)
if [ -d core ]; then
  for d in core/*/; do
    dir=$(basename "$d")
    if [ -z "${allowed[$dir]+set}" ]; then
      echo "LAYERING VIOLATION: core/$dir/ is not in the order of tests/layering/check_layers.sh (add it to 'allowed')"
      fail=1
      continue
    fi
    bad=""
    while IFS= read -r hit; do
      [ -n "$hit" ] || continue
      case "$hit" in *layering-ok*) continue ;; esac
      target=$(printf '%s\n' "$hit" | sed -nE 's|.*#[[:space:]]*include[[:space:]]*"core/([a-z0-9_]+)/.*|\1|p')
      [ -n "$target" ] || continue
      [ "$target" = "$dir" ] && continue
      ok=0
      for a in ${allowed[$dir]}; do [ "$a" = "$target" ] && ok=1; done
      [ $ok -eq 1 ] || bad+="$hit  (core/$dir may include: ${allowed[$dir]:-nothing below it})"$'\n'
    done < <(grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' '#[[:space:]]*include[[:space:]]*"core/[a-z0-9_]+/' "core/$dir")
    if [ -n "$bad" ]; then
      echo "LAYERING VIOLATION in core/$dir/: an include runs up or sideways in core's order"
      printf '%s' "$bad" | head -20
      fail=1
    fi
  done
fi

if [ $fail -eq 0 ]; then
  echo "layering OK: core/ is pure and its directories include down their order only; ingest/, storage/, api/ respect their dependencies"
fi
exit $fail
