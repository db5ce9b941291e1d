# Sourced by bench/api_load.sh (uses $base, $work, ${auth[@]}): a satellite
# with an element set, a schedule over the thesis's three targets, and the
# flyby and schedule GETs operators poll as the default paths.
# The ISS TLE of 2020-12-01 from Debian rtklib's catalog (epoch 05:43 UTC).
catalog=/usr/share/rtklib/TLE_20201201txt.txt
if [ -f "$catalog" ]; then
  grep -A2 '^0 ISS (ZARYA)' "$catalog" >"$work/iss.tle"
  curl -sf "${auth[@]}" -d '{"name":"ISS","norad_id":25544}' "$base/v1/satellites" >/dev/null
  curl -sf -H "Authorization: Bearer $admin" --data-binary @"$work/iss.tle" "$base/v1/files?name=iss.tle" >/dev/null
  curl -sf "${auth[@]}" -d '{"satellite":"ISS","targets":["Halifax","Rio de Janeiro","Mumbai"],
    "horizon":{"start":"2020-12-01T06:00:00Z","end":"2020-12-02T06:00:00Z"}}' "$base/v1/schedules" >"$work/schedule.json"
  sched=$(python3 -c "import json,sys; print(json.load(open('$work/schedule.json'))['schedule']['id'])" 2>/dev/null ||
          grep -o '"id":[0-9]*' "$work/schedule.json" | head -1 | cut -d: -f2)
  DEFAULT_PATHS="/v1/flybys?satellite=ISS&targets=Halifax,Mumbai&start=2020-12-01T06:00:00Z&end=2020-12-02T06:00:00Z
/v1/flybys?satellite=25544&targets=Halifax,Rio%20de%20Janeiro,Mumbai&start=2020-12-01T06:00:00Z&end=2020-12-08T06:00:00Z
/v1/schedules/$sched
/v1/schedules/$sched/commands
/v1/schedules?satellite=ISS
/v1/health"
fi
