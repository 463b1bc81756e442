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


# ---- the paper's section III (catena-bench-paper, catena-bench-fig5) ----

fits = []  # figure, series, n_min, n_max, points, exponent


def exponent(n, y, lo, hi, figure, series):
    """Least-squares slope of log y vs log n over lo <= n <= hi, recorded in paper-fits.csv."""
    n, y = np.asarray(n, float), np.asarray(y, float)
    sel = (n >= lo) & (n <= hi) & (y > 0)
    if sel.sum() < 2:
        return None
    k = np.polyfit(np.log(n[sel]), np.log(y[sel]), 1)[0]
    fits.append((figure, series, int(n[sel].min()), int(n[sel].max()), int(sel.sum()), round(float(k), 3)))
    return k


def fig4_series(r):
    keys = []
    for x in r:
        key = (x["method"], x["cuts"] if x["method"] == "hybrid" else "", x["solver"])
        if key not in keys:
            keys.append(key)
    for key in keys:
        pts = sorted((int(x["bodies"]), float(x["ns_per_eval_median"]), float(x["iterations_per_solve"]))
                     for x in r if (x["method"], x["cuts"] if x["method"] == "hybrid" else "", x["solver"]) == key)
        label = {"state-space": "state-space O(n)",
                 "descriptor": "full descriptor, Jacobi-CG" + (" (Eigen)" if key[2] == "eigen-cg" else " (Trilinos)")
                 }.get(key[0], f"hybrid, {key[1]} cuts, {key[2]}")
        yield key, label, np.array([p[0] for p in pts]), np.array([p[1] for p in pts]), np.array([p[2] for p in pts])


r = rows("paper-fig4.csv")
if r:
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    series = list(fig4_series(r))
    base = {int(n): t for key, _, ns, ts, _ in series if key[0] == "state-space" for n, t in zip(ns, ts)}
    for key, label, n, t, it in series:
        k_small = exponent(n, t, 2, 32, "fig4", label)
        k = exponent(n, t, 64, 1 << 30, "fig4", label)
        ax[0].loglog(n, t / 1e3, "o-", ms=4, label=f"{label}: N^{k:.2f} (N ≥ 64)" if k else label)
        ratio = [t_ / base[int(m)] for m, t_ in zip(n, t) if int(m) in base]
        ax[1].semilogx(n[: len(ratio)], ratio, "o-", ms=4, label=label)
        if key[0] != "state-space":
            for m, t_ in zip(n, t):
                if int(m) in base:
                    fits.append(("fig4-ratio", label + " / state-space", int(m), int(m), 1, round(t_ / base[int(m)], 2)))
    ax[0].set_xlabel("bodies N")
    ax[0].set_ylabel("µs per evaluation (along an RK4 trajectory)")
    ax[0].set_title("Fig. 4: one evaluation, Fig. 4 chain")
    ax[1].set_xlabel("bodies N")
    ax[1].set_ylabel("time / state-space time")
    ax[1].set_yscale("log")
    ax[1].set_title("relative to the sequential O(n) method")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper-fig4.png"), dpi=110)
    # iterations per solve of the descriptor along the same trajectories
    for key, label, n, t, it in series:
        if key[0] == "descriptor":
            exponent(n, it, 2, 32, "fig4-iterations", label + ", hold 0")
            exponent(n, it, 64, 1 << 30, "fig4-iterations", label + ", hold 0")

r = rows("paper-iterations.csv")
if r:
    starts = [s_ for s_ in ("rest", "moving") if any(x["start"] == s_ for x in r)]
    fig, ax = plt.subplots(len(starts), 2, figsize=(12, 4.4 * len(starts)), sharey=True, squeeze=False)
    for row, start in zip(ax, starts):
        for a, method in zip(row, ("descriptor", "hybrid")):
            sel = [x for x in r if x["method"] == method and x["start"] == start]
            for prec, hold in sorted({(x["preconditioner"], int(x["hold_order"])) for x in sel}):
                pts = sorted((int(x["bodies"]), float(x["iterations_per_solve"])) for x in sel
                             if x["preconditioner"] == prec and int(x["hold_order"]) == hold)
                n = np.array([p[0] for p in pts])
                it = np.array([p[1] for p in pts])
                label = f"{prec}, hold {hold}"
                k = exponent(n, it, 1, 1 << 30, f"iterations-{method}-{start}", label)
                a.loglog(n, np.maximum(it, 0.1), "o-", ms=4, label=f"{label}: N^{k:.2f}" if k is not None else label)
            a.set_xlabel("bodies N")
            a.set_title({"descriptor": "full descriptor (N cuts)", "hybrid": "hybrid (15 cuts)"}[method] +
                        {"rest": ", chain released from rest", "moving": ", random joint speeds ±0.5 rad/s"}[start])
            a.grid(True, which="both", alpha=0.3)
            a.legend(fontsize=7)
        row[0].set_ylabel("CG iterations per solve (tolerance 1e-8)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper-iterations.png"), dpi=110)

r = rows("fig5-emulated.csv")
if r:
    systems = sorted({int(x["bodies"]) for x in r})
    fig, ax = plt.subplots(1, len(systems), figsize=(6 * len(systems), 4.6), squeeze=False)
    for a, n in zip(ax[0], systems):
        for method, color in (("hybrid", "C0"), ("descriptor", "C3")):
            pts = sorted((int(x["np"]), x) for x in r if int(x["bodies"]) == n and x["method"] == method)
            npv = [p[0] for p in pts]
            for col, style, what in (("ideal_ns", ":", "emulated, α = β = 0"), ("paper_ns", "-", "emulated, measured α, β"),
                                     ("catena_ns", "--", "Catena today (emulated)")):
                a.loglog(npv, [float(p[1][col]) / 1e3 for p in pts], style, color=color, marker="o", ms=3,
                         label=f"{method}: {what}")
            meas = [(p[0], float(p[1]["measured_ns"])) for p in pts if p[1]["measured_ns"]]
            if meas:
                a.loglog([m[0] for m in meas], [m[1] / 1e3 for m in meas], "s", color=color, ms=9, mfc="none",
                         mew=2, label=f"{method}: measured, MPI")
        a.set_xscale("log", base=2)
        a.set_xlabel("processors N_P")
        a.set_ylabel("µs per evaluation")
        a.set_title(f"Fig. 5: {n}-body chain")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper-fig5.png"), dpi=110)

r = rows("pingpong.csv")
if r:
    fig, a = plt.subplots(figsize=(5.5, 4))
    b = [float(x["bytes"]) for x in r]
    a.loglog(b, [float(x["ns_one_way_median"]) for x in r], "o", label="measured (median)")
    a.loglog(b, [float(x["ns_fit"]) for x in r], "-", label="α + β·bytes")
    a.set_xlabel("message bytes")
    a.set_ylabel("one-way ns")
    a.set_title("MPI ping-pong, 2 ranks")
    a.grid(True, which="both", alpha=0.3)
    a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pingpong.png"), dpi=110)

r = rows("paper-branched.csv")
if r:
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    for a, system in zip(ax, ("star", "tree")):
        keys = []
        for x in r:
            if x["system"] == system and x["solver"] != "-" or (x["system"] == system and x["method"] == "state-space"):
                key = (x["method"], x["cuts"] if x["method"] == "hybrid" else "", x["ordering"], x["solver"])
                if key not in keys:
                    keys.append(key)
        for key in keys:
            pts = sorted((int(x["bodies"]), float(x["ns_per_eval_median"])) for x in r if x["system"] == system and
                         (x["method"], x["cuts"] if x["method"] == "hybrid" else "", x["ordering"], x["solver"]) == key)
            label = "state-space O(n)" if key[0] == "state-space" else (
                f"descriptor, {key[2]}, {key[3]}" if key[0] == "descriptor" else f"hybrid {key[1]} cuts, {key[3]}")
            n = [p[0] for p in pts]
            t = [p[1] for p in pts]
            k = exponent(n, t, 1, 1 << 30, f"branched-{system}", label)
            a.loglog(n, np.array(t) / 1e3, "o-", ms=4, label=f"{label}: N^{k:.2f}" if k is not None else label)
        a.set_xlabel("bodies N")
        a.set_ylabel("µs per evaluation")
        a.set_title({"star": "star: bodies 2..N on body 1", "tree": "binary tree"}[system])
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper-branched.png"), dpi=110)

r = rows("gamma-pattern.csv")
if r:
    from matplotlib.patches import Rectangle
    orderings = [o for o in ("natural", "rcm") if any(x["ordering"] == o for x in r)]
    fig, ax = plt.subplots(1, len(orderings), figsize=(5.2 * len(orderings), 5), squeeze=False)
    for a, o in zip(ax[0], orderings):
        blocks = [x for x in r if x["ordering"] == o]
        size = max(int(x["row"]) + int(x["rows"]) for x in blocks)
        for x in blocks:
            a.add_patch(Rectangle((int(x["col"]), int(x["row"])), int(x["cols"]), int(x["rows"]), color="k", lw=0))
        a.set_xlim(0, size)
        a.set_ylim(size, 0)
        a.set_aspect("equal")
        bw = max(max(int(x["row"]) + int(x["rows"]), int(x["col"]) + int(x["cols"])) - 1 - min(int(x["row"]), int(x["col"]))
                 for x in blocks)
        a.set_title(f"Γ of the {len({x['row'] for x in blocks})}-body binary tree, full descriptor,\n"
                    f"{'reverse Cuthill–McKee' if o == 'rcm' else 'breadth-first (joint)'} numbering: half-bandwidth {bw}")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gamma-pattern.png"), dpi=110)

if fits:
    with open(os.path.join(out, "paper-fits.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["figure", "series", "n_min", "n_max", "points", "exponent_or_value"])
        w.writerows(fits)
print("plots in", out)
