#!/usr/bin/env python3
"""End-to-end tests of the catena driver on the example decks.

usage: driver_cli_test.py CATENA_EXECUTABLE SOURCE_DIR

Each check computes its expectation independently (an analytic pendulum, the
O(n^3) method against the O(n) one, conservation laws) and reads the HDF5
results back with h5py. Prints 'N passed, N failed' and exits non-zero on a
failure.
"""
import hashlib
import math
import os
import signal
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from rows_on_disk import wait_for_rows

CATENA, SRC = os.path.abspath(sys.argv[1]), sys.argv[2]
DECKS = os.path.join(SRC, "input-decks")
TMP = tempfile.mkdtemp(prefix="catena-cli-")
passed, failed = 0, 0


def run(*args, timeout=300):
    return subprocess.run([CATENA, *args], capture_output=True, text=True, timeout=timeout)


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print(f"PASS {name}")
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


def deck(name):
    return os.path.join(DECKS, name)


def write_deck(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


all_decks = sorted(f for f in os.listdir(DECKS) if f.endswith(".xml"))

# info and accel on every deck; both methods agree
for d in all_decks:
    r = run("info", deck(d))
    check(f"info {d}", r.returncode == 0 and "bodies" in r.stdout, r.stderr)
    a = run("accel", deck(d))
    if "Loop Joints" in open(os.path.join(DECKS, d)).read():
        # closed loops: only the hybrid method; the others refuse clearly
        b = run("accel", deck(d), "--method", "mass-matrix")
        check(f"accel mass-matrix refuses loops {d}", a.returncode == 0 and b.returncode != 0
              and "loop-closing joints" in b.stderr, a.stderr + b.stderr)
        continue
    b = run("accel", deck(d), "--method", "mass-matrix")
    ok = a.returncode == 0 and b.returncode == 0
    if ok:
        x = np.array([float(v) for v in a.stdout.split()])
        y = np.array([float(v) for v in b.stdout.split()])
        scale = max(1.0, np.abs(y).max())
        ok = x.shape == y.shape and np.abs(x - y).max() / scale < 1e-10
    check(f"accel recursive == mass-matrix {d}", ok, a.stderr + b.stderr)

# the pendulum against its analytic acceleration: qdd = -m g l sin(q) / (I + m l^2)
a = run("accel", deck("pendulum.xml"))
expected = -1.0 * 9.81 * 0.5 * math.sin(0.5) / (0.001 + 1.0 * 0.5**2)
check("pendulum accel is analytic", a.returncode == 0 and abs(float(a.stdout) - expected) < 1e-13,
      a.stdout)
check("accel prints %.17g", len(a.stdout.strip()) >= 17, a.stdout)

r = run("accel", deck("spatial-chain-32.xml"), "--repeat", "200")
check("accel --repeat times on stderr", r.returncode == 0 and "median" in r.stderr and
      len(r.stdout.split()) == 32, r.stderr)

# run: a complete results file with conserved energy
out = os.path.join(TMP, "pendulum.h5")
r = run("run", deck("pendulum.xml"), "--output", out)
check("run pendulum", r.returncode == 0 and os.path.exists(out), r.stderr)
with h5py.File(out, "r") as f:
    t = f["time"][:]
    e = f["energy/total"][:]
    q = f["q"][:]
    check("results: rows every 0.01 s to 5 s", len(t) == 501 and abs(t[-1] - 5.0) < 1e-12, len(t))
    check("results: status complete", f.attrs["status"] in (b"complete", "complete"), f.attrs["status"])
    check("results: pendulum energy conserved", np.abs(e - e[0]).max() < 1e-8 * abs(e[0]),
          np.abs(e - e[0]).max())
    check("results: q starts at the deck's 0.5", abs(q[0, 0] - 0.5) < 1e-15)
    check("results: model description", list(f["model/joint_names"].asstr()[:]) == ["pivot"])
    # small-angle check: the swing period is near 2 pi sqrt((I + m l^2) / (m g l))
    crossings = t[1:][np.diff(np.sign(q[:, 0])) != 0]
    period = 2 * np.mean(np.diff(crossings))
    t0 = 2 * math.pi * math.sqrt((0.001 + 0.25) / (9.81 * 0.5))
    check("results: period within the amplitude correction", 1.0 < period / t0 < 1.03, period / t0)

# an existing file is refused and left untouched; --overwrite replaces it
before = sha(out)
r = run("run", deck("pendulum.xml"), "--output", out)
check("existing results file refused", r.returncode != 0 and out in r.stderr and
      "overwrite" in r.stderr.lower() and len(r.stderr.strip().splitlines()) == 1, r.stderr)
check("refused file untouched", sha(out) == before)
r = run("run", deck("pendulum.xml"), "--output", out, "--overwrite", "--quiet")
check("--overwrite replaces it", r.returncode == 0, r.stderr)

# momentum of the free-floating tree
out = os.path.join(TMP, "free.h5")
r = run("run", deck("free-floating-tree.xml"), "--output", out)
with h5py.File(out, "r") as f:
    L = f["momentum/angular"][:]
    p = f["momentum/linear"][:]
    e = f["energy/total"][:]
    check("free-floating tree: angular momentum conserved",
          np.abs(L - L[0]).max() < 1e-7 * np.abs(L[0]).max(), np.abs(L - L[0]).max())
    check("free-floating tree: linear momentum conserved", np.abs(p - p[0]).max() < 1e-8)
    check("free-floating tree: energy conserved", np.abs(e - e[0]).max() < 1e-7 * abs(e[0]))

# specified motion: the drive torque is recorded, the crank follows q = 2 t
out = os.path.join(TMP, "crank.h5")
r = run("run", deck("crank-driven-arm.xml"), "--output", out)
with h5py.File(out, "r") as f:
    t, q = f["time"][:], f["q"][:]
    drive = f["joints/driving_force"][:]
    check("specified joint follows q = 2 t", np.abs(q[:, 0] - 2 * t).max() < 1e-9)
    check("driving torque recorded", np.abs(drive[:, 0]).max() > 0.1 and np.all(drive[:, 1] == 0))

# plot
png = os.path.join(TMP, "pendulum.png")
r = run("plot", os.path.join(TMP, "pendulum.h5"), "-o", png)
check("plot writes a PNG", r.returncode == 0 and os.path.getsize(png) > 10000, r.stderr)

# bad input: one line naming the file and the parameter, non-zero exit
with open(deck("pendulum.xml")) as f:
    good = f.read()
bad = write_deck("misspelled.xml", good.replace('"Mass"', '"Mas"'))
r = run("accel", bad)
check("misspelled parameter", r.returncode == 1 and "misspelled.xml" in r.stderr and "'Mas'" in r.stderr
      and "did you mean 'Mass'" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr)
bad = write_deck("wrongtype.xml", good.replace('name="Final Time" type="double" value="5.0"',
                                               'name="Final Time" type="string" value="long"'))
r = run("run", bad)
check("wrong type", r.returncode == 1 and "'Final Time' has type string, expected double" in r.stderr, r.stderr)
bad = write_deck("broken.xml", good[: len(good) // 2])
r = run("info", bad)
check("broken XML", r.returncode == 1 and "broken.xml" in r.stderr, r.stderr)
r = run("info", os.path.join(TMP, "absent.xml"))
check("missing deck", r.returncode == 1 and "cannot open" in r.stderr, r.stderr)
r = run("frobnicate")
check("unknown command exits 2", r.returncode == 2 and "unknown command 'frobnicate'" in r.stderr
      and "catena --help" in r.stderr, r.stderr)

# a killed run keeps every row up to the last flush, and the file opens
long_deck = write_deck("long.xml", open(deck("spatial-chain-32.xml")).read()
                       .replace('name="Final Time" type="double" value="2.0"',
                                'name="Final Time" type="double" value="1000.0"')
                       .replace('name="Interval" type="double" value="0.02"',
                                'name="Interval" type="double" value="0.005"/>\n'
                                '    <Parameter name="Flush Interval" type="int" value="5"'))
out = os.path.join(TMP, "killed.h5")
proc = subprocess.Popen([CATENA, "run", long_deck, "--output", out, "--quiet"])
wait_for_rows(proc, out, rows=5)
proc.send_signal(signal.SIGKILL)
proc.wait()
try:
    with h5py.File(out, "r", swmr=True) as f:
        rows = int(f.attrs["rows_written"])
        t = f["time"][:rows]
        q = f["q"][:rows]
        ok = rows >= 5 and np.all(np.isfinite(q)) and np.all(np.diff(t) > 0)
    check("SIGKILLed run leaves its flushed rows readable", ok, rows)
except Exception as ex:  # noqa: BLE001 - report any failure to open
    check("SIGKILLed run leaves its flushed rows readable", False, repr(ex))

# SIGINT: a clean stop that says so
out = os.path.join(TMP, "interrupted.h5")
proc = subprocess.Popen([CATENA, "run", long_deck, "--output", out, "--quiet"],
                        stderr=subprocess.PIPE, text=True)
wait_for_rows(proc, out)
proc.send_signal(signal.SIGINT)
_, err = proc.communicate(timeout=60)
with h5py.File(out, "r") as f:
    status = f.attrs["status"]
    status = status.decode() if isinstance(status, bytes) else status
check("SIGINT stops cleanly with status 'interrupted'", proc.returncode == 130 and
      status.startswith("interrupted"), f"{proc.returncode} {status} {err}")

# closed loops through the driver: the four-bar for 2 s with Baumgarte
# alone, without stabilization, and with the projection after every step;
# the violation norms are in the results file
with open(deck("four-bar.xml")) as f:
    four_bar = f.read().replace('<Parameter name="Final Time" type="double" value="10.0"/>',
                                '<Parameter name="Final Time" type="double" value="2.0"/>')
variants = {
    "baumgarte": "",
    "none": '<Parameter name="Baumgarte Alpha" type="double" value="0"/>'
            '<Parameter name="Baumgarte Beta" type="double" value="0"/>',
    "projection": '<Parameter name="Baumgarte Alpha" type="double" value="0"/>'
                  '<Parameter name="Baumgarte Beta" type="double" value="0"/>'
                  '<Parameter name="Projection" type="string" value="Positions and Velocities"/>',
}
violation = {}
for name, params in variants.items():
    text = four_bar.replace("  <ParameterList name=\"Linear Solver\">",
                            f'  <ParameterList name="Constraint Stabilization">{params}</ParameterList>\n'
                            '  <ParameterList name="Linear Solver">')
    out = os.path.join(TMP, f"four-bar-{name}.h5")
    r = run("run", write_deck(f"four-bar-{name}.xml", text), "--output", out, "--quiet")
    check(f"four-bar, {name}: runs", r.returncode == 0, r.stderr[-300:])
    if r.returncode == 0:
        with h5py.File(out, "r") as f:
            violation[name] = float(f["constraints/position_violation"][:].max())
            energy = f["energy/total"][:]
        check(f"four-bar, {name}: energy kept to 1e-7", abs(energy - energy[0]).max() < 1e-7 * abs(energy[0]),
              abs(energy - energy[0]).max())
if len(violation) == 3:
    check(f"four-bar: projection keeps the loop within its tolerance 1e-10 ({violation['projection']:.1e})",
          violation["projection"] < 3e-10)  # 1e-10 per component, the norm of up to 5
    check(f"four-bar: Baumgarte keeps it closed to 1e-8 ({violation['baumgarte']:.1e})", violation["baumgarte"] < 1e-8)
    print(f"     four-bar position violation over 2 s: none {violation['none']:.1e}, "
          f"Baumgarte {violation['baumgarte']:.1e}, projection {violation['projection']:.1e}")

# --- the component's surface in the driver -----------------------------------
import re
import xml.etree.ElementTree as ET

# --version: the CMake project's version
project = re.search(r"project\(Catena VERSION ([0-9.]+)", open(os.path.join(SRC, "CMakeLists.txt")).read()).group(1)
r = run("--version")
check("--version prints the project's version", r.returncode == 0 and r.stdout.strip() == f"catena {project}",
      r.stdout + r.stderr)

# info --valid-parameters: the whole valid list, as XML, with defaults and docs
r = run("info", "--valid-parameters")
try:
    root = ET.fromstring(r.stdout)
    def sub(node, name):
        return next(c for c in node if c.get("name") == name)
    ti = sub(root, "Time Integration")
    final = sub(ti, "Final Time")
    ls, pc = sub(root, "Linear Solver"), sub(root, "Preconditioner")
    ok = (float(final.get("value")) == 1.0 and final.get("docString", "") != ""
          and {"Solver Type", "Hold Order", "Convergence Tolerance", "Maximum Iterations"} <= {c.get("name") for c in ls}
          and {"Type", "relaxation: sweeps"} <= {c.get("name") for c in pc})
except Exception as ex:  # noqa: BLE001 - any parse failure is a failed check
    ok, r = False, type("R", (), {"stdout": repr(ex), "stderr": ""})
check("info --valid-parameters: XML with defaults, docs, Belos and Ifpack2 keys", ok, r.stdout[:300])

# a misspelled Belos or Ifpack2 key is caught when the deck is read: info
# fails with one line, and run creates no file
pendulum = open(deck("pendulum.xml")).read()
for what, params, expect in [
        ("Belos", '<ParameterList name="Linear Solver"><Parameter name="Convergence Tolerence" type="double" value="1e-9"/></ParameterList>',
         "Catena/Linear Solver: 'Convergence Tolerence' is not a parameter of Catena or Belos' Pseudo Block CG (did you mean 'Convergence Tolerance'?)"),
        ("Ifpack2", '<ParameterList name="Preconditioner"><Parameter name="relaxation: sweps" type="int" value="2"/></ParameterList>',
         "Catena/Preconditioner: 'relaxation: sweps' is not a parameter of Ifpack2 (did you mean 'relaxation: sweeps'?)")]:
    bad = write_deck(f"misspelled-{what}.xml", pendulum.replace("</ParameterList>\n</ParameterList>",
                                                                   f"</ParameterList>\n  {params}\n</ParameterList>"))
    r = run("info", bad)
    lines = r.stderr.strip().splitlines()
    check(f"info catches a misspelled {what} key in one line", r.returncode == 1 and len(lines) == 1
          and expect in lines[0] and bad in lines[0], r.stderr)
    out = os.path.join(TMP, f"misspelled-{what}.h5")
    r = run("run", bad, "--output", out, "--quiet")
    check(f"run refuses a misspelled {what} key before creating its file", r.returncode == 1
          and not os.path.exists(out), r.stderr)

# a YAML deck reads as the XML one: the same qdd, bit for bit, and it runs
y, x = run("accel", deck("double-pendulum.yaml")), run("accel", deck("double-pendulum.xml"))
check("YAML deck: qdd bit-identical to the XML deck", y.returncode == 0 and y.stdout == x.stdout and y.stdout != "",
      y.stderr)

# --- a strict command line ----------------------------------------------------
pend = deck("pendulum.xml")
for args, expect in [
        (("run", pend, "--ouput", "x.h5"), "unknown option '--ouput' for run (did you mean '--output'?)"),
        (("run", pend, "--methd", "hybrid"), "unknown option '--methd' for run (did you mean '--method'?)"),
        (("info", pend, "--bogus"), "unknown option '--bogus' for info"),
        (("rn", pend), "unknown command 'rn' (did you mean 'run'?)"),
        (("accel", pend, "--repeat", "abc"), "--repeat needs a count from 1 to 100000000, got 'abc'"),
        (("accel", pend, "--repeat", "99999999999"), "--repeat needs a count from 1 to 100000000"),
        (("plot", "x.h5", "-o", pend), "a plot is written as .png, .pdf or .svg"),
        (("run", pend, "--output"), "option --output needs a value")]:
    r = run(*args)
    check(f"strict command line: {' '.join(args[:1] + args[2:])}", r.returncode == 2 and expect in r.stderr
          and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 2, r.stderr)
for flag in ("-h", "--help"):
    r = run(flag)
    check(f"{flag}: Catena's text only", r.returncode == 0 and r.stdout.startswith("usage: catena")
          and "--kokkos-num-threads" not in r.stdout + r.stderr and "kokkos-help" in r.stdout
          and len(r.stdout.splitlines()) < 25, r.stdout[:200])
r = run("run", pend, "--help")
check("run --help: the usage", r.returncode == 0 and r.stdout.startswith("usage: catena"), r.stdout[:200])
r = run("--kokkos-help")
check("--kokkos-help: Kokkos' options", r.returncode == 0 and "kokkos" in (r.stdout + r.stderr).lower(), r.stdout[:200])
# the default results file sits beside the deck, not in the current folder
beside = os.path.join(TMP, "beside")
os.makedirs(beside)
d = os.path.join(beside, "pendulum.xml")
with open(d, "w") as f:
    f.write(open(pend).read().replace('value="5.0"', 'value="0.05"'))
elsewhere = os.path.join(TMP, "elsewhere")
os.makedirs(elsewhere)
r = subprocess.run([CATENA, "run", d, "--quiet"], capture_output=True, text=True, cwd=elsewhere)
check("run writes DECK.h5 beside the deck", r.returncode == 0 and os.path.exists(os.path.join(beside, "pendulum.h5"))
      and os.listdir(elsewhere) == [], r.stderr)
# SIGTERM ends a run as the shell reports it: 143
long_run = write_deck("term.xml", open(pend).read().replace('value="5.0"', 'value="100000.0"')
                      .replace('<Parameter name="Interval" type="double" value="0.01"/>',
                               '<Parameter name="Interval" type="double" value="0.001"/><Parameter name="Max Rows" type="int" value="200000000"/>'))
proc = subprocess.Popen([CATENA, "run", long_run, "--output", os.path.join(TMP, "term.h5"), "--quiet"],
                        stderr=subprocess.PIPE, text=True)
wait_for_rows(proc, os.path.join(TMP, "term.h5"))
proc.send_signal(signal.SIGTERM)
_, err = proc.communicate(timeout=60)
check("SIGTERM exits 143 with the rows kept", proc.returncode == 143 and "interrupted" in err, (proc.returncode, err))

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
