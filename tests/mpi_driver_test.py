#!/usr/bin/env python3
"""The catena driver under mpirun: every hybrid deck at 1, 2, 3 and 4 ranks.

usage: mpi_driver_test.py CATENA SOURCE_DIR MPIEXEC

qdd from `catena accel` on P ranks must equal the uncut O(n) recursion on one
rank, and `catena run` on P ranks must write the same trajectory and cut loads
as on one rank, to the solver tolerance. Prints 'N passed, N failed'.
"""
import os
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

# a run on 2, 3 and 4 ranks writes what 1 rank writes
deck = os.path.join(DECKS, "spatial-chain-32-hybrid.xml")
runs = {}
for np_ in (1, 2, 3, 4):
    out = os.path.join(TMP, f"hybrid-np{np_}.h5")
    r = mpirun(np_, "run", deck, "--output", out, "--quiet")
    check(f"run on {np_} ranks", r.returncode == 0, r.stderr[-400:])
    if r.returncode == 0:
        with h5py.File(out, "r") as f:
            runs[np_] = {k: f[k][:] for k in ("time", "q", "v", "cuts/loads")}
            check(f"run on {np_} ranks: complete", f.attrs["status"] in ("complete", b"complete"))
for np_ in (2, 3, 4):
    if 1 in runs and np_ in runs:
        a, b = runs[1], runs[np_]
        same = all(a[k].shape == b[k].shape for k in a)
        check(f"{np_} ranks: same rows as 1 rank", same)
        if same:
            dq = np.abs(a["q"] - b["q"]).max()
            dl = np.abs(a["cuts/loads"] - b["cuts/loads"]).max() / max(1.0, np.abs(a["cuts/loads"]).max())
            check(f"{np_} ranks: q agrees with 1 rank", dq < 1e-9, dq)
            check(f"{np_} ranks: F_c agrees with 1 rank", dl < 1e-9, dl)

# closed loops: qdd and a short run agree across rank counts (more ranks than
# subchains included), and the loop violation stays small on every count
for d in ("four-bar.xml", "tree-with-loops.xml"):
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
    loops = {}
    for np_ in (1, 2):
        out = os.path.join(TMP, f"{d}-np{np_}.h5")
        r = mpirun(np_, "run", short, "--output", out, "--quiet")
        check(f"run {d} on {np_} ranks", r.returncode == 0, r.stderr[-400:])
        if r.returncode == 0:
            with h5py.File(out, "r") as f:
                loops[np_] = f["q"][:]
                viol = f["constraints/position_violation"][:].max()
                check(f"run {d} on {np_} ranks: loop violation {viol:.2g} < 1e-8", viol < 1e-8)
    if 1 in loops and 2 in loops:
        dq = np.abs(loops[1] - loops[2]).max() if loops[1].shape == loops[2].shape else np.inf
        check(f"run {d}: 2 ranks agree with 1 rank", dq < 1e-9, dq)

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
