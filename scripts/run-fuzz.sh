#!/usr/bin/env bash
# Fuzzes the deck reader: builds tests/fuzz's libFuzzer target with clang
# (ASan + UBSan + coverage, static libraries, only catena_decks and what it
# needs) in build-fuzz (or $BUILD_DIR) and runs it for SECONDS (default 60)
# on the example decks as seeds, with tests/fuzz/deck.dict.
#   usage: scripts/run-fuzz.sh [SECONDS] [extra libFuzzer flags...]
# The corpus grows in $BUILD_DIR/fuzz-corpus (kept between runs of one build
# folder); a crash, leak, timeout (10 s) or allocation past 2 GB stops the
# run and leaves its input in $BUILD_DIR/fuzz-artifacts/. Exits non-zero
# then, zero otherwise; prints the execution count either way.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
jobs="${JOBS:-2}"
dir="${BUILD_DIR:-build-fuzz}"
mkdir -p "$dir"
cmake -S . -B "$dir" -DCMAKE_C_COMPILER="$(command -v clang)" -DCMAKE_CXX_COMPILER="$(command -v clang++)" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCATENA_FUZZ=ON -DCATENA_NATIVE=OFF -DBUILD_SHARED_LIBS=OFF \
      -DCATENA_BUILD_TESTS=OFF -DCATENA_BUILD_BENCH=OFF -DCATENA_BUILD_EXAMPLES=OFF > "$dir/configure.log" 2>&1 \
  || { cat "$dir/configure.log"; exit 1; }
start=$SECONDS
cmake --build "$dir" -j "$jobs" --target catena-fuzz-deck
echo "run-fuzz: built in $((SECONDS - start)) s"

corpus="$dir/fuzz-corpus"
artifacts="$dir/fuzz-artifacts"
mkdir -p "$corpus" "$artifacts"
log="$dir/fuzz.log"
set +e
# the suppressions of the sanitizer build (none concern the reader today)
LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0" \
UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp" \
  "$dir/tests/fuzz/catena-fuzz-deck" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -dict=tests/fuzz/deck.dict -artifact_prefix="$artifacts/" -print_final_stats=1 "$@" \
  "$corpus" "$dir/tests/fuzz/seed-corpus" > "$log" 2>&1
rc=$?
set -e
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
[ -n "$runs" ] || runs=$(sed -n 's/^#\([0-9]*\).*/\1/p' "$log" | tail -1)
found=$(find "$artifacts" -type f | wc -l)
echo "run-fuzz: ${runs:-?} executions in ${seconds} s (limit), exit $rc, $found input(s) in $artifacts, corpus $(find "$corpus" -type f | wc -l) files"
if [ "$rc" -ne 0 ]; then
  grep -E "ERROR|SUMMARY|Test unit written|deadly signal|out-of-memory|timeout" "$log" | head -20 || true
  echo "run-fuzz: full log in $log"
fi
exit "$rc"
