#!/usr/bin/env bash
# Scale-out of the hybrid method (issue 14, bench/README.md "Scale-out"):
# one evaluation of the Fig. 4 chain with P balanced subchains on P MPI ranks
# (the state distributed, as `catena run` does) against the uncut chain on one
# rank, for P = 1, 2, 4, 8, 16 (only up to the cores there are) and N = 1024
# and 4096, each rank bound to a core of its own; then the emulation of the
# same machine (its own ping-pong alpha, beta and one-process phases,
# bench/emulate_scale.py) beside it.
#
#   scripts/scale-out.sh [OUT_DIR]        (default bench/results/scale-out-HOST)
#   BUILD_DIR=build REPS=3 MAX_P=16 scripts/scale-out.sh
#
# Writes OUT_DIR/scale-out.csv (catena-bench-hybrid ranks rows: speedup of
# the evaluation and of an RK4 step, REPS repetitions alternating the sizes),
# scale-out-phases.csv, machine.txt, and the emulation's files (scale-*.csv,
# scale-emulated.png with the measured speedups as squares, scale-gantt.png).
# Build first with -DCATENA_NATIVE=ON (bench/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/bench"
out="${1:-bench/results/scale-out-$(hostname -s)}"
reps="${REPS:-3}"
cores=$(nproc)
maxp="${MAX_P:-16}"
mkdir -p "$out"
for exe in catena-bench-hybrid catena-bench-scale catena-bench-pingpong; do
  [[ -x "$bin/$exe" ]] || { echo "scale-out.sh: $bin/$exe is missing (build first)" >&2; exit 1; }
done
root=()
[[ $(id -u) == 0 ]] && root=(--allow-run-as-root)
# one rank per core, bound: no --oversubscribe (Open MPI then refuses P > cores)
bound=(mpirun "${root[@]}" --bind-to core --map-by core)
{ lscpu | grep -E "Model name|^CPU\(s\)|Thread|Socket" || true; date -u +"%Y-%m-%d %H:%M UTC"; uptime; } > "$out/machine.txt"

ps=()
for p in 1 2 4 8 16; do
  (( p <= cores && p <= maxp )) && ps+=("$p")
done
echo "== scale-out on $cores cores: P = ${ps[*]}, N = 1024 4096, $reps repetitions"
rm -f "$out/scale-out.csv" "$out/scale-out-phases.csv"
for rep in $(seq "$reps"); do
  for n in 1024 4096; do
    for p in "${ps[@]}"; do
      "${bound[@]}" -np "$p" "$bin/catena-bench-hybrid" ranks --bodies "$n" --state distributed \
        --out "$out/scale-out.csv" --phases-out "$out/scale-out-phases.csv" | grep -v "^  rank"
    done
  done
done

echo "== the emulation of this machine: ping-pong (2 bound ranks), one-process phases"
"${bound[@]}" -np 2 "$bin/catena-bench-pingpong" --out "$out/pingpong.csv" --fit-out "$out/pingpong-fit.csv"
rm -f "$out"/scale-ranks.csv "$out"/scale-cuts.csv "$out"/scale-solve.csv
for n in 1024 4096; do
  for prefix in 0 1; do
    "$bin/catena-bench-scale" phases --system chain --bodies "$n" --max-ranks 64 --prefix "$prefix" \
      --out "$out/scale-ranks.csv" --cuts-out "$out/scale-cuts-$prefix.csv" --solve-out "$out/scale-solve-$prefix.csv"
  done
done
mv "$out/scale-cuts-1.csv" "$out/scale-cuts.csv"
mv "$out/scale-solve-1.csv" "$out/scale-solve.csv"
rm -f "$out/scale-cuts-0.csv" "$out/scale-solve-0.csv"
/usr/bin/python3 bench/emulate_scale.py "$out"

# measured beside emulated, one line per (N, P): medians over the repetitions
/usr/bin/python3 - "$out" <<'EOF'
import csv, os, sys
out = sys.argv[1]
meas = list(csv.DictReader(open(os.path.join(out, "scale-out.csv"))))
emu = {(int(r["bodies"]), int(r["np"])): r for r in csv.DictReader(open(os.path.join(out, "scale-emulated.csv")))
       if r["system"] == "chain"}
with open(os.path.join(out, "scale-out-vs-emulated.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["bodies", "ranks", "measured_speedup_median", "measured_efficiency", "emulated_speedup",
                "measured_over_emulated"])
    for n, p in sorted({(int(r["bodies"]), int(r["ranks"])) for r in meas}):
        s = sorted(float(r["speedup"]) for r in meas if int(r["bodies"]) == n and int(r["ranks"]) == p)
        m = s[len(s) // 2]
        e = float(emu[(n, p)]["branch_speedup"]) if (n, p) in emu else float("nan")
        w.writerow([n, p, f"{m:.3f}", f"{m / p:.3f}", f"{e:.3f}", f"{m / e:.3f}"])
        print(f"N = {n:5d}, P = {p:2d}: measured {m:5.2f}x (efficiency {m / p:4.2f}), emulated {e:5.2f}x")
EOF
echo "wrote $out"
