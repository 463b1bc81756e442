#!/usr/bin/python3
"""catena plot tells the truth: a conservative model's energy drift, a damped
or driven one's energy change (with what does the work), the loop violations
of a model with loops, no iterations panel for a direct solve, and the
coordinates in one panel per unit.

usage: plot_test.py CATENA SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py

catena, source = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def panels(tmp, deck_name, final_time):
    text = open(os.path.join(source, "input-decks", deck_name + ".xml")).read()
    text, n = re.subn(r'(name="Final Time" type="double" value=")[^"]*"', rf'\g<1>{final_time}"', text)
    assert n == 1, deck_name
    deck = os.path.join(tmp, deck_name + ".xml")
    open(deck, "w").write(text)
    h5 = os.path.join(tmp, deck_name + ".h5")
    p = subprocess.run([catena, "run", deck, "--quiet", "--output", h5], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, f"{deck_name}: catena run ({p.stderr.strip()[-200:]})")
    p = subprocess.run([catena, "plot", h5, "-o", os.path.join(tmp, deck_name + ".png")], capture_output=True,
                       text=True, timeout=120)
    check(p.returncode == 0, f"{deck_name}: catena plot ({p.stderr.strip()[-200:]})")
    m = re.search(r"\(panels: (.*)\)", p.stdout)
    got = m.group(1).split("; ") if m else []
    print(f"     {deck_name}: {got}")
    return got


with tempfile.TemporaryDirectory() as tmp:
    got = panels(tmp, "pendulum", 0.2)
    check("energy drift" in got and "energy change" not in got, "pendulum (conservative): energy drift")
    check("solver iterations" not in got and "loop violations" not in got, "pendulum: no solver, no loop panels")
    got = panels(tmp, "branched-tree", 0.2)
    check("energy change" in got and "energy drift" not in got, "branched-tree (damped, driven): energy change, not drift")
    check("angles [rad]" in got and "lengths [m]" in got, "branched-tree: angles and lengths in panels of their own")
    # specified motion drives the arm: not conservative, and the file says why
    deck = os.path.join(tmp, "crank.xml")
    open(deck, "w").write(re.sub(r'(name="Final Time" type="double" value=")[^"]*"', r'\g<1>0.05"',
                                 open(os.path.join(source, "input-decks", "crank-driven-arm.xml")).read()))
    p = subprocess.run([catena, "run", deck, "--quiet", "--output", os.path.join(tmp, "crank.h5")], capture_output=True,
                       text=True, timeout=120)
    with h5py.File(os.path.join(tmp, "crank.h5"), "r") as f:
        balance = f["model"].attrs["energy_balance"]
        balance = balance.decode() if isinstance(balance, bytes) else str(balance)
    check(p.returncode == 0 and balance.startswith("not conservative:") and "specified motion of joint" in balance,
          f"crank-driven-arm: /model energy_balance = '{balance}'")
    # a file of an older Catena (no energy balance, no poses) still plots, its
    # total energy as a neutral "relative energy change"; render says what it lacks
    import shutil
    old = os.path.join(tmp, "old.h5")
    shutil.copy(os.path.join(tmp, "pendulum.h5"), old)
    with h5py.File(old, "r+") as f:
        del f["model"].attrs["energy_balance"]
        del f["poses"], f["visual"]
    p = subprocess.run([catena, "plot", old, "-o", os.path.join(tmp, "old.png")], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0 and "relative energy change" in p.stdout, f"an older file plots ({p.stdout.strip()} {p.stderr.strip()[-200:]})")
    p = subprocess.run([catena, "render", old], capture_output=True, text=True, timeout=120)
    check(p.returncode == 2 and "no /visual/points" in p.stderr, f"render of an older file says what it lacks ({p.stderr.strip()})")
    got = panels(tmp, "free-floating-tree", 0.2)
    check("quaternion components" in got, "free-floating-tree: quaternion components in a panel of their own")
    got = panels(tmp, "four-bar", 0.2)
    check("loop violations" in got, "four-bar (a loop): loop violations plotted")
    check("solver iterations" not in got, "four-bar (direct solve): no empty iterations panel")
    got = panels(tmp, "spatial-chain-32-descriptor", 0.05)
    check("solver iterations" in got, "spatial-chain-32-descriptor (Jacobi CG): iterations plotted")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
