#!/usr/bin/env bash
# Configures and builds Catena in build/ (or $BUILD_DIR; Release, -j2 by
# default); extra arguments go to CMake (e.g. -DCATENA_NATIVE=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${JOBS:-2}"
dir="${BUILD_DIR:-build}"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build "$dir" -j "$jobs"
