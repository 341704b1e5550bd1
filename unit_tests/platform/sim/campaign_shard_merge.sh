#!/usr/bin/env bash
# Merging a campaign's shards gives the summary the whole campaign gives: the same counts and
# figures in summary.json and the same rows in summary.csv, but for wall-clock times.
# usage: campaign_shard_merge.sh CAMPAIGN_BINARY [CAMPAIGN_ARGS...] (e.g. --variant envelope)
set -euo pipefail
campaign=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--runs 2 --ingress 1 --seed 3 --jobs 2 "$@")
"$campaign" "${args[@]}" --out "$work/whole" > "$work/whole.log"
"$campaign" "${args[@]}" --shard 1/2 --out "$work/s1" > "$work/s1.log"
"$campaign" "${args[@]}" --shard 2/2 --out "$work/s2" > "$work/s2.log"
"$campaign" merge --out "$work/merged" "$work/s1" "$work/s2" > "$work/merge.log"
# Each shard flew only its slice.
test "$(grep -c '"runs": 2' "$work/s1/summary.json")" = 1
test "$(grep -c '"runs": 1' "$work/s2/summary.json")" = 1
# wall-clock fields differ from run to run; everything else must be equal.
diff <(grep -v wall "$work/whole/summary.json") <(grep -v wall "$work/merged/summary.json")
wall_col=$(head -1 "$work/whole/summary.csv" | tr ',' '\n' | grep -n '^wall_time_s$' | cut -d: -f1)
diff <(cut -d, -f"$wall_col" --complement "$work/whole/summary.csv") <(cut -d, -f"$wall_col" --complement "$work/merged/summary.csv")
# The envelope variant: every run's draw is in its row and the summary has its bins.
if [[ " $* " == *" envelope "* ]]; then
  grep -q '"bins": {' "$work/merged/summary.json"
  test "$(head -1 "$work/merged/summary.csv" | tr ',' '\n' | grep -c '^drawn\.')" -gt 20
  test -f "$work/merged/bins_platform_min_side_m_success.png"
fi
# A shard of another campaign is refused.
"$campaign" --runs 1 --seed 4 --jobs 1 --out "$work/other" > /dev/null
if "$campaign" merge --out "$work/bad" "$work/s1" "$work/other" > /dev/null 2>&1; then
  echo "merge accepted shards of two campaigns" >&2
  exit 1
fi
echo "shards merged: same summary as the whole campaign"
