#!/usr/bin/env bash
# A CI job (.ci/run): Catena under AddressSanitizer and UndefinedBehaviorSanitizer.
# Configures build-asan (or $BUILD_DIR) as a portable RelWithDebInfo build
# with -DCATENA_SANITIZE=address,undefined and no benchmarks, builds it and
# runs the tests labelled sanitizer ($LABELS) with the sanitizer
# environment CMake puts on each test (cmake/CatenaSanitize.cmake). Any
# ASan, LSan or UBSan report fails its test. Extra arguments go to CMake.
# The compiler is clang ($SANITIZE_CC, $SANITIZE_CXX to change it): GCC 12
# with -fsanitize=undefined takes 573 s on Dynamics_Recursive.cpp at -O2
# against clang's 26 s, which alone would not fit CI's time
# (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${JOBS:-2}"
dir="${BUILD_DIR:-build-asan}"
# the tests labelled `sanitizer`: every unit and regression test but those
# cmake/CatenaSanitize.cmake leaves out (CATENA_SANITIZE_SKIP, with reasons)
labels="${LABELS:-sanitizer}"
mkdir -p "$dir"
cmake -S . -B "$dir" -DCMAKE_C_COMPILER="$(command -v "${SANITIZE_CC:-clang}")" -DCMAKE_CXX_COMPILER="$(command -v "${SANITIZE_CXX:-clang++}")" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCATENA_SANITIZE=address,undefined \
      -DCATENA_NATIVE=OFF -DCATENA_BUILD_BENCH=OFF -DCATENA_CHECKS=ON "$@" > "$dir/configure.log" 2>&1 \
  || { cat "$dir/configure.log"; exit 1; }
start=$SECONDS
cmake --build "$dir" -j "$jobs"
echo "run-sanitizers: built in $((SECONDS - start)) s"
cd "$dir"
start=$SECONDS
ctest --output-on-failure -j "$jobs" -L "$labels"
echo "run-sanitizers: ctest -L '$labels' in $((SECONDS - start)) s"
