#!/usr/bin/env bash
# A SIL recording (fsw --scenario --record) is a .tlm file the ground tool reads: gnd replay
# --print decodes every packet the run recorded (as many as the report's telemetry_packets),
# and the mission's packets are among them.
# usage: sil_record_replay.sh FSW GND   (from the repository root)
set -euo pipefail
fsw=$1 gnd=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$fsw" --scenario tables/scenarios/landing_c.toml --quiet --record "$dir/run.tlm" --report "$dir/run.json" >/dev/null
recorded=$(grep -o '"telemetry_packets": [0-9]*' "$dir/run.json" | grep -o '[0-9]*$')
"$gnd" replay --print --speed 0 "$dir/run.tlm" > "$dir/print.txt"
# A telemetry packet prints as "NAME (0xMID) N bytes" and its fields; an event as one line
# "[   t s] SEVERITY app id text".
decoded=$(grep -cE '^([A-Z]+\.[A-Z_]+ \(0x|\[ *[0-9.]+ s\] )' "$dir/print.txt" || true)
waypoints=$(grep -c '^VISION.WAYPOINT ' "$dir/print.txt" || true)
status=$(grep -c '^AUTONOMY.STATUS ' "$dir/print.txt" || true)
echo "recorded $recorded, decoded $decoded (VISION.WAYPOINT $waypoints, AUTONOMY.STATUS $status)"
if [ "$recorded" -gt 0 ] && [ "$decoded" = "$recorded" ] && [ "$waypoints" -gt 0 ] && [ "$status" -gt 0 ]; then
  echo "PASS"
else
  echo "FAIL: the recording does not replay every recorded packet"
  exit 1
fi
