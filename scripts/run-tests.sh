#!/usr/bin/env bash
# Builds Catena and runs the whole test suite (unit, regression and MPI tests).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
cd build
ctest --output-on-failure -j "${JOBS:-2}"
