#!/usr/bin/python3
"""Plots bench/results/peers.csv (written by catena-bench-peers): ns per
forward-dynamics call against N, log-log, one panel per model, one line per
engine, Catena's O(n) recursion from the same run in black.

    /usr/bin/python3 bench/peers/plot_peers.py [RESULTS_DIR]
"""
import csv
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "bench/results"
path = os.path.join(out, "peers.csv")
with open(path) as f:
    rows = list(csv.DictReader(f))
if not rows:
    sys.exit(f"{path}: no rows")

models = [m for m in ("chain", "star", "tree") if any(r["model"] == m for r in rows)]
engines = list(dict.fromkeys(r["engine"] for r in rows))
titles = {"chain": "Fig. 4 chain", "star": "star (N-1 bodies on one hub)", "tree": "binary tree"}

fig, axes = plt.subplots(1, len(models), figsize=(5.2 * len(models), 4.4), squeeze=False)
for ax, model in zip(axes[0], models):
    mine = [r for r in rows if r["model"] == model]
    # Catena was timed against each peer in turn: plot the median of those
    catena = {}
    for r in mine:
        if r["catena_ns_per_call"]:
            catena.setdefault(int(r["bodies"]), []).append(float(r["catena_ns_per_call"]))
    n = sorted(catena)
    ax.loglog(n, [statistics.median(catena[k]) / 1e3 for k in n], "k-o", lw=2.2, label="Catena O(n)")
    for e in engines:
        pts = [(int(r["bodies"]), float(r["ns_per_call"])) for r in mine if r["engine"] == e and r["ns_per_call"]]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] / 1e3 for p in pts], "o-", ms=4, label=e)
    ax.set_title(titles[model])
    ax.set_xlabel("bodies N")
    ax.set_ylabel("µs per forward-dynamics call")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "peers.png"), dpi=110)
print("wrote", os.path.join(out, "peers.png"))
