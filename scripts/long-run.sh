#!/usr/bin/env bash
# A long run with its resident memory sampled: 10^6 fixed RK4 steps of the
# 32-body spatial chain (spatial-chain-32.xml, Time Step 1e-3, Final Time
# 1000 s, a row every second), VmRSS read from /proc every 0.5 s. Prints the
# samples' first (after a second of start-up), last, smallest and largest,
# and fails if the last exceeds
# the first by more than 10 MB (docs/reliability.md, "Long runs").
# usage: scripts/long-run.sh [CATENA] [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
catena="${1:-build/src/catena}"
steps="${2:-1000000}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
final=$(awk -v n="$steps" 'BEGIN { printf "%.6g", n * 1e-3 }')
sed -e 's|<ParameterList name="Time Integration">|<ParameterList name="Time Integration"><Parameter name="Method" type="string" value="Runge-Kutta 4"/><Parameter name="Time Step" type="double" value="1e-3"/>|' \
    -e "s|name=\"Final Time\" type=\"double\" value=\"2.0\"|name=\"Final Time\" type=\"double\" value=\"$final\"|" \
    -e 's|name="Interval" type="double" value="0.02"|name="Interval" type="double" value="1.0"|' \
    input-decks/spatial-chain-32.xml > "$work/long.xml"
start=$(date +%s.%N)
"$catena" run "$work/long.xml" --output "$work/long.h5" --quiet &
pid=$!
samples=()
while kill -0 "$pid" 2> /dev/null; do
  rss=$(awk '/^VmRSS/ { print $2 }' "/proc/$pid/status" 2> /dev/null || true)
  [ -n "$rss" ] && samples+=("$rss")
  [ -n "${LONG_RUN_TRACE:-}" ] && echo "rss $rss"
  sleep 0.5
done
wait "$pid"
end=$(date +%s.%N)
printf '%s\n' "${samples[@]}" | awk -v steps="$steps" -v wall="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" '
  NR <= 2 { next }  # the process is still starting (exec, MPI, Kokkos)
  NR == 3 { first = $1; lo = $1; hi = $1 }
  { last = $1; if ($1 < lo) lo = $1; if ($1 > hi) hi = $1 }
  END {
    printf "long run: %d RK4 steps in %.1f s; %d VmRSS samples after start-up: first %.1f MB, last %.1f MB, min %.1f MB, max %.1f MB\n",
           steps, wall, NR - 2, first / 1024, last / 1024, lo / 1024, hi / 1024
    exit (last - first > 10240)
  }'
