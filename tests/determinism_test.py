#!/usr/bin/env python3
"""Same deck, same binary, same rank count: same bits.

usage: determinism_test.py CATENA_EXECUTABLE SOURCE_DIR MPIEXEC [OTHER_CATENA]

Runs every example deck twice (Final Time capped at 1 s to bound the
suite's time; the cap is written into a copy of the deck), the decks with
loops also projecting onto their constraints, and the decks that cut joints
twice more on 2 ranks, and requires the two results files
to hold the same bits in every dataset but the wall-clock times. Prints
'N passed, N failed' and exits non-zero on a failure.

With OTHER_CATENA (another build of the driver: the commit before a change
that must not change results, such as a refactoring), the second run of each
pair is that executable's: the two builds must write the same bits.
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CATENA, SRC, MPIEXEC = sys.argv[1], sys.argv[2], sys.argv[3]
OTHER = sys.argv[4] if len(sys.argv) > 4 else CATENA
DECKS = os.path.join(SRC, "input-decks")
TMP = tempfile.mkdtemp(prefix="catena-determinism-")
CAP = 1.0
WALL = {"stats/wall_time"}
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = passed + bool(cond), failed + (not cond)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


PROJECT = '<Parameter name="Projection" type="string" value="Positions and Velocities"/>'


def capped(name, project=False):
    """A copy of the deck whose Final Time is at most CAP (a YAML deck as it
    is); with `project`, projecting onto its loop constraints after every step
    (the minimum-norm path of redundant loops)."""
    text = open(os.path.join(DECKS, name)).read()
    if name.endswith(".xml"):
        def cap(m):
            return m.group(1) + repr(min(float(m.group(2)), CAP)) + m.group(3)
        text = re.sub(r'(<Parameter name="Final Time" type="double" value=")([^"]+)(")', cap, text)
    if project:
        if '<ParameterList name="Constraint Stabilization">' in text:
            text = re.sub(r'<Parameter name="Projection"[^>]*/>', "", text)
            text = text.replace('<ParameterList name="Constraint Stabilization">',
                                '<ParameterList name="Constraint Stabilization">' + PROJECT)
        else:
            i = text.rindex("</ParameterList>")
            text = text[:i] + f'<ParameterList name="Constraint Stabilization">{PROJECT}</ParameterList>\n' + text[i:]
        name = name.replace(".xml", "-projected.xml")
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name not in WALL:
                out[name] = obj[()]
        f.visititems(visit)
    return out


def same_bits(a, b):
    """Names of the datasets whose bytes differ (NaN equal to NaN of the same bits)."""
    if a.keys() != b.keys():
        return sorted(set(a) ^ set(b))
    diff = []
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        if x.dtype.kind == "O":  # variable-length strings: compare the texts
            same = x.shape == y.shape and x.tolist() == y.tolist()
        else:
            same = x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes()
        if not same:
            diff.append(k)
    return diff


decks = sorted(d for d in os.listdir(DECKS) if d.endswith((".xml", ".yaml")) and d != "compare-solvers.xml")
runs = [(d, False) for d in decks]
runs += [(d, True) for d in decks if d.endswith(".xml") and "Loop Joints" in open(os.path.join(DECKS, d)).read()]
for d, project in runs:
    deck = capped(d, project)
    d = os.path.basename(deck)
    cut = "Cut Joints" in open(deck).read() or "Loop Joints" in open(deck).read()
    for ranks in ([1, 2] if cut else [1]):
        files = []
        for rep in (1, 2):
            out = os.path.join(TMP, f"{d}-{ranks}-{rep}.h5")
            cmd = [CATENA if rep == 1 else OTHER, "run", deck, "--output", out, "--quiet", "--overwrite"]
            if ranks > 1:
                cmd = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
            if r.returncode != 0:
                check(f"{d} on {ranks} rank(s), run {rep}", False, r.stderr[-400:])
                break
            files.append(out)
        if len(files) == 2:
            diff = same_bits(datasets(files[0]), datasets(files[1]))
            what = "two runs" if OTHER == CATENA else "this build and the other"
            check(f"{d} on {ranks} rank(s): {what}, the same bits", not diff, diff)

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
