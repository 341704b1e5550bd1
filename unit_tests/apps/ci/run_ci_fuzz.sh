#!/usr/bin/env bash
# Bounded libFuzzer run of the command ingest parser, for make test.
# Compiles only the parser sources with clang (small build, ~10 s) into OUT_DIR and fuzzes
# for SECONDS seconds with ASan+UBSan. Longer runs: make fuzz (FSW_FUZZ_SECONDS).
# usage: run_ci_fuzz.sh SOURCE_ROOT OUT_DIR [SECONDS]
set -euo pipefail
src="$1"; out="$2"; secs="${3:-20}"
mkdir -p "$out/corpus"
bin="$out/ci_ingest_fuzzer"
sources=("$src/apps/ci/ci_ingest_fuzzer.cpp" "$src/apps/ci/ci_auth.cpp" "$src/apps/ci/ci_validator.cpp" "$src/fsw/src/msg.cpp")
if [[ ! -x "$bin" ]] || [[ -n "$(find "${sources[@]}" "$src/apps/ci/ci_validator.hpp" "$src/apps/ci/ci_auth.hpp" "$src/fsw/include/fsw/msg.hpp" "$src/fsw/include/fsw/byte_order.hpp" -newer "$bin")" ]]; then
  clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    -I"$src/apps/ci" -I"$src/fsw/include" "${sources[@]}" -lsodium -o "$bin"
fi
# Seed corpus: a valid unauthenticated no-op and a truncated header.
printf '\x18\x80\xc0\x00\x00\x01\x00\x66' > "$out/corpus/noop"
printf '\x18\x80\xc0' > "$out/corpus/short"
ASAN_OPTIONS="quarantine_size_mb=16:${ASAN_OPTIONS:-}" "$bin" -max_total_time="$secs" -print_final_stats=1 -max_len=600 "$out/corpus" 2>&1 | tail -n 25
