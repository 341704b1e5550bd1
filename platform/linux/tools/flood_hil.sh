#!/usr/bin/env bash
# Flood during a real-time bench flight: fsw --hil (real clock) + bench_sim, ports of our own.
#   BUILD=build platform/linux/tools/flood_hil.sh RATE COUNT TAG   (results in BUILD/flood/TAG)
# FLOOD_PORT=P aims the same sender at another (closed) port: the baseline run.
# Reported in docs/ground.md, "Flood behaviour"; recipe in docs/operations.md.
set -u
ROOT=$(cd "$(dirname "$0")/../../.." && pwd); BUILD=${BUILD:-$ROOT/build}; cd "$ROOT" || exit 2
RATE=$1; COUNT=$2; TAG=$3
W=$BUILD/flood/$TAG; rm -rf "$W"; mkdir -p "$W"
BASE=61000
sed -e "s/^pose_port = .*/pose_port = $BASE/" -e "s/^can_fsw_port = .*/can_fsw_port = $((BASE + 10))/" \
    -e "s/^can_bench_port = .*/can_bench_port = $((BASE + 11))/" -e "s/^camera_port = .*/camera_port = $((BASE + 20))/" \
    tables/hil/bench.toml >$W/links.toml
$BUILD/bin/bench_sim --prepare-tables tables --scenario tables/scenarios/landing_a.toml --tables-out $W/tables >/dev/null || exit 1
CI=$((BASE + 34)); TLM=$((BASE + 35))
sed -i "s/^port = .*/port = $CI/" $W/tables/ci.toml
sed -i "s/^ground_port = .*/ground_port = $TLM/" $W/tables/to.toml
sed -i "s#^root_dir = .*#root_dir = \"$W/logs\"#" $W/tables/logger.toml
$BUILD/bin/fsw --tables $W/tables --hil $W/links.toml --rt-priority 30 >$W/fsw.log 2>&1 &
FSW=$!
for _ in $(seq 1 300); do grep -q "EXEC .* started .* app(s)" $W/fsw.log && break; sleep 0.1; done
$BUILD/bin/bench_sim --scenario tables/scenarios/landing_a.toml --links $W/links.toml --ci-port $CI --tlm-port $TLM \
   --duration 120 --rt-priority 20 >$W/bench.log 2>&1 &
BENCH=$!
for _ in $(seq 1 600); do grep -q "autonomy hold\|autonomy detection" $W/bench.log && break; sleep 0.1; done
sleep 1
G="$BUILD/bin/gnd --cmd-port $CI --tlm-port $((TLM + 1))"
$G cmd EXEC.RESET_SCHED_STATS --unsigned --no-wait >/dev/null
sleep 0.5
L0=$(wc -l <$W/fsw.log)
nice -n 10 $BUILD/bin/gnd --cmd-port ${FLOOD_PORT:-$CI} flood --count $COUNT --rate $RATE >$W/flood.out 2>&1 &
FLOOD=$!
SENT=0
while kill -0 $FLOOD 2>/dev/null; do
  $G cmd CI.NOOP --unsigned --no-wait >/dev/null && SENT=$((SENT + 1))
  sleep 0.25
done
sleep 1
kill -INT $FSW; wait $FSW
kill -INT $BENCH 2>/dev/null; wait $BENCH 2>/dev/null
cat $W/flood.out
echo "valid CI.NOOP sent during the flood: $SENT"
echo "ci no-op events after reset: $(tail -n +$((L0 + 1)) $W/fsw.log | grep -c ' ci .*no-op command received')"
tail -n +$((L0 + 1)) $W/fsw.log | grep "uplink queue overflowed" | tail -2
grep "^sched:" $W/fsw.log
grep -c "pose link stale\|pose stale" $W/fsw.log | sed 's/^/pose stale events (whole run): /'
grep "^pose:" $W/fsw.log
grep "autonomy" $W/bench.log | tail -3
