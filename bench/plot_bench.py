#!/usr/bin/python3
"""Plots the CSV files that scripts/run-benchmarks.sh writes."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "bench/results"


def rows(name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
for name, label in (("recursion.csv", "O(n) recursion"), ("recursion-mass-matrix.csv", "O(n³) mass matrix")):
    r = rows(name)
    if r:
        n = np.array([float(x["bodies"]) for x in r])
        ns = np.array([float(x["ns_per_call_median"]) for x in r])
        ax[0].loglog(n, ns / 1e3, "o-", label=label)
        ax[1].semilogx(n, ns / n, "o-", label=label)
ax[0].set_xlabel("bodies N")
ax[0].set_ylabel("µs per evaluation")
ax[0].set_title("one evaluation of qdd, Fig. 4 chain")
ax[1].set_xlabel("bodies N")
ax[1].set_ylabel("ns per body")
ax[1].set_ylim(bottom=0, top=400)
ax[1].set_title("cost per body")
for a in ax:
    a.grid(True, which="both", alpha=0.3)
    a.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "recursion.png"), dpi=110)

r = rows("hybrid-cuts.csv")
if r:
    fig, a = plt.subplots(figsize=(6, 4.2))
    for solver in ("direct", "cg"):
        pts = [(int(x["cuts"]), float(x["ratio_to_uncut"])) for x in r if x["solver"] in (solver, "none")]
        pts.sort()
        a.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"hybrid, {solver}")
    a.axhline(1.0, color="k", lw=0.8)
    a.set_xscale("symlog", linthresh=1)
    a.set_xlim(left=0)
    a.set_xlabel("cut joints (one rank)")
    a.set_ylabel("time / uncut O(n) time")
    a.set_title(f"{r[0]['bodies']}-body chain: cost of cutting")
    a.grid(True, alpha=0.3)
    a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hybrid-cuts.png"), dpi=110)
print("plots in", out)
