#!/usr/bin/env python3
"""Hostile input: every deck of tests/bad-decks/ (and a few made here: deep
nesting, a device, a FIFO, a folder, a missing file, a huge file) must end
`catena info` and `catena run` with exit 1 and the one line expected.txt
gives for it, quickly, within bounded memory, without a crash, and without
touching an existing results file (`run --output existing.h5 --overwrite`).

usage: bad_decks_test.py CATENA_EXECUTABLE SOURCE_DIR
Prints 'N passed, N failed' and exits non-zero on a failure.
"""
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

CATENA, SRC = os.path.abspath(sys.argv[1]), sys.argv[2]
BAD = os.path.join(SRC, "tests", "bad-decks")
TMP = tempfile.mkdtemp(prefix="catena-bad-")
TIMEOUT_S, MAX_RSS_MB = 60, 1024
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = passed + bool(cond), failed + (not cond)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def run(args, cwd):
    """(exit code or -signal, stderr, seconds, peak resident MB) of catena ARGS."""
    start = time.monotonic()
    with tempfile.TemporaryFile() as err:
        p = subprocess.Popen([CATENA, *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=err,
                             stdin=subprocess.DEVNULL)
        deadline = start + TIMEOUT_S
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() > deadline:
                p.kill()
                pid, status, usage = os.wait4(p.pid, 0)
                break
            time.sleep(0.02)
        err.seek(0)
        text = err.read().decode("utf-8", "replace")
    code = os.waitstatus_to_exitcode(status)
    return code, text, time.monotonic() - start, usage.ru_maxrss / 1024.0


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


expected = {}
for line in open(os.path.join(BAD, "expected.txt"), encoding="utf-8"):
    if line.strip() and not line.startswith("#"):
        name, message = line.rstrip("\n").split("\t", 1)
        expected[name] = message

# the cases that cannot be files in the repository
work = os.path.join(TMP, "decks")
shutil.copytree(BAD, work)
with open(os.path.join(work, "deep-nesting.xml"), "w") as f:
    f.write('<ParameterList name="Catena">' + '<ParameterList name="l">' * 12000 + "</ParameterList>" * 12001)
with open(os.path.join(work, "huge.xml"), "w") as f:
    f.write("<!--" + " " * (17 << 20) + "-->")
os.mkfifo(os.path.join(work, "fifo.xml"))
os.mkdir(os.path.join(work, "folder.xml"))
os.symlink("/dev/zero", os.path.join(work, "dev-zero.xml"))

# an existing, good results file the bad runs must leave as it was
good = os.path.join(TMP, "existing.h5")
r = subprocess.run([CATENA, "run", os.path.join(SRC, "input-decks", "pendulum.xml"), "--output", good, "--quiet"],
                   capture_output=True, text=True)
check("a good results file to protect", r.returncode == 0, r.stderr)
before = sha(good)

decks = sorted(f for f in os.listdir(work) if f.endswith(".xml")) + ["missing.xml"]
check(f"at least 40 hostile decks ({len(decks)})", len(decks) >= 40)
for d in decks:
    want = expected.get(d)
    check(f"{d}: an expected message is recorded", want is not None)
    if want is None:
        continue
    for args in (["info", d], ["run", d, "--output", good, "--overwrite", "--quiet"]):
        code, err, seconds, rss = run(args, work)
        lines = err.strip().splitlines()
        ok = code == 1 and len(lines) == 1 and lines[0] == f"catena: {want}"
        check(f"{args[0]} {d}: exit 1, one line", ok, f"exit {code}, stderr {err.strip()[:400]!r}")
        check(f"{args[0]} {d}: {seconds:.1f} s, {rss:.0f} MB", seconds < TIMEOUT_S and rss < MAX_RSS_MB)
    check(f"{d}: the existing results file is untouched", sha(good) == before and
          not os.path.exists(good + ".partial"))

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
