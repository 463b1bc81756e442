#!/usr/bin/env bash
# The installed package is the product: installs the build tree into a fresh
# prefix, moves the prefix elsewhere (relocatable), and builds examples/ as
# an outside project against it with default flags (no build type, no
# -march), then checks it:
#   - find_package(Catena) + Catena::catena, nothing else;
#   - a model built in code gives the bits `catena accel` prints for the same deck;
#   - the examples' own CTest suite (distributed chain, Rythmos, Pike) passes;
#   - the installed driver runs a deck, plots and renders it with its own
#     scripts, writes its XDMF file and imports a URDF.
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/catena-install.XXXXXX")
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/staged" > "$work/install.log"
mv "$work/staged" "$work/prefix"  # relocated: nothing may point at the old path
prefix="$work/prefix"
test -f "$prefix/lib/cmake/Catena/CatenaConfig.cmake"
test -f "$prefix/lib/cmake/Catena/CatenaConfigVersion.cmake"
test -f "$prefix/include/catena/catena.hpp"
test -f "$prefix/include/catena/version.hpp"
test -x "$prefix/share/catena/plot_results.py"
test -x "$prefix/share/catena/render_results.py"
if grep -rl "$build\|$src" "$prefix/lib/cmake/Catena" > /dev/null; then
  echo "install_test: the installed CMake files name the build or source tree:"
  grep -rn "$build\|$src" "$prefix/lib/cmake/Catena"
  exit 1
fi

# the driver, from the prefix
"$prefix/bin/catena" --version | grep -q "^catena [0-9]*\.[0-9]*\.[0-9]*$"
"$prefix/bin/catena" run "$src/input-decks/pendulum.xml" --output "$work/pendulum.h5" --quiet
"$prefix/bin/catena" plot "$work/pendulum.h5" -o "$work/pendulum.png" > /dev/null
test -s "$work/pendulum.png"
# the poses: the XDMF file beside the results, a rendering with the installed script,
# the XDMF file written again, a URDF imported (where liburdfdom is)
test -s "$work/pendulum.xdmf"
"$prefix/bin/catena" render "$work/pendulum.h5" -o "$work/pendulum-motion.png" > /dev/null
test -s "$work/pendulum-motion.png"
"$prefix/bin/catena" xdmf "$work/pendulum.h5" -o "$work/again.xdmf" > /dev/null
cmp "$work/pendulum.xdmf" "$work/again.xdmf"
cat > "$work/arm.urdf" <<'URDF'
<robot name="arm"><link name="base"/>
  <link name="link"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hinge" type="continuous"><parent link="base"/><child link="link"/><axis xyz="0 1 0"/></joint></robot>
URDF
if "$prefix/bin/catena" import "$work/arm.urdf" -o "$work/arm.xml" 2> "$work/import.log"; then
  "$prefix/bin/catena" accel "$work/arm.xml" > /dev/null
elif ! grep -q "built without liburdfdom" "$work/import.log"; then
  cat "$work/import.log"; exit 1
fi

# the outside project: the folder examples/ copied away from the tree, default flags
cp -r "$src/examples" "$work/examples"
env -u CXXFLAGS -u CFLAGS cmake -S "$work/examples" -B "$work/examples-build" -DCMAKE_PREFIX_PATH="$prefix" \
  > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
if grep -q "march=native" "$work/examples-build/CMakeCache.txt"; then
  echo "install_test: the consumer's own flags name -march=native"; exit 1
fi
cmake --build "$work/examples-build" -j "${JOBS:-2}" > "$work/build.log" 2>&1 || { tail -50 "$work/build.log"; exit 1; }
# nothing of the consumer's build may reach into Catena's source or build tree
if grep -rl -e "$src/" -e "$build/" "$work/examples-build" --include=flags.make --include=link.txt > /dev/null; then
  echo "install_test: the consumer's build uses Catena's tree, not the prefix:"
  grep -rn -e "$src/" -e "$build/" "$work/examples-build" --include=flags.make --include=link.txt | head
  exit 1
fi

"$work/examples-build/model_in_code" > "$work/code.txt"
"$prefix/bin/catena" accel "$src/input-decks/double-pendulum.xml" > "$work/deck.txt"
if ! cmp -s "$work/code.txt" "$work/deck.txt"; then
  echo "install_test: the model built in code and catena accel differ:"; paste "$work/code.txt" "$work/deck.txt"; exit 1
fi
echo "install_test: model in code = catena accel: $(tr '\n' ' ' < "$work/code.txt")"

# Rythmos' RK4 through the Thyra ModelEvaluator against `catena run` of the
# same deck (the same tableau and steps): the last row's q and v
"$work/examples-build/rythmos_integration" "$src/examples/rythmos_deck.xml" "$work/rythmos.txt" > /dev/null
"$prefix/bin/catena" run "$src/examples/rythmos_deck.xml" --output "$work/rythmos.h5" --quiet
/usr/bin/python3 - "$work/rythmos.txt" "$work/rythmos.h5" <<'PY'
import sys
import h5py
import numpy as np
x = np.loadtxt(sys.argv[1])
with h5py.File(sys.argv[2], "r") as f:
    t, q, v = f["time"][-1], f["q"][-1], f["v"][-1]
d = np.abs(x - np.concatenate([q, v])).max()
print(f"install_test: Rythmos RK4 vs catena run at t = {t:g} s: max |difference| {d:.2g}")
sys.exit(0 if x.shape == (q.size + v.size,) and d < 1e-12 else 1)
PY

(cd "$work/examples-build" && ctest --output-on-failure -j "${JOBS:-2}")
echo "install_test: the installed package works from $prefix"
