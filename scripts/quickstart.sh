#!/usr/bin/env bash
# On a fresh Debian 12 machine: install the dependencies, build, run the
# 32-body spatial chain deck, plot its results and draw its motion.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p results
./build/src/catena info input-decks/spatial-chain-32.xml
./build/src/catena run input-decks/spatial-chain-32.xml --output results/spatial-chain-32.h5 --overwrite
./build/src/catena plot results/spatial-chain-32.h5 -o results/spatial-chain-32.png
./build/src/catena render results/spatial-chain-32.h5 -o results/spatial-chain-32-motion.png
echo "quickstart: results in results/spatial-chain-32.h5 (open results/spatial-chain-32.xdmf in ParaView),"
echo "            plot in results/spatial-chain-32.png, the motion in results/spatial-chain-32-motion.png"
