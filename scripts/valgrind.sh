#!/usr/bin/env bash
# Runs a few example decks under valgrind's memcheck and requires zero
# errors (docs/reliability.md). Builds the driver in build-valgrind (or
# $BUILD_DIR; an existing build folder is used as it is, if it has
# src/catena): portable (CATENA_NATIVE=OFF: valgrind cannot run every
# -march=native instruction) and RelWithDebInfo. Each deck is copied to a
# temporary folder with its Final Time capped at $FINAL_TIME (default 0.02 s)
# and output every 0.01 s; the loop decks run once more projecting onto
# their constraints (the redundant-loop solves). Open MPI's own suppression
# file and tests/sanitizers/valgrind.supp (noise of the uninstrumented
# Debian libraries, each entry with its reason) hide what is not Catena's.
#   usage: scripts/valgrind.sh [DECK.xml...]     (default: every example XML deck but compare-solvers)
# Prints each run's error summary; exits 1 if any run has an error.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
jobs="${JOBS:-2}"
dir="${BUILD_DIR:-build-valgrind}"
final="${FINAL_TIME:-0.02}"
if [ ! -x "$dir/src/catena" ] || [ "$dir" = build-valgrind ]; then
  mkdir -p "$dir"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCATENA_NATIVE=OFF -DCATENA_BUILD_TESTS=OFF \
        -DCATENA_BUILD_BENCH=OFF -DCATENA_BUILD_EXAMPLES=OFF > "$dir/configure.log" 2>&1 \
    || { cat "$dir/configure.log"; exit 1; }
  cmake --build "$dir" -j "$jobs" --target catena
fi
catena="$(cd "$dir" && pwd)/src/catena"
decks=("$@")
if [ ${#decks[@]} -eq 0 ]; then
  # every example XML deck but compare-solvers (a `catena compare` deck)
  for d in input-decks/*.xml; do
    [ "$(basename "$d")" = compare-solvers.xml ] || decks+=("$d")
  done
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/catena-valgrind.XXXXXX")
trap 'rm -rf "$work"' EXIT

# a copy of deck $1 with the Final Time capped and output every 0.01 s; $2 = project: also projecting
capped() {
  local in=$1 out=$2 project=${3:-}
  sed -E -e "s|(<Parameter name=\"Final Time\" type=\"double\" value=\")[^\"]*\"|\1$final\"|" \
         -e "s|(<Parameter name=\"Interval\" type=\"double\" value=\")[^\"]*\"|\10.01\"|" "$in" > "$out"
  if [ -n "$project" ]; then
    local p='<Parameter name="Projection" type="string" value="Positions and Velocities"/>'
    if grep -q '<ParameterList name="Constraint Stabilization">' "$out"; then
      sed -i -e '/<Parameter name="Projection"/d' \
             -e "s|<ParameterList name=\"Constraint Stabilization\">|&$p|" "$out"
    else
      # before the root list's closing tag (the last line that has one)
      local last; last=$(grep -n '</ParameterList>' "$out" | tail -1 | cut -d: -f1)
      sed -i "${last}i <ParameterList name=\"Constraint Stabilization\">$p</ParameterList>" "$out"
    fi
  fi
}

runs=()
for d in "${decks[@]}"; do
  name=$(basename "$d" .xml)
  capped "$d" "$work/$name.xml"
  runs+=("$name")
  if grep -q '"Loop Joints"' "$d"; then
    capped "$d" "$work/$name-projected.xml" project
    runs+=("$name-projected")
  fi
done

total=0
bad=0
printf '%-34s %8s %9s %7s\n' deck errors contexts seconds
for name in "${runs[@]}"; do
  log="$work/$name.valgrind"
  start=$SECONDS
  rc=0
  valgrind --tool=memcheck --error-exitcode=1 --track-origins=yes --num-callers=30 \
           --suppressions=/usr/share/openmpi/openmpi-valgrind.supp \
           --suppressions="$src/tests/sanitizers/valgrind.supp" --log-file="$log" \
           "$catena" run "$work/$name.xml" --output "$work/$name.h5" --quiet --overwrite \
           > "$work/$name.out" 2>&1 || rc=$?
  summary=$(grep "ERROR SUMMARY" "$log" | tail -1)
  errors=$(echo "$summary" | sed -E 's/.*ERROR SUMMARY: ([0-9,]+) errors? from ([0-9,]+) contexts?.*/\1/' | tr -d ,)
  contexts=$(echo "$summary" | sed -E 's/.*ERROR SUMMARY: ([0-9,]+) errors? from ([0-9,]+) contexts?.*/\2/' | tr -d ,)
  printf '%-34s %8s %9s %7s\n' "$name" "${errors:-?}" "${contexts:-?}" "$((SECONDS - start))"
  if [ "$rc" -ne 0 ] || [ "${errors:-1}" != 0 ]; then
    bad=$((bad + 1))
    echo "--- $name: catena exit $rc"; tail -5 "$work/$name.out"
    grep -A30 -m3 -E "^==[0-9]+== (Invalid|Conditional|Use of|Syscall|Mismatched|Source and)" "$log" | head -90
    cp "$log" "${TMPDIR:-/tmp}/catena-valgrind-$name.log" && echo "(log: ${TMPDIR:-/tmp}/catena-valgrind-$name.log)"
  fi
  total=$((total + ${errors:-0}))
done
echo "valgrind: ${#runs[@]} runs, $total errors, $bad run(s) with errors"
[ "$bad" -eq 0 ]
