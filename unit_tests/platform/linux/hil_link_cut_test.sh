#!/usr/bin/env bash
# HIL: bench_sim cuts its link to the flight software on a schedule (a scenario [[faults]]
# link_loss: pose, IMU and camera together) and restores it. Two flights of landing_a, each a
# fresh fsw and bench_sim pair of processes:
#   1. cut for good when refinement starts: control flies its blind descent (event 13 gives
#      the bound), the motors are cut by the bound (event 15) and autonomy ends in motors_off;
#      the bench measures the time from its cut to the motor cut, which must be within the
#      bound (plus control's 0.1 s pose timeout and 1 s of slack for a loaded machine).
#   2. cut for 0.2 s when refinement starts, then restored: either control's blind gap ends
#      (event 16) and the mission carries on, or (a loaded machine stretching the gap past
#      autonomy's 0.3 s) the documented pose-loss response: emergency_land ending in a cut.
#   hil_link_cut_test.sh SOURCE_ROOT BUILD_DIR
set -u
ROOT=${1:?source root}
BUILD=${2:?build dir}
cd "$ROOT" || exit 2
WORK=$(mktemp -d /tmp/hil_cut_XXXXXX)
FSW_PID=""
BENCH_PID=""
cleanup() {
  [ -n "$BENCH_PID" ] && kill -9 "$BENCH_PID" 2>/dev/null
  [ -n "$FSW_PID" ] && kill -9 "$FSW_PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- fsw log (tail)"; tail -40 "$WORK/fsw.log"; echo "--- bench log"; tail -30 "$WORK/bench.log"; exit 1; }

FSW_RT=()
BENCH_RT=()
if chrt -f 10 true 2>/dev/null; then
  FSW_RT=(--rt-priority 30)
  BENCH_RT=(--rt-priority 20)
fi
# Own ports (see hil_kill_test.sh), offset so both HIL tests may share a pid range.
BASE=$((48025 + ($$ % 200) * 50))
sed -e "s/^pose_port = .*/pose_port = $BASE/" -e "s/^can_fsw_port = .*/can_fsw_port = $((BASE + 10))/" \
    -e "s/^can_bench_port = .*/can_bench_port = $((BASE + 11))/" -e "s/^camera_port = .*/camera_port = $((BASE + 20))/" \
    tables/hil/bench.toml >"$WORK/links.toml"
"$BUILD/bin/bench_sim" --prepare-tables tables --scenario tables/scenarios/landing_a.toml --tables-out "$WORK/tables" >/dev/null || fail "prepare tables"
sed -i "s/^port = .*/port = $((BASE + 24))/" "$WORK/tables/ci.toml"
sed -i "s/^ground_port = .*/ground_port = $((BASE + 23))/" "$WORK/tables/to.toml"
sed -i "s#^root_dir = .*#root_dir = \"$WORK/logs\"#" "$WORK/tables/logger.toml"

after_cut() { sed -n '/link cut: /,$p' "$WORK/bench.log"; }

# fly NAME DURATION_S UNTIL_REGEX: one flight; returns once the bench printed the regex after
# its link cut (then SIGINT to both), failing if it never does.
fly() {
  local name=$1 duration=$2 until=$3
  cp tables/scenarios/landing_a.toml "$WORK/$name.toml"
  printf '\n[[faults]]\nkind = "link_loss"\nat_phase = "refinement"\nduration_s = %s\ncamera = true\n' "$duration" >>"$WORK/$name.toml"
  "$BUILD/bin/fsw" --tables "$WORK/tables" --hil "$WORK/links.toml" "${FSW_RT[@]}" >"$WORK/fsw.log" 2>&1 &
  FSW_PID=$!
  for _ in $(seq 1 600); do
    grep -q "EXEC .* started .* app(s)" "$WORK/fsw.log" && break
    kill -0 "$FSW_PID" 2>/dev/null || fail "$name: fsw exited during start-up"
    sleep 0.1
  done
  grep -q "EXEC .* started .* app(s)" "$WORK/fsw.log" || fail "$name: fsw did not start within 60 s"
  "$BUILD/bin/bench_sim" --scenario "$WORK/$name.toml" --links "$WORK/links.toml" \
      --ci-port $((BASE + 24)) --tlm-port $((BASE + 23)) --duration 120 --report "$WORK/$name.json" "${BENCH_RT[@]}" \
      >"$WORK/bench.log" 2>&1 &
  BENCH_PID=$!
  # Up to 150 s: take-off, detection and the cut, then the response (generous for a loaded
  # machine; an idle one needs about 15 s).
  for _ in $(seq 1 1500); do
    after_cut | grep -E -q "$until" && break
    kill -0 "$BENCH_PID" 2>/dev/null || break
    sleep 0.1
  done
  after_cut | grep -E -q "$until" || fail "$name: the bench never printed '$until' after its link cut"
  # fsw first: a bench stopped first would look like one more (permanent) link loss to it.
  kill -INT "$FSW_PID"
  wait "$FSW_PID"
  local rc=$?
  FSW_PID=""
  kill -INT "$BENCH_PID" 2>/dev/null
  wait "$BENCH_PID"
  BENCH_PID=""
  [ "$rc" = 0 ] || fail "$name: fsw exit code $rc after SIGINT"
  cp "$WORK/fsw.log" "$WORK/$name.fsw.log"
  cp "$WORK/bench.log" "$WORK/$name.bench.log"
}

# 1. Cut for good in refinement.
fly cut 0 "motors cut [0-9.]+ s after the link cut"
grep -q "link cut: pose, IMU and camera" "$WORK/bench.log" || fail "cut: the bench did not cut pose, IMU and camera"
grep -q "link restored" "$WORK/bench.log" && fail "cut: a cut for good was restored"
START=$(grep -m1 "blind descent (.*): cut within" "$WORK/fsw.log") || fail "cut: no blind-descent event (13)"
BOUND=$(echo "$START" | sed -E 's/.*cut within ([0-9.]+) s.*/\1/')
grep -q "blind descent bound .* reached" "$WORK/fsw.log" || fail "cut: control did not cut at the bound (event 15)"
grep -q "pose lost" "$WORK/fsw.log" || fail "cut: autonomy reported no pose loss (event 14)"
grep "autonomy .* -> " "$WORK/fsw.log" | tail -1 | grep -q -- "-> motors_off" || fail "cut: autonomy did not end in motors_off"
MEASURED=$(grep -m1 "motors cut [0-9.]* s after the link cut" "$WORK/bench.log" | sed -E 's/.*motors cut ([0-9.]+) s after.*/\1/')
awk -v m="$MEASURED" -v b="$BOUND" 'BEGIN { exit !(m <= b + 0.1 + 1.0) }' ||
  fail "cut: motors cut $MEASURED s after the link cut, bound $BOUND s (+0.1 pose timeout +1.0 slack)"
grep -q '"bench_link_cut_to_motor_cut_s": [0-9]' "$WORK/cut.json" || fail "cut: report has no cut-to-motor-cut time"
echo "cut for good: $START"
grep "blind descent bound .* reached" "$WORK/fsw.log" | head -1
echo "cut for good: bench measured the motor cut $MEASURED s after the link cut (bound $BOUND s)"

# 2. Cut for 0.2 s in refinement, then restored; watched until the mission's next phase or a cut.
fly transient 0.2 "motors cut [0-9.]+ s after the link cut|autonomy (approach|final_descent|hold|abort)"
grep -q "link restored" "$WORK/bench.log" || fail "transient: the link was never restored"
if grep -q -- "-> emergency_land" "$WORK/fsw.log"; then
  grep -q "motors cut [0-9.]* s after the link cut" "$WORK/bench.log" || fail "transient: emergency_land without a motor cut"
  echo "transient: the gap outlasted autonomy's pose-loss bound on this machine: emergency_land, motors cut (documented)"
else
  grep -q "blind descent (.*) ended after" "$WORK/fsw.log" || fail "transient: control's blind gap did not end (event 16)"
  grep -m1 "blind descent (.*) ended after" "$WORK/fsw.log"
  echo "transient: control flew the gap blind and resumed; the mission carried on: $(grep 'autonomy .* -> ' "$WORK/fsw.log" | tail -1)"
fi
echo "PASS: the bench link cut ends in the documented safe state; a short cut recovers"
