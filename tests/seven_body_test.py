#!/usr/bin/env python3
"""Andrews' squeezing mechanism (input-decks/seven-body-mechanism.xml)
against its published reference, with Baumgarte's stabilization alone and
with `Projection` = `Positions and Velocities`; the projected deck run five
times gives the same bits (time, q, v) every time.

The reference (IVP test set "andrews", PSIDE at 1e-14; Hairer & Wanner,
Solving ODEs II, sec. VII.7): the seven angles and rates at t = 0.03 s, and
the consistent initial accelerations of beta and Theta (the other five
start at zero acceleration).

usage: seven_body_test.py CATENA_EXECUTABLE SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CATENA, SRC = sys.argv[1], sys.argv[2]
DECK = os.path.join(SRC, "input-decks", "seven-body-mechanism.xml")
TMP = tempfile.mkdtemp(prefix="catena-seven-body-")
NAMES = ["beta", "Theta", "gamma", "Phi", "delta", "Omega", "epsilon"]
REF_Q = [0.1581077119629904e+2, -0.1575637105984298e+2, 0.4082224013073101e-1, -0.5347301163226948e+0,
         0.5244099658805304e+0, 0.5347301163226948e+0, 0.1048080741042263e+1]
REF_V = [0.1139920302151208e+4, -0.1424379294994111e+4, 0.1103291221937134e+2, 0.1929337464421385e+2,
         0.5735699284790808e+0, -0.1929337464421385e+2, 0.3231791658026955e+0]
REF_QDD0 = {"beta": 14222.4439199541138705911625887, "Theta": -10666.8329399655854029433719415,
            "gamma": 0.0, "Phi": 0.0, "delta": 0.0, "Omega": 0.0, "epsilon": 0.0}
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = passed + bool(cond), failed + (not cond)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def deck(project):
    text = open(DECK).read()
    if project:
        i = text.rindex("</ParameterList>")
        text = (text[:i] + '<ParameterList name="Constraint Stabilization">'
                '<Parameter name="Projection" type="string" value="Positions and Velocities"/>'
                '</ParameterList>\n' + text[i:])
    path = os.path.join(TMP, "seven-body-projected.xml" if project else "seven-body.xml")
    with open(path, "w") as f:
        f.write(text)
    return path


def run(path, out):
    p = subprocess.run([CATENA, "run", path, "--output", out, "--overwrite", "--quiet"], capture_output=True,
                       text=True)
    return p


def columns(h, names_path):
    names = [s.decode() if isinstance(s, bytes) else s for s in h[names_path][()]]
    return names


# the initial accelerations (deck joint order: beta, Theta, gamma, delta, Phi, epsilon, Omega)
p = subprocess.run([CATENA, "accel", DECK], capture_output=True, text=True)
qdd0 = [float(x) for x in p.stdout.split()] if p.returncode == 0 else []
order = ["beta", "Theta", "gamma", "delta", "Phi", "epsilon", "Omega"]
scale = abs(REF_QDD0["beta"])
check("initial accelerations = the test set's consistent ones (to 1e-8 of |beta''|)",
      len(qdd0) == 7 and all(abs(a - REF_QDD0[n]) < 1e-8 * scale for a, n in zip(qdd0, order)),
      f"{qdd0} {p.stderr[-500:]}")

for project in (False, True):
    label = "projected" if project else "Baumgarte alone"
    path = deck(project)
    runs = 5 if project else 1
    files = []
    for k in range(runs):
        out = os.path.join(TMP, f"{'p' if project else 'b'}{k}.h5")
        r = run(path, out)
        check(f"{label}, run {k + 1}: ends well at t = 0.03", r.returncode == 0, r.stderr[-1500:])
        if r.returncode == 0:
            files.append(out)
    if not files:
        continue
    with h5py.File(files[0], "r") as h:
        qn, vn = columns(h, "model/coordinate_names"), columns(h, "model/speed_names")
        t = h["time"][()]
        q = h["q"][()][-1]
        v = h["v"][()][-1]
        dropped = columns(h, "cuts/dropped_rows") if "cuts/dropped_rows" in h else []
    qe = max(abs(q[qn.index(n + ".q0")] - r) / max(1.0, abs(r)) for n, r in zip(NAMES, REF_Q))
    ve = max(abs(v[vn.index(n + ".v0")] - r) / max(1.0, abs(r)) for n, r in zip(NAMES, REF_V))
    check(f"{label}: last row at t = 0.03", abs(t[-1] - 0.03) < 1e-15, f"{t[-1]}")
    # (DP5 at 1e-12: measured 9e-11 in the angles, 3e-8 in the rates; beta turns 2.5 times)
    check(f"{label}: angles at t = 0.03 match the reference (max rel. err {qe:.2e})", qe < 1e-6)
    check(f"{label}: rates at t = 0.03 match the reference (max rel. err {ve:.2e})", ve < 1e-5)
    if project:
        with h5py.File(files[0], "r") as h0:
            ref = {k: h0[k][()] for k in ("time", "q", "v")}
        same = True
        for f in files[1:]:
            with h5py.File(f, "r") as h:
                same = same and all(np.array_equal(ref[k], h[k][()]) and ref[k].tobytes() == h[k][()].tobytes()
                                    for k in ref)
        check(f"{label}: {len(files)} runs, the same bits in time, q and v", same and len(files) == 5)

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
