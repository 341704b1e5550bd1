#!/usr/bin/env bash
# make hil: one landing on the hardware-in-the-loop bench. The flight software and the bench
# simulator run as two processes joined over loopback (tables/hil/bench.toml); bench_sim owns
# the true world, so it writes the run report (same format as make sim).
#   run_hil.sh BUILD_DIR SCENARIO [REPORT]
set -u
BUILD=${1:-build}
SCENARIO=${2:-tables/scenarios/landing_a.toml}
REPORT=${3:-$BUILD/hil_report.json}
LINKS=tables/hil/bench.toml
OUT=$BUILD/hil
mkdir -p "$OUT"
# Priorities, when allowed (root / CAP_SYS_NICE), as on the board: only the threads that keep
# time go SCHED_FIFO -- fsw's scheduler (the rate groups, drivers polled in it) above the
# bench's 1 kHz link/world thread. fsw's vision worker and bench_sim's camera renderer stay at
# normal priority: they are the heavy, non-deadline work, and at FIFO they would starve the
# other process's time keeper on a 2-core machine. Without the permission both run at normal
# priority and the run says whether real time held (bench_sim "real time:" line, fsw "sched:").
FSW_RT=()
BENCH_RT=()
if chrt -f 10 true 2>/dev/null; then
  FSW_RT=(--rt-priority 30)
  BENCH_RT=(--rt-priority 20)
else
  echo "hil: no real-time priority allowed here; running at normal priority" >&2
fi

for b in fsw bench_sim; do
  if [ ! -x "$BUILD/bin/$b" ]; then
    echo "hil: $BUILD/bin/$b is not built (bench_sim needs the simulated world, platform/sim)" >&2
    exit 1
  fi
done

# Bench copy of the flight tables: ci accepts the bench's plain commands, to routes what the
# report needs. The flight tables themselves are not touched.
"$BUILD/bin/bench_sim" --prepare-tables tables --scenario "$SCENARIO" --tables-out "$OUT/tables" || exit 1
# The recorder (apps/logger) writes the bench run next to its report, not into build/logs.
sed -i "s#^root_dir = .*#root_dir = \"$OUT/logs\"#" "$OUT/tables/logger.toml" || exit 1

"$BUILD/bin/fsw" --tables "$OUT/tables" --hil "$LINKS" "${FSW_RT[@]}" >"$OUT/fsw.log" 2>&1 &
FSW_PID=$!
cleanup() { kill -INT "$FSW_PID" 2>/dev/null; wait "$FSW_PID" 2>/dev/null; }
trap cleanup EXIT
# Wait for the executive's "started" event (bounded; a loaded machine starts slowly).
for _ in $(seq 1 300); do
  grep -q "EXEC .* started .* app(s)" "$OUT/fsw.log" && break
  if ! kill -0 "$FSW_PID" 2>/dev/null; then break; fi
  sleep 0.1
done
if ! grep -q "EXEC .* started .* app(s)" "$OUT/fsw.log"; then
  echo "hil: flight software failed to start, see $OUT/fsw.log" >&2
  tail -20 "$OUT/fsw.log" >&2
  exit 1
fi

"$BUILD/bin/bench_sim" --scenario "$SCENARIO" --links "$LINKS" --report "$REPORT" --summary "${BENCH_RT[@]}" \
  | tee "$OUT/bench.log"
RC=${PIPESTATUS[0]}
cleanup
trap - EXIT
echo "hil: flight software log: $OUT/fsw.log, bench log: $OUT/bench.log"
# Real-time health of both ends, so a loaded machine is not mistaken for a flight failure.
grep -E "^bench_sim: (real time|stalls|stall at|motors cut by|telemetry:)" "$OUT/bench.log" | sed 's/^bench_sim:/hil: bench/'
grep -E "^sched: (minor|100.0 Hz)|^sched watch:|^pose: " "$OUT/fsw.log" | sed 's/^/hil: fsw /'
# The flight side's own real-time health: any skipped minor frame, or a frame that started more
# than 20 ms late (the pose stale bound is 50 ms), means the run did not fly in real time.
FSW_SLIPS=$(sed -n 's/^sched: minor frames [0-9]*, slips \([0-9]*\),.*/\1/p' "$OUT/fsw.log" | tail -1)
FSW_LAT=$(sed -n 's/^sched: minor frames .*frame start latency max \([0-9]*\) us.*/\1/p' "$OUT/fsw.log" | tail -1)
FSW_HELD=true
if [ -z "$FSW_SLIPS" ] || [ -z "$FSW_LAT" ]; then
  FSW_HELD=false
  echo "hil: fsw printed no scheduler summary (crashed or killed?): real time unknown"
elif [ "$FSW_SLIPS" -gt 0 ] || [ "$FSW_LAT" -gt 20000 ]; then
  FSW_HELD=false
  echo "hil: fsw REAL TIME NOT HELD: $FSW_SLIPS minor frame(s) skipped, frame start latency max $FSW_LAT us"
fi
BENCH_HELD=true
grep -q "REAL TIME NOT HELD" "$OUT/bench.log" && BENCH_HELD=false
# The report says so too: append the flight side's verdict to the JSON object bench_sim wrote.
if [ -f "$REPORT" ]; then
  sed -i '$ d' "$REPORT"  # the closing brace
  printf ',\n  "fsw_real_time_held": %s,\n  "fsw_slips": %s,\n  "fsw_max_start_latency_us": %s\n}\n' \
    "$FSW_HELD" "${FSW_SLIPS:-null}" "${FSW_LAT:-null}" >> "$REPORT"
  sed -i -z 's/\n,\n  "fsw_real_time_held"/,\n  "fsw_real_time_held"/' "$REPORT"
fi
if [ "$BENCH_HELD" = false ] || [ "$FSW_HELD" = false ]; then
  echo "hil: VERDICT: machine too loaded for real time (bench held: $BENCH_HELD, fsw held: $FSW_HELD) -- rerun on a quieter machine before judging the outcome"
fi
exit $RC
