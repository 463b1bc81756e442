#!/usr/bin/python3
"""catena render on two example decks (branched-tree, and four-bar with its
loop): a PNG of several times of each, then a PNG at one time and a GIF of
the tree, an MP4 of the four-bar (where ffmpeg is installed); and the command
line's errors.

usage: render_test.py CATENA SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
from PIL import Image
import numpy as np

catena, source = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def short_deck(name, tmp, final_time):
    text = open(os.path.join(source, "input-decks", name + ".xml")).read()
    text, n = re.subn(r'(name="Final Time" type="double" value=")[^"]*"', rf'\g<1>{final_time}"', text)
    assert n == 1, name
    path = os.path.join(tmp, name + ".xml")
    open(path, "w").write(text)
    return path


def catena_run(*args, timeout=120):
    return subprocess.run([catena, *args], capture_output=True, text=True, timeout=timeout)


def drawn_fraction(png):
    """Share of pixels that are not the white background (the mechanism is drawn and fills the view)."""
    a = np.asarray(Image.open(png).convert("L"), dtype=float)
    return float((a < 200).mean())


with tempfile.TemporaryDirectory() as tmp:
    for deck_name, t_final in (("branched-tree", 0.6), ("four-bar", 1.0)):
        deck = short_deck(deck_name, tmp, t_final)
        h5 = os.path.join(tmp, deck_name + ".h5")
        p = catena_run("run", deck, "--quiet", "--output", h5)
        check(p.returncode == 0, f"{deck_name}: catena run ({p.stderr.strip()[-200:]})")

        png = os.path.join(tmp, deck_name + ".png")
        p = catena_run("render", h5, "-o", png)
        check(p.returncode == 0 and os.path.exists(png), f"{deck_name}: render -o .png ({p.stderr.strip()[-300:]})")
        m = re.search(r"camera: a cube of ([0-9.e+-]+) m about \(([^)]*)\)", p.stdout)
        with h5py.File(h5, "r") as f:
            pts = f["visual/points"][:].reshape(-1, 3)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        if m:
            side, center = float(m.group(1)), np.array([float(x) for x in m.group(2).split(",")])
            inside = np.all(center - side / 2 <= lo + 1e-9) and np.all(hi <= center + side / 2 + 1e-9)
            check(inside and side <= 1.2 * (hi - lo).max(),
                  f"{deck_name}: the camera holds every point of every row, tightly (cube {side:.3g} m, motion {(hi - lo).max():.3g} m)")
        else:
            check(False, f"{deck_name}: render says where the camera is ({p.stdout.strip()})")
        if os.path.exists(png):
            im = Image.open(png)
            check(im.size == (800, 600), f"{deck_name}: the PNG is 800x600 (got {im.size})")
            frac = drawn_fraction(png)
            check(0.02 < frac < 0.9, f"{deck_name}: the PNG shows the mechanism ({100 * frac:.1f}% of the pixels drawn)")

        if deck_name == "branched-tree":
            one = os.path.join(tmp, deck_name + "-t.png")
            p = catena_run("render", h5, "-o", one, "--time", "0.3", "--size", "400x300")
            check(p.returncode == 0 and Image.open(one).size == (400, 300) and "(1 time;" in p.stdout,
                  f"{deck_name}: render --time 0.3 --size 400x300")
            p = catena_run("render", h5, "-o", one, "--time", "0.5,0,0.25", "--size", "400x300")
            check(p.returncode == 0 and "(3 times;" in p.stdout, f"{deck_name}: render --time 0.5,0,0.25 ({p.stdout.strip()[:80]})")
            gif = os.path.join(tmp, deck_name + ".gif")
            p = catena_run("render", h5, "-o", gif, "--frames", "8", "--fps", "10", "--size", "320x240")
            check(p.returncode == 0 and os.path.exists(gif), f"{deck_name}: render -o .gif ({p.stderr.strip()[-300:]})")
            if os.path.exists(gif):
                im = Image.open(gif)
                check(getattr(im, "n_frames", 1) == 8, f"{deck_name}: the GIF has 8 frames (got {getattr(im, 'n_frames', 1)})")
        elif shutil.which("ffmpeg"):
            mp4 = os.path.join(tmp, deck_name + ".mp4")
            p = catena_run("render", h5, "-o", mp4, "--frames", "6", "--size", "320x240")
            ok = p.returncode == 0 and os.path.exists(mp4) and os.path.getsize(mp4) > 1000
            check(ok, f"{deck_name}: render -o .mp4 ({p.stderr.strip()[-300:]})")
            if ok:
                probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                        "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", mp4],
                                       capture_output=True, text=True)
                check(probe.stdout.strip() == "6", f"{deck_name}: the MP4 has 6 frames ({probe.stdout.strip()})")
        else:
            print("skip mp4: no ffmpeg")

    # the command line: formats, values, files without geometry
    h5 = os.path.join(tmp, "four-bar.h5")
    for args, expect, code in (
        (["-o", os.path.join(tmp, "x.jpg")], "written as .png, .gif or .mp4", 2),
        (["-o", os.path.join(tmp, "x.gif"), "--time", "1"], "--time goes with a .png", 2),
        (["--frames", "0"], "--frames needs a whole number from 1 to 10000", 2),
        (["--frames", "2.5"], "--frames needs a whole number", 2),
        (["--fps", "fast"], "--fps needs a number", 2),
        (["--time", "0.1,,0.2"], "--time needs a number", 2),
        (["--size", "10x10"], "width and height must be 64 to 4096", 2),
        (["--colour", "red"], "unknown option '--colour' for render", 2),
    ):
        p = catena_run("render", h5, *args)
        check(p.returncode == code and expect in p.stderr, f"render {' '.join(args)}: exit {code}, '{expect}' ({p.stderr.strip()[:200]})")
    p = catena_run("render", os.path.join(tmp, "missing.h5"))
    check(p.returncode == 2 and "does not exist" in p.stderr, "render of a missing file says so")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
