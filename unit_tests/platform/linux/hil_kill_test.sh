#!/usr/bin/env bash
# HIL: kill the bench simulator mid-flight; the flight software (a separate process) must see
# the pose stream and the CAN bus go quiet and fly its pose-loss safe response
# (autonomy -> emergency_land), which the silent ESC link then ends in a motor cut.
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

# As make hil (platform/linux/tools/run_hil.sh): only the time keepers go SCHED_FIFO when
# allowed (fsw's scheduler above bench_sim's link thread); vision worker and renderer stay
# at normal priority. Plain priority if not allowed.
FSW_RT=()
BENCH_RT=()
if chrt -f 10 true 2>/dev/null; then
  FSW_RT=(--rt-priority 30)
  BENCH_RT=(--rt-priority 20)
fi

# Own ports, so the test can run next to make hil, the ci/to suites and another build's ctest:
# a base derived from the pid (48000..57950, step 50), five ports above it.
BASE=$((48000 + ($$ % 200) * 50))
sed -e "s/^pose_port = .*/pose_port = $BASE/" -e "s/^can_fsw_port = .*/can_fsw_port = $((BASE + 10))/" \
    -e "s/^can_bench_port = .*/can_bench_port = $((BASE + 11))/" -e "s/^camera_port = .*/camera_port = $((BASE + 20))/" \
    tables/hil/bench.toml >"$WORK/links.toml"
"$BUILD/bin/bench_sim" --prepare-tables tables --scenario tables/scenarios/landing_a.toml --tables-out "$WORK/tables" >/dev/null || fail "prepare tables"
sed -i "s/^port = .*/port = $((BASE + 34))/" "$WORK/tables/ci.toml"
sed -i "s/^ground_port = .*/ground_port = $((BASE + 35))/" "$WORK/tables/to.toml"
# The recorder writes into the test's own folder (removed at the end), never into build/logs.
sed -i "s#^root_dir = .*#root_dir = \"$WORK/logs\"#" "$WORK/tables/logger.toml"

"$BUILD/bin/fsw" --tables "$WORK/tables" --hil "$WORK/links.toml" "${FSW_RT[@]}" >"$WORK/fsw.log" 2>&1 &
FSW_PID=$!
# Wait for the executive's "started" event (not a fixed sleep: a loaded machine starts slowly).
for _ in $(seq 1 600); do
  grep -q "EXEC .* started .* app(s)" "$WORK/fsw.log" && break
  kill -0 "$FSW_PID" 2>/dev/null || fail "fsw exited during start-up"
  sleep 0.1
done
grep -q "EXEC .* started .* app(s)" "$WORK/fsw.log" || fail "fsw did not start within 60 s"
"$BUILD/bin/bench_sim" --scenario tables/scenarios/landing_a.toml --links "$WORK/links.toml" \
    --ci-port $((BASE + 34)) --tlm-port $((BASE + 35)) --duration 90 "${BENCH_RT[@]}" >"$WORK/bench.log" 2>&1 &
BENCH_PID=$!

# Wait until the vehicle is flying (autonomy left takeoff for hold or detection; ~4 s on an
# idle machine), 60 s at most.
for _ in $(seq 1 600); do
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
# The safe state must be reached within 50 ms of pose loss plus a 20 Hz autonomy cycle; wait
# for the event (up to 30 s, generous for a loaded CI machine) instead of a fixed sleep.
for _ in $(seq 1 300); do
  tail -n +"$((LINES_AT_KILL + 1))" "$WORK/fsw.log" | grep -q -E -- "-> emergency_land \(pose lost\)|-> motors_off \(motors cut by control\)" && break
  sleep 0.1
done
sleep 0.5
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
# Two timers start with the bench's death: autonomy's pose loss (stale after 50 ms, then
# pose_loss_timeout_s 0.3 s: emergency_land) and the CAN driver's silent ESC link (0.25 s, then
# control's 0.2 s of refused commands: motors cut). The pose path is 0.1 s ahead on an idle
# machine; under load the cut can come first. Either way the flight ends with the motors cut and
# the events that say why (docs/safety.md, CAN link silent); what must not happen is neither.
grep -q -E -- "-> emergency_land \(pose lost\)|-> motors_off \(motors cut by control\)" "$WORK/after.log" ||
  fail "neither emergency_land nor control's cut after the kill: $LAST_MODE"
echo "$LAST_MODE" | grep -q -E -- "-> emergency_land \(pose lost\)|-> motors_off" ||
  fail "autonomy's last transition is neither emergency_land nor motors_off: $LAST_MODE"
grep -E -q "^can: state (silent|channel_down)" "$WORK/fsw.log" || fail "CAN bus not reported silent"
grep -E -q "^pose: .*stale events [1-9]" "$WORK/fsw.log" || fail "pose driver counted no stale episode"
grep -m1 "pose stale" "$WORK/after.log"
echo "$LAST_MODE"
grep "^can:\|^pose:" "$WORK/fsw.log"
echo "PASS: loss of the bench detected, safe state entered"
