#!/usr/bin/env bash
# Runs Catena's benchmarks and writes CSV files and plots under bench/results/.
# Build first (scripts/build.sh). Ratios are meaningful within one run only:
# the machine is shared, so every comparison here is measured in one go.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/bench"
out=bench/results
mkdir -p "$out"
mpirun=(mpirun --allow-run-as-root --oversubscribe)
lscpu | grep -E "Model name|^CPU\(s\)" > "$out/machine.txt" || true
date -u +"%Y-%m-%d %H:%M UTC" >> "$out/machine.txt"

echo "== O(n) recursion on the Fig. 4 chain, N = 2..4096"
"$bin/catena-bench-recursion" --out "$out/recursion.csv"
"$bin/catena-bench-recursion" --method mass-matrix --max-bodies 512 --out "$out/recursion-mass-matrix.csv"

echo "== cost of one evaluation vs number of cuts (1024-body chain, one rank)"
rm -f "$out/hybrid-cuts.csv"
"$bin/catena-bench-hybrid" cuts --bodies 1024 --out "$out/hybrid-cuts.csv"

echo "== Belos iterations per solve vs hold order (256-body chain, 0.1 s of RK4)"
rm -f "$out/hybrid-holds.csv"
"$bin/catena-bench-hybrid" holds --bodies 256 --out "$out/hybrid-holds.csv"

echo "== one cut on 2 ranks vs the uncut chain on 1 rank"
rm -f "$out/hybrid-ranks.csv"
for n in 1024 4096; do
  "${mpirun[@]}" -np 2 "$bin/catena-bench-hybrid" ranks --bodies "$n" --out "$out/hybrid-ranks.csv"
done

/usr/bin/python3 bench/plot_bench.py "$out"

echo "== side by side with MuJoCo, Simbody, DART, KDL, Bullet (optional build in build-peers)"
scripts/install-deps.sh --peers
scripts/run-peer-benchmarks.sh
echo "results in $out"
