#!/usr/bin/env python3
"""The N four-bar ladder (scripts/four-bar-ladder.py) against its
one-degree-of-freedom reduction J phi'' = -G cos(phi) (derived in that
script): the tip of the first crank, (cos phi, sin phi), within 1e-3 of the
reduction at every output row through t = 20 s, through every singular
position on the way (phi = k pi: every crank and coupler on one line; the
crank turns past 20 pi), with the sparse direct solve and with Belos CG, at a
tolerance of 1e-8 and the deck's Baumgarte gains (50/s); and no crank off
the first one's angle (a fold of a parallelogram at a singular position is a
switch to another branch). Measured: 2.4e-5 with either solver, every crank
within 1e-8 of the first (bench/README.md, "20 s runs by tolerance"). Also:
the 3N redundant rows of Gamma (the loop joints' rows out of the plane, never
formed: Model_PlanarLoops.hpp) are named by `catena info` and in the results
file, and Gamma has the 2N in-plane rows.

usage: four_bar_ladder_test.py CATENA_EXECUTABLE SOURCE_DIR
"""
import importlib.util
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CATENA, SRC = sys.argv[1], sys.argv[2]
spec = importlib.util.spec_from_file_location("ladder", os.path.join(SRC, "scripts", "four-bar-ladder.py"))
ladder = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ladder)
TMP = tempfile.mkdtemp(prefix="catena-ladder-")
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = passed + bool(cond), failed + (not cond)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def run(n, solver, final_time, tolerance=1e-8):
    deck = os.path.join(TMP, f"ladder-{n}-{solver.replace(' ', '_')}.xml")
    with open(deck, "w") as f:
        f.write(ladder.deck(n, final_time=final_time, solver=solver, tolerance=tolerance))
    out = deck.replace(".xml", ".h5")
    p = subprocess.run([CATENA, "run", deck, "--output", out, "--quiet"], capture_output=True, text=True)
    return deck, out, p


N, T = 10, 20.0
for solver in ["Direct", "Pseudo Block CG"]:
    deck, out, p = run(N, solver, T)
    check(f"N = {N}, {solver}: the run ends well", p.returncode == 0, p.stderr[-2000:])
    if p.returncode != 0:
        continue
    with h5py.File(out, "r") as h:
        names = [s.decode() if isinstance(s, bytes) else s for s in h["model/coordinate_names"][()]]
        t = h["time"][()]
        phi = h["q"][()][:, names.index("hinge0.q0")]
        cranks = np.array([h["q"][()][:, names.index(f"hinge{i}.q0")] for i in range(N + 1)])
        dropped = [s.decode() if isinstance(s, bytes) else s for s in h["cuts/dropped_rows"][()]] \
            if "cuts/dropped_rows" in h else []
        singular = h["solver/singular_solves"][()][-1] if "solver/singular_solves" in h else -1
    ref = np.array(ladder.four_bar_ladder_reference(N, list(t)))
    err = np.hypot(np.cos(phi) - np.cos(ref), np.sin(phi) - np.sin(ref))
    check(f"N = {N}, {solver}: rows to t = {T}", abs(t[-1] - T) < 1e-12, f"last row at {t[-1]}")
    # the run passes a singular position (phi = k pi: aligned) every half turn
    check(f"N = {N}, {solver}: the crank turns past 20 pi (twenty singular positions)", ref.max() > 20 * math.pi,
          f"max phi {ref.max()}")
    fold = float(np.abs(np.sin(cranks - cranks[0])).max())
    check(f"N = {N}, {solver}: every crank at the first one's angle (max |sin| of the difference {fold:.1e})",
          fold < 1e-6)
    check(f"N = {N}, {solver}: the first crank's tip within 1e-3 of the 1-DOF reduction (max {err.max():.2e})",
          err.max() < 1e-3, f"worst at t = {t[err.argmax()]}")
    check(f"N = {N}, {solver}: the results name the {3 * N} dropped rows of Gamma",
          len(dropped) == 3 * N and all(" row " in d for d in dropped), f"{len(dropped)}: {dropped[:4]}")
    print(f"  N = {N}, {solver}: max tip error {err.max():.3e}, singular solves {singular}")

deck, out, p = run(N, "Direct", 0.01)
info = subprocess.run([CATENA, "info", deck], capture_output=True, text=True)
check("catena info names the dropped rows", info.returncode == 0 and
      f"redundant     {3 * N} of {5 * N} rows of Gamma dropped ({2 * N} kept): {3 * N} out of the plane" in info.stdout
      and "'coupler0-crank1' out-of-plane row 1 of 3" in info.stdout and f"Gamma         {2 * N} rows" in info.stdout,
      info.stdout + info.stderr)

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
