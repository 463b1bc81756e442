#!/usr/bin/env bash
# Side by side with the peers: configures and builds catena-bench-peers
# (-DCATENA_PEERS=ON) in BUILD_DIR (default build-peers), runs it and writes
# bench/results/peers.csv and peers.png. Needs the Debian packages
# libmujoco-dev libsimbody-dev libdart-dev liborocos-kdl-dev libbullet-dev
# (engines not installed are skipped). The run takes about 2 minutes, plus
# the build; slow cases are capped by the program (Bench_Peers.cpp).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build-peers}"
out=bench/results
mkdir -p "$out"
mkdir -p "$build"
cmake -S . -B "$build" -DCATENA_PEERS=ON > "$build/peers-configure.log" 2>&1 ||
  { cat "$build/peers-configure.log"; exit 1; }
grep "peers:" "$build/peers-configure.log" || true
cmake --build "$build" -j2 --target catena-bench-peers peers_fourbar_test
lscpu | grep -E "Model name|^CPU\(s\)" > "$out/machine-peers.txt" || true
date -u +"%Y-%m-%d %H:%M UTC" >> "$out/machine-peers.txt"
# the machine is shared: the load says how far to trust the medians
echo "load average before the run: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/machine-peers.txt"

echo "== peers: chain, star, binary tree, N = 8..4096"
"$build/bench/peers/catena-bench-peers" --out "$out/peers.csv"
echo "load average after the run: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/machine-peers.txt"
/usr/bin/python3 bench/peers/plot_peers.py "$out"

echo "== closed loop: Catena's four-bar against Simbody's (q̈ and the loop force)"
"$build/bench/peers/peers_fourbar_test" | tee "$out/peers-fourbar.txt" | grep -E "Catena vs Simbody|PASSED|FAILED"
