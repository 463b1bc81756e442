#!/usr/bin/env python3
"""catena run --restart: a run continued from a results file reproduces the
uninterrupted one, bit for bit with fixed-step RK4 (time, q, v, qdd,
energies, momenta, step counts), to the integrator's tolerance with
Dormand-Prince; after a SIGKILL (from the last complete row) and from a
chosen row (--from-time), into the same file or another.

usage: restart_test.py CATENA SOURCE_DIR
Prints 'N passed, N failed' and exits non-zero on a failure.
"""
import os
import signal
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from rows_on_disk import wait_for_rows

CATENA, SRC = os.path.abspath(sys.argv[1]), sys.argv[2]
TMP = tempfile.mkdtemp(prefix="catena-restart-")
passed = failed = 0
SAME = ["time", "q", "v", "qdd", "energy/total", "momentum/linear", "momentum/angular", "stats/steps"]


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = passed + bool(cond), failed + (not cond)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def run(*args):
    return subprocess.run([CATENA, *args], capture_output=True, text=True, timeout=600)


def read(path):
    with h5py.File(path, "r", swmr=True) as f:
        rows = int(f.attrs["rows_written"])
        return {k: f[k][:rows] for k in SAME + ["stats/step_size"]}, f.attrs["status"]


def deck(method, final, step):
    text = open(os.path.join(SRC, "input-decks", "spatial-chain-32.xml")).read()
    text = text.replace('<ParameterList name="Time Integration">',
                        f'<ParameterList name="Time Integration"><Parameter name="Method" type="string" value="{method}"/>'
                        f'<Parameter name="Time Step" type="double" value="{step}"/>')
    text = text.replace('name="Final Time" type="double" value="2.0"', f'name="Final Time" type="double" value="{final}"')
    text = text.replace('<ParameterList name="Output">', '<ParameterList name="Output"><Parameter name="Flush Interval" type="int" value="5"/>')
    path = os.path.join(TMP, f"chain-{method.split()[0]}.xml")
    with open(path, "w") as f:
        f.write(text)
    return path


rk4 = deck("Runge-Kutta 4", 12.0, 1e-4)
whole = os.path.join(TMP, "whole.h5")
r = run("run", rk4, "--output", whole, "--quiet")
check("RK4: the uninterrupted run", r.returncode == 0, r.stderr)
ref, _ = read(whole)

# killed mid-run, then continued in the same file
killed = os.path.join(TMP, "killed.h5")
p = subprocess.Popen([CATENA, "run", rk4, "--output", killed, "--quiet"], stderr=subprocess.DEVNULL)
# killed once some rows are on disk (tests/rows_on_disk.py)
wait_for_rows(p, killed)
p.send_signal(signal.SIGKILL)
p.wait()
before, _ = read(killed)
check(f"the killed run left {len(before['time'])} complete rows (of {len(ref['time'])})",
      0 < len(before["time"]) < len(ref["time"]))
r = run("run", rk4, "--restart", killed, "--quiet")
check("RK4: --restart after SIGKILL runs", r.returncode == 0, r.stderr)
after, status = read(killed)
check("RK4: the continued file is complete", status in (b"complete", "complete"), status)
for k in SAME:
    check(f"RK4 after SIGKILL: '{k}' bit-identical to the uninterrupted run",
          after[k].shape == ref[k].shape and after[k].tobytes() == ref[k].tobytes())

# from a chosen row, into another file; the original stays as it was
half = os.path.join(TMP, "half.h5")
r = run("run", rk4, "--restart", whole, "--from-time", "6.0", "--output", half, "--quiet")
check("RK4: --restart --from-time 6 into another file", r.returncode == 0, r.stderr)
again, _ = read(half)
for k in SAME:
    check(f"RK4 from t = 6: '{k}' bit-identical", again[k].tobytes() == ref[k].tobytes())
check("the file restarted from is unchanged", read(whole)[0]["q"].tobytes() == ref["q"].tobytes())

# Dormand-Prince: the step size is taken up, the result agrees to the tolerance
dp = deck("Dormand-Prince 5", 4.0, 1e-3)
dpWhole, dpHalf = os.path.join(TMP, "dp.h5"), os.path.join(TMP, "dp-half.h5")
r1 = run("run", dp, "--output", dpWhole, "--quiet")
r2 = run("run", dp, "--restart", dpWhole, "--from-time", "2.0", "--output", dpHalf, "--quiet")
check("Dormand-Prince: both runs", r1.returncode == 0 and r2.returncode == 0, r1.stderr + r2.stderr)
a, b = read(dpWhole)[0], read(dpHalf)[0]
dq = float(np.abs(a["q"] - b["q"]).max()) if a["q"].shape == b["q"].shape else float("inf")
check(f"Dormand-Prince from t = 2: q within 1e-6 of the uninterrupted run ({dq:.1e}; tolerances 1e-9)", dq < 1e-6)
upto = int(np.searchsorted(a["time"], 2.0 + 1e-9))  # the rows at t <= 2 s
check(f"Dormand-Prince: the {upto} rows up to t = 2 copied as they were",
      upto > 1 and a["q"][:upto].tobytes() == b["q"][:upto].tobytes())

# on 2 ranks, each integrating its share: the hybrid chain with a direct Gamma solve
if len(sys.argv) > 3:
    mpi = [sys.argv[3], "--allow-run-as-root", "--oversubscribe", "-np", "2", CATENA]
    text = open(os.path.join(SRC, "input-decks", "spatial-chain-32-hybrid.xml")).read()
    text = text.replace('<ParameterList name="Time Integration">',
                        '<ParameterList name="Time Integration"><Parameter name="Method" type="string" value="Runge-Kutta 4"/>')
    text = text.replace('value="Pseudo Block CG"', 'value="Direct"')
    hyb = os.path.join(TMP, "hybrid.xml")
    with open(hyb, "w") as f:
        f.write(text)
    hw, hh = os.path.join(TMP, "hybrid.h5"), os.path.join(TMP, "hybrid-half.h5")
    r1 = subprocess.run(mpi + ["run", hyb, "--output", hw, "--quiet"], capture_output=True, text=True, timeout=600)
    r2 = subprocess.run(mpi + ["run", hyb, "--restart", hw, "--from-time", "1.0", "--output", hh, "--quiet"],
                        capture_output=True, text=True, timeout=600)
    check("2 ranks: the run and its restart", r1.returncode == 0 and r2.returncode == 0, r1.stderr + r2.stderr)
    if r1.returncode == 0 and r2.returncode == 0:
        a, b = read(hw)[0], read(hh)[0]
        for k in SAME:
            check(f"2 ranks, RK4 from t = 1: '{k}' bit-identical", a[k].tobytes() == b[k].tobytes())

# refusals
other = os.path.join(TMP, "other.xml")
with open(other, "w") as f:
    f.write(open(rk4).read().replace("<Parameter name=\"Mass\"", "<Parameter name=\"Mass\"", 1).replace("12.0", "11.0"))
r = run("run", other, "--restart", whole, "--output", os.path.join(TMP, "x.h5"), "--quiet")
check("a restart with another deck is refused", r.returncode == 1 and "written by another deck" in r.stderr, r.stderr)
r = run("run", rk4, "--restart", whole, "--from-time", "6.0005", "--output", os.path.join(TMP, "y.h5"), "--quiet")
check("--from-time between rows is refused", r.returncode == 1 and "no complete row at t = 6.0005" in r.stderr, r.stderr)
r = run("run", rk4, "--from-time", "1")
check("--from-time without --restart is refused", r.returncode == 2 and "--from-time goes with --restart" in r.stderr,
      r.stderr)

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
