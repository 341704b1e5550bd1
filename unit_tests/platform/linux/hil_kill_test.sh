#!/usr/bin/env bash
# HIL: kill the bench simulator mid-flight; the flight software (a separate process) must see
# the pose stream and the CAN bus go quiet and fly its pose-loss safe response
# (autonomy -> emergency_land: blind level descent with the touchdown monitor armed).
#   hil_kill_test.sh SOURCE_ROOT BUILD_DIR
set -u
ROOT=${1:?source root}
BUILD=${2:?build dir}
cd "$ROOT" || exit 2
WORK=$(mktemp -d /tmp/hil_kill_XXXXXX)
FSW_PID=""
BENCH_PID=""
cleanup() {
  [ -n "$BENCH_PID" ] && kill -9 "$BENCH_PID" 2>/dev/null
  [ -n "$FSW_PID" ] && kill -9 "$FSW_PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- fsw log (tail)"; tail -30 "$WORK/fsw.log"; echo "--- bench log"; tail -20 "$WORK/bench.log"; exit 1; }

# A bench runs its two real-time processes at real-time priority, as the board does; on a
# shared, loaded machine this keeps the links' timing honest. Plain priority if not allowed.
RT=""
if chrt -f 10 true 2>/dev/null; then RT="chrt -f 10"; fi

# Own ports, so the test can run next to make hil and the ci/to suites.
sed -e 's/^pose_port = .*/pose_port = 48100/' -e 's/^can_fsw_port = .*/can_fsw_port = 48110/' \
    -e 's/^can_bench_port = .*/can_bench_port = 48111/' -e 's/^camera_port = .*/camera_port = 48120/' \
    tables/hil/bench.toml >"$WORK/links.toml"
"$BUILD/bin/bench_sim" --prepare-tables tables --scenario tables/scenarios/landing_a.toml --tables-out "$WORK/tables" >/dev/null || fail "prepare tables"
sed -i 's/^port = .*/port = 48134/' "$WORK/tables/ci.toml"
sed -i 's/^ground_port = .*/ground_port = 48135/' "$WORK/tables/to.toml"

$RT "$BUILD/bin/fsw" --tables "$WORK/tables" --hil "$WORK/links.toml" >"$WORK/fsw.log" 2>&1 &
FSW_PID=$!
sleep 0.5
kill -0 "$FSW_PID" 2>/dev/null || fail "fsw did not start"
$RT "$BUILD/bin/bench_sim" --scenario tables/scenarios/landing_a.toml --links "$WORK/links.toml" \
    --ci-port 48134 --tlm-port 48135 --duration 60 >"$WORK/bench.log" 2>&1 &
BENCH_PID=$!

# Wait until the vehicle is flying (autonomy left takeoff for hold or detection), 40 s at most.
for _ in $(seq 1 400); do
  grep -q "autonomy hold\|autonomy detection" "$WORK/bench.log" && break
  kill -0 "$BENCH_PID" 2>/dev/null || fail "bench_sim exited early"
  sleep 0.1
done
grep -q "autonomy hold\|autonomy detection" "$WORK/bench.log" || fail "vehicle never reached hover"
sleep 0.5
STALE_BEFORE=$(grep -c "pose stale" "$WORK/fsw.log")
LINES_AT_KILL=$(wc -l <"$WORK/fsw.log")
kill -9 "$BENCH_PID"
wait "$BENCH_PID" 2>/dev/null
BENCH_PID=""
echo "bench_sim killed mid-flight"
sleep 2
kill -INT "$FSW_PID"
wait "$FSW_PID"
RC=$?
FSW_PID=""
[ "$RC" = 0 ] || fail "fsw exit code $RC after SIGINT"

tail -n +"$((LINES_AT_KILL + 1))" "$WORK/fsw.log" >"$WORK/after.log"
# Stale episodes while the bench still ran are real (a starved machine) but not this test's
# point: report them. What must hold is the state after the kill.
[ "$STALE_BEFORE" = 0 ] || echo "note: pose went stale $STALE_BEFORE time(s) while the bench was running (machine load)"
grep -q "pose stale" "$WORK/after.log" || grep -q "pose stale" <(tail -n 40 "$WORK/fsw.log") || fail "no pose-stale event"
LAST_MODE=$(grep "autonomy .* -> " "$WORK/fsw.log" | tail -1)
echo "$LAST_MODE" | grep -q -- "-> emergency_land (pose lost)" || fail "autonomy's last transition is not emergency_land: $LAST_MODE"
grep -E -q "^can: state (silent|channel_down)" "$WORK/fsw.log" || fail "CAN bus not reported silent"
grep -E -q "^pose: .*stale events [1-9]" "$WORK/fsw.log" || fail "pose driver counted no stale episode"
grep -m1 "pose stale" "$WORK/after.log"
echo "$LAST_MODE"
grep "^can:\|^pose:" "$WORK/fsw.log"
echo "PASS: loss of the bench detected, safe state entered"
