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
# Real-time priority for both bench processes when allowed (root / CAP_SYS_NICE), as on the
# board; without it a loaded machine starves the links and the pose goes stale for real.
RT=""
if chrt -f 10 true 2>/dev/null; then RT="chrt -f 10"; fi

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

$RT "$BUILD/bin/fsw" --tables "$OUT/tables" --hil "$LINKS" >"$OUT/fsw.log" 2>&1 &
FSW_PID=$!
cleanup() { kill -INT "$FSW_PID" 2>/dev/null; wait "$FSW_PID" 2>/dev/null; }
trap cleanup EXIT
sleep 0.5
if ! kill -0 "$FSW_PID" 2>/dev/null; then
  echo "hil: flight software failed to start, see $OUT/fsw.log" >&2
  tail -20 "$OUT/fsw.log" >&2
  exit 1
fi

$RT "$BUILD/bin/bench_sim" --scenario "$SCENARIO" --links "$LINKS" --report "$REPORT" --summary
RC=$?
cleanup
trap - EXIT
echo "hil: flight software log: $OUT/fsw.log"
exit $RC
