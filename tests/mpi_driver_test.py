#!/usr/bin/env python3
"""The catena driver under mpirun: every hybrid deck at 1, 2, 3 and 4 ranks.

usage: mpi_driver_test.py CATENA SOURCE_DIR MPIEXEC

qdd from `catena accel` on P ranks must equal the uncut O(n) recursion on one
rank, and `catena run` on P ranks must write the same trajectory and cut loads
as on one rank, to the solver tolerance. Prints 'N passed, N failed'.
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CATENA, SRC, MPIEXEC = sys.argv[1], sys.argv[2], sys.argv[3]
DECKS = os.path.join(SRC, "input-decks")
TMP = tempfile.mkdtemp(prefix="catena-mpi-")
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = (passed + 1, failed) if cond else (passed, failed + 1)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def mpirun(np_, *args):
    cmd = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", str(np_), CATENA, *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def values(text):
    return np.array([float(x) for x in text.split()])


hybrid_decks = ["spatial-chain-32-hybrid.xml", "spatial-chain-32-descriptor.xml", "branched-tree-cut.xml"]
for d in hybrid_decks:
    deck = os.path.join(DECKS, d)
    ref = subprocess.run([CATENA, "accel", deck, "--method", "recursive"], capture_output=True, text=True)
    want = values(ref.stdout)
    scale = max(1.0, np.abs(want).max())
    for np_ in (1, 2, 3, 4):
        r = mpirun(np_, "accel", deck)
        got = values(r.stdout) if r.returncode == 0 else np.array([])
        check(f"accel {d} on {np_} ranks == uncut recursion", got.shape == want.shape and
              np.abs(got - want).max() / scale < 1e-9, r.stderr[-300:])

def run_on(np_, deck, name, keys):
    """`catena run` on np_ ranks: (the process, the results' keys, or None)."""
    out = os.path.join(TMP, f"{name}-np{np_}.h5")
    r = mpirun(np_, "run", deck, "--output", out)
    check(f"run {name} on {np_} ranks", r.returncode == 0, r.stderr[-400:])
    if r.returncode != 0:
        return r, None
    with h5py.File(out, "r") as f:
        check(f"run {name} on {np_} ranks: complete", f.attrs["status"] in ("complete", b"complete"))
        return r, {k: f[k][:] for k in keys}


def shortened(deck, final_time):
    """A copy of the deck that ends at final_time."""
    with open(os.path.join(DECKS, deck)) as f:
        text = f.read()
    text = re.sub(r'(<Parameter name="Final Time" type="double" value=")[^"]*"', rf'\g<1>{final_time}"', text)
    path = os.path.join(TMP, "short-" + deck)
    with open(path, "w") as f:
        f.write(text)
    return path


# a run on 2, 3 and 4 ranks writes what 1 rank writes: each rank integrates
# its own subchains' share of the state (the deck's header line says so),
# rank 0 gathers the rows
for d, final_time, counts in (("spatial-chain-32-hybrid.xml", 2.0, (2, 3, 4)),
                              ("branched-tree-cut.xml", 0.4, (2, 3)),
                              ("spatial-chain-32-descriptor.xml", 0.3, (2, 3))):
    deck = shortened(d, final_time)
    runs = {}
    for np_ in (1,) + counts:
        r, got = run_on(np_, deck, d, ("time", "q", "v", "qdd", "cuts/loads", "energy/total", "poses/position",
                                       "poses/orientation", "poses/joint_frames/position", "visual/points"))
        if np_ > 1:
            check(f"run {d} on {np_} ranks: state distributed", "state distributed" in r.stderr, r.stderr[:300])
        if got:
            runs[np_] = got
    for np_ in counts:
        if 1 in runs and np_ in runs:
            a, b = runs[1], runs[np_]
            same = all(a[k].shape == b[k].shape for k in a)
            check(f"{d}, {np_} ranks: same rows as 1 rank", same)
            if same:
                for k in ("q", "v", "qdd", "cuts/loads", "energy/total", "poses/position", "poses/orientation",
                          "poses/joint_frames/position", "visual/points"):
                    diff = np.abs(a[k] - b[k]).max() / max(1.0, np.abs(a[k]).max())
                    check(f"{d}, {np_} ranks: {k} agrees with 1 rank", diff < 1e-9, diff)

# closed loops: qdd and a short run agree across rank counts (more ranks than
# subchains included), and the loop violation stays small on every count
for d in ("four-bar.xml", "slider-crank.xml", "tree-with-loops.xml"):
    deck = os.path.join(DECKS, d)
    base = mpirun(1, "accel", deck)
    want = values(base.stdout) if base.returncode == 0 else np.array([])
    check(f"accel {d} on 1 rank", base.returncode == 0, base.stderr[-300:])
    for np_ in (2, 3):
        r = mpirun(np_, "accel", deck)
        got = values(r.stdout) if r.returncode == 0 else np.array([])
        check(f"accel {d} on {np_} ranks == 1 rank", got.shape == want.shape and want.size > 0 and
              np.abs(got - want).max() / max(1.0, np.abs(want).max()) < 1e-10, r.stderr[-300:])
    with open(deck) as f:
        text = f.read().replace('<Parameter name="Final Time" type="double" value="10.0"/>',
                                '<Parameter name="Final Time" type="double" value="1.0"/>')
    short = os.path.join(TMP, "short-" + d)
    with open(short, "w") as f:
        f.write(text)
    loops, poses = {}, {}
    for np_ in (1, 2):
        r, got = run_on(np_, short, d, ("q", "constraints/position_violation", "poses/com", "poses/joint_frames/position"))
        if np_ > 1:  # the loop joints' bodies' states travel between the ranks
            check(f"run {d} on {np_} ranks: state distributed", "state distributed" in r.stderr, r.stderr[:300])
        if got:
            loops[np_] = got["q"]
            poses[np_] = np.concatenate([got["poses/com"], got["poses/joint_frames/position"]], axis=1)
            viol = got["constraints/position_violation"].max()
            check(f"run {d} on {np_} ranks: loop violation {viol:.2g} < 1e-8", viol < 1e-8)
    if 1 in loops and 2 in loops:
        dq = np.abs(loops[1] - loops[2]).max() if loops[1].shape == loops[2].shape else np.inf
        check(f"run {d}: 2 ranks agree with 1 rank", dq < 1e-9, dq)
        dp = np.abs(poses[1] - poses[2]).max() if poses[1].shape == poses[2].shape else np.inf
        check(f"run {d}: rank 0 writes the poses and loop frames of every rank's bodies (2 ranks = 1 rank to {dp:.1g})", dp < 1e-9, dp)

# projecting onto the loop constraints moves the whole state at once: it
# stays whole on every rank, and the run agrees with one rank's
with open(os.path.join(DECKS, "four-bar.xml")) as f:
    text = f.read().replace('<Parameter name="Final Time" type="double" value="10.0"/>',
                            '<Parameter name="Final Time" type="double" value="1.0"/>')
text = text.replace('<ParameterList name="Catena">', '<ParameterList name="Catena">\n'
                    '  <ParameterList name="Constraint Stabilization">\n'
                    '    <Parameter name="Projection" type="string" value="Positions and Velocities"/>\n'
                    '  </ParameterList>', 1)
projected = os.path.join(TMP, "four-bar-projected.xml")
with open(projected, "w") as f:
    f.write(text)
qs = {}
for np_ in (1, 2):
    r, got = run_on(np_, projected, "four-bar with projection", ("q",))
    if np_ > 1:
        check("four-bar with projection on 2 ranks: state on every rank", "state on every rank" in r.stderr, r.stderr[:300])
    if got:
        qs[np_] = got["q"]
if 1 in qs and 2 in qs:
    dq = np.abs(qs[1] - qs[2]).max() if qs[1].shape == qs[2].shape else np.inf
    check("four-bar with projection: 2 ranks agree with 1 rank", dq < 1e-9, dq)

# bad solver settings fail on every rank count with one line
with open(os.path.join(DECKS, "spatial-chain-32-hybrid.xml")) as f:
    text = f.read().replace('value="Direct"', 'value="Conjugate Gradient Pro"')
bad = os.path.join(TMP, "bad-solver.xml")
with open(bad, "w") as f:
    f.write(text)
r = mpirun(2, "accel", bad)
check("unknown Belos solver on 2 ranks: one clear line, non-zero exit",
      r.returncode != 0 and "'Conjugate Gradient Pro'" in r.stderr, r.stderr[-300:])

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
