#!/usr/bin/python3
"""Markdown tables from bench/results/peers.csv for bench/README.md, so
that every number there is copied from the CSV by this script.

    /usr/bin/python3 bench/peers/tables_peers.py [RESULTS_DIR]

Speedups are the CSV's speedup column: the peer's median ns per call over
Catena's, timed in alternating batches in the same run (catena-bench-peers);
the last column uses the fastest batch of each instead (less sensitive to a
loaded machine).
"""
import csv
import os
import statistics
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "bench/results"
with open(os.path.join(out, "peers.csv")) as f:
    rows = list(csv.DictReader(f))

MASS_MATRIX = {"MuJoCo", "KDL-RNE"}  # factor the joint-space mass matrix; the rest are O(n) recursions
models = [m for m in ("chain", "star", "tree") if any(r["model"] == m for r in rows)]
engines = list(dict.fromkeys(r["engine"] for r in rows))


def measured(model):
    return [r for r in rows if r["model"] == model and r["ns_per_call"]]


def fmt_us(ns):
    us = ns / 1e3
    return f"{us:.1f}" if us < 100 else f"{us:.0f}"


for model in models:
    mine = measured(model)
    shown = [e for e in engines if any(r["engine"] == e for r in mine)]
    sizes = sorted({int(r["bodies"]) for r in mine})
    print(f"\n#### {model}: µs per call (speedup = peer / Catena, same run)\n")
    print("| N | Catena | " + " | ".join(shown) + " | Catena vs the fastest peer | same, from min times |")
    print("|---:|---:|" + "---:|" * len(shown) + "---|---|")
    for n in sizes:
        at = {r["engine"]: r for r in mine if int(r["bodies"]) == n}
        catena = statistics.median(float(r["catena_ns_per_call"]) for r in at.values())
        cells = []
        for e in shown:
            r = at.get(e)
            cells.append(f"{fmt_us(float(r['ns_per_call']))} ({float(r['speedup']):.1f}×)" if r else "–")
        best = min(at.values(), key=lambda r: float(r["speedup"]))
        min_ratio = {e: float(r["ns_per_call_min"]) / float(r["catena_ns_per_call_min"]) for e, r in at.items()}
        best_min = min(min_ratio, key=min_ratio.get)
        print(f"| {n} | {fmt_us(catena)} | " + " | ".join(cells) +
              f" | {float(best['speedup']):.2f}× ({best['engine']}) | {min_ratio[best_min]:.2f}× ({best_min}) |")

print("\n#### agreement: max |qdd_peer − qdd_Catena| / max |qdd_Catena|\n")
print("| N | " + " | ".join(f"{m}: O(n) peers | {m}: mass-matrix peers" for m in models) + " |")
print("|---:|" + "---:|---:|" * len(models))
for n in sorted({int(r["bodies"]) for r in rows}):
    cells = []
    for m in models:
        for group in (False, True):
            d = [float(r["max_rel_diff"]) for r in measured(m)
                 if int(r["bodies"]) == n and (r["engine"] in MASS_MATRIX) == group]
            cells.append(f"{max(d):.1e}" if d else "–")
    print(f"| {n} | " + " | ".join(cells) + " |")

print("\n#### skipped (first size skipped per model and engine)\n")
seen = set()
for r in rows:
    key = (r["model"], r["engine"])
    if not r["ns_per_call"] and key not in seen:
        seen.add(key)
        print(f"- {r['model']}, {r['engine']}, N ≥ {r['bodies']}: {r['note']}")

print("\n#### setup (building the engine's model), seconds, largest N measured\n")
for model in models:
    parts = []
    for e in engines:
        mine = [r for r in measured(model) if r["engine"] == e]
        if mine:
            last = max(mine, key=lambda r: int(r["bodies"]))
            parts.append(f"{e} {float(last['setup_s']):.2f} s at N = {last['bodies']}")
    print(f"- {model}: " + "; ".join(parts))
