#!/usr/bin/env bash
# Runs Catena's benchmarks and writes CSV files and plots under bench/results/.
# Build first, tuned for this CPU as bench/README.md's numbers are:
#   BUILD_DIR=build-native scripts/build.sh -DCATENA_NATIVE=ON -DBUILD_SHARED_LIBS=OFF
#   BUILD_DIR=build-native scripts/run-benchmarks.sh
# (the default build is portable and shared). Ratios are meaningful within one run only:
# the machine is shared, so every comparison here is measured in one go.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/bench"
out=bench/results
mkdir -p "$out"
mpirun=(mpirun --allow-run-as-root --oversubscribe)
# two ranks on the two cores are not oversubscribed: without the flag Open MPI
# binds each rank to a core, and the timings are steadier
mpirun_bound=(mpirun --allow-run-as-root)
lscpu | grep -E "Model name|^CPU\(s\)" > "$out/machine.txt" || true
date -u +"%Y-%m-%d %H:%M UTC" >> "$out/machine.txt"

echo "== O(n) recursion on the Fig. 4 chain, N = 2..4096"
"$bin/catena-bench-recursion" --out "$out/recursion.csv"
"$bin/catena-bench-recursion" --method mass-matrix --max-bodies 512 --out "$out/recursion-mass-matrix.csv"
"$bin/catena-bench-recursion" --method passes --out "$out/recursion-passes.csv"

echo "== cost of one evaluation vs number of cuts (1024-body chain, one rank)"
rm -f "$out/hybrid-cuts.csv"
"$bin/catena-bench-hybrid" cuts --bodies 1024 --out "$out/hybrid-cuts.csv"

echo "== one cut on 2 ranks vs the uncut chain on 1 rank (3 repetitions: MPI timings on 2 shared cores scatter)"
# the driver's way (each rank integrates its share of the state; the proximal
# rank forms the cut's parent state first and the distal one waits for it),
# the state on every rank (the distal rank forms that state from the path,
# pose cost 0.06), and the distal rank sweeping in its base's frame
# meanwhile, alternately
rm -f "$out/hybrid-ranks.csv" "$out/hybrid-ranks-phases.csv"
for rep in 1 2 3; do
  for n in 1024 4096; do
    for variant in "--state distributed" "--state replicated" "--relative-poses 1"; do
      # shellcheck disable=SC2086
      "${mpirun_bound[@]}" -np 2 "$bin/catena-bench-hybrid" ranks --bodies "$n" $variant \
        --out "$out/hybrid-ranks.csv" --phases-out "$out/hybrid-ranks-phases.csv"
    done
    # Gamma summed on every rank, as before the elimination over the ranks (issue 14)
    "${mpirun_bound[@]}" -np 2 "$bin/catena-bench-hybrid" ranks --bodies "$n" --state distributed --direct "Summed LDLT" \
      --out "$out/hybrid-ranks.csv" --phases-out "$out/hybrid-ranks-phases.csv"
  done
done

# ---- the paper's section III (bench/README.md, "Reproducing the paper") ----
paper="$bin/catena-bench-paper"
fig5="$bin/catena-bench-fig5"

echo "   ($SECONDS s so far)"
echo "== MPI ping-pong: alpha and beta of the paper's Table 1"
"${mpirun[@]}" -np 2 "$bin/catena-bench-pingpong" --out "$out/pingpong.csv" --fit-out "$out/pingpong-fit.csv"

echo "   ($SECONDS s so far)"
echo "== Fig. 4: one evaluation vs N along RK4 trajectories (state-space, descriptor, hybrid)"
rm -f "$out/paper-fig4.csv"
"$paper" fig4 --max-bodies 4096 --out "$out/paper-fig4.csv"

echo "   ($SECONDS s so far)"
echo "== CG iterations per solve vs N: hold orders and preconditioners"
rm -f "$out/paper-iterations.csv"
# 10 RK4 steps (40 solves) for every N: from rest, and from random joint speeds of
# +-0.5 rad/s (the Fig. 4 deck's state; longer runs of it diverge at N = 2048)
for speed in 0 0.5; do
  for n in 32 64 128 256 512 1024; do
    "$paper" iterations --bodies "$n" --speed "$speed" --holds 0,1,2 --preconditioners jacobi \
      --out "$out/paper-iterations.csv"
    "$paper" iterations --bodies "$n" --speed "$speed" --holds 0 --preconditioners sgs,block,chebyshev,riluk,ilut \
      --out "$out/paper-iterations.csv"
  done
  for n in 2048 4096; do
    "$paper" iterations --bodies "$n" --speed "$speed" --holds 0 --preconditioners jacobi --out "$out/paper-iterations.csv"
  done
done

echo "   ($SECONDS s so far)"
echo "== Fig. 5: emulated N_P = 1..64 from one-process phases, measured on 1 and 2 MPI ranks"
rm -f "$out"/fig5-*.csv
for n in 32 1024; do
  "$fig5" phases --bodies "$n" --max-ranks 64 --out "$out/fig5-phases.csv" --ranks-out "$out/fig5-ranks.csv"
  for np in 1 2; do
    "${mpirun[@]}" -np "$np" "$fig5" measure --bodies "$n" --steps $(( n >= 1024 ? 4 : 40 )) \
      --out "$out/fig5-measure.csv"
  done
done
/usr/bin/python3 bench/emulate_fig5.py "$out"

echo "   ($SECONDS s so far)"
echo "== scale-out (issue 14): each rank's work for N_P = 1..64 from one process, emulated (bench/README.md, Scale-out)"
rm -f "$out"/scale-ranks.csv "$out"/scale-cuts*.csv "$out"/scale-solve*.csv
for system in chain tree; do
  for n in 1024 4096 16384; do
    for prefix in 1 0; do
      cg=0
      [[ $prefix == 1 && $n -le 4096 ]] && cg=1
      "$bin/catena-bench-scale" phases --system "$system" --bodies "$n" --max-ranks 64 --prefix "$prefix" --cg "$cg" \
        --out "$out/scale-ranks.csv" --cuts-out "$out/scale-cuts-$prefix.csv" --solve-out "$out/scale-solve-$prefix.csv"
    done
  done
done
mv "$out/scale-cuts-1.csv" "$out/scale-cuts.csv"
mv "$out/scale-solve-1.csv" "$out/scale-solve.csv"
rm -f "$out/scale-cuts-0.csv" "$out/scale-solve-0.csv"
/usr/bin/python3 bench/emulate_scale.py "$out"

echo "   ($SECONDS s so far)"
echo "== branched systems (section III.C): star and binary trees, Gamma with and without RCM"
rm -f "$out/paper-branched.csv" "$out/gamma-pattern.csv"
for n in 16 32 64 128; do
  "$paper" branched --system star --bodies "$n" --out "$out/paper-branched.csv"
done
for n in 15 63 255 1023; do
  pattern=()
  [ "$n" = 63 ] && pattern=(--pattern "$out/gamma-pattern.csv")
  "$paper" branched --system tree --bodies "$n" "${pattern[@]}" --out "$out/paper-branched.csv"
done

echo "   ($SECONDS s so far)"
echo "== the N four-bar ladder (issue 12): cost per evaluation, 20 s runs at three tolerances"
/usr/bin/python3 bench/four_bar_ladder.py "${BUILD_DIR:-build}/src/catena" --n 10,20,40,80 --before-runs "" \
  --runs 10,20,40,80 --solvers direct,cg-cut-blocks,cg-rank-ldlt --tolerances 1e-6,1e-8,1e-10 --timeout 30 \
  --out "$out/four-bar-ladder.csv"

/usr/bin/python3 bench/plot_bench.py "$out"

echo "== side by side with MuJoCo, Simbody, DART, KDL, Bullet (optional build in build-peers)"
scripts/install-deps.sh --peers
scripts/run-peer-benchmarks.sh
echo "results in $out ($SECONDS s)"
