#!/usr/bin/env python3
"""A rank that fails alone takes the run down, never hangs: `catena run`
under mpirun with CATENA_FAIL_ON_RANK=R (rank R throws after the first
output interval while the others wait for it in the next exchange) must end
within a bound, non-zero, with rank R's message; a deck error that every
rank sees is said once, by rank 0, with exit 1.

usage: mpi_failure_test.py CATENA SOURCE_DIR MPIEXEC
Prints 'N passed, N failed' and exits non-zero on a failure.
"""
import os
import subprocess
import sys
import tempfile
import time

CATENA, SRC, MPIEXEC = sys.argv[1], sys.argv[2], sys.argv[3]
TMP = tempfile.mkdtemp(prefix="catena-mpifail-")
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = passed + bool(cond), failed + (not cond)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def mpirun(n, args, env=None, timeout=120):
    cmd = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", str(n), CATENA, *args]
    start = time.monotonic()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env={**os.environ, **(env or {})})
        return r.returncode, r.stderr, time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        return None, str(e.stderr), time.monotonic() - start


deck = os.path.join(SRC, "input-decks", "spatial-chain-32-hybrid.xml")
for n, rank in [(2, 1), (3, 2), (3, 0)]:
    out = os.path.join(TMP, f"fail-{n}-{rank}.h5")
    code, err, seconds = mpirun(n, ["run", deck, "--output", out, "--quiet"], {"CATENA_FAIL_ON_RANK": str(rank)})
    check(f"{n} ranks, rank {rank} fails alone: the run ends ({seconds:.1f} s), non-zero, with its message",
          code not in (None, 0) and f"catena: rank {rank} of {n}: " in err and "failure injected on this rank" in err,
          (code, err[-600:]))

bad = os.path.join(TMP, "bad.xml")
with open(bad, "w") as f:
    f.write(open(deck).read().replace('name="Final Time" type="double"', 'name="Final Tme" type="double"'))
code, err, seconds = mpirun(3, ["run", bad, "--output", os.path.join(TMP, "bad.h5")])
lines = [l for l in err.strip().splitlines() if l.startswith("catena:")]
check("a deck error on every rank: exit 1, said once", code == 1 and len(lines) == 1 and "Final Tme" in lines[0],
      (code, err[-600:]))

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
