#!/usr/bin/python3
"""Plot the solver comparison table written by `catena compare`.

usage: plot_compare.py TABLE.csv [-o OUT.png]

One PNG, one horizontal bar per configuration in three panels:
  * iterations per Gamma solve: the mean (bar) and the largest (marker)
  * mean wall time per solve and per evaluation [us]
  * the largest q-double-dot error relative to max |qdd| and the largest
    relative residual (log scale)
Failed configurations are drawn in red (their numbers cover the evaluations
before the failure); skipped ones, and failures at the first evaluation, are
named but have no bars. Exact results (error 0) get a bar at 1e-17.

Exit status: 0 on success, 2 for a missing or malformed table.
Needs Debian's python3-matplotlib (hence /usr/bin/python3).
"""
import argparse
import csv
import os
import sys


def fail(msg):
    print(f"plot_compare.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    fail(f"{e}; install python3-matplotlib and run with /usr/bin/python3")

COLUMNS = ["configuration", "status", "mean_iterations", "max_iterations", "mean_solve_time_s",
           "mean_evaluation_time_s", "max_relative_residual", "max_qdd_error"]


def number(text):
    return float(text) if text not in ("", None) else None


def read_table(path):
    if not os.path.exists(path):
        fail(f"table '{path}' does not exist")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"'{path}' has no configurations")
    missing = [c for c in COLUMNS if c not in rows[0]]
    if missing:
        fail(f"'{path}' lacks the columns {', '.join(missing)}: not a catena compare table")
    return rows


def legend(ax):
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize="small", frameon=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("table")
    ap.add_argument("-o", "--output", help="PNG file (default: the table with .png)")
    args = ap.parse_args()
    rows = read_table(args.table)
    out = args.output or os.path.splitext(args.table)[0] + ".png"

    names = [r["configuration"] + ("" if r["status"] == "ok" else f" ({r['status']})") for r in rows]
    colors = ["tab:red" if r["status"] == "failed" else "tab:blue" for r in rows]
    y = list(range(len(rows)))
    ran = [r["status"] != "skipped" and int(r["evaluations"] or 0) > 0 for r in rows]

    def series(column, scale=1.0):
        return [(number(r[column]) or 0.0) * scale if ok else 0.0 for r, ok in zip(rows, ran)]

    fig, axes = plt.subplots(1, 3, sharey=True, figsize=(15, 1.2 + 0.32 * len(rows)))
    ax = axes[0]
    ax.barh(y, series("mean_iterations"), color=colors, alpha=0.8, label="mean")
    ax.plot(series("max_iterations"), y, "k|", markersize=12, label="max")
    ax.set_xlabel("iterations per solve")
    legend(ax)

    ax = axes[1]
    h = 0.4
    ax.barh([v - h / 2 for v in y], series("mean_solve_time_s", 1e6), height=h, color=colors, label="per solve")
    ax.barh([v + h / 2 for v in y], series("mean_evaluation_time_s", 1e6), height=h, color="tab:gray",
            alpha=0.6, label="per evaluation")
    ax.set_xscale("log")
    ax.set_xlabel("mean wall time [us]")
    legend(ax)

    ax = axes[2]
    err = series("max_qdd_error")
    res = series("max_relative_residual")
    floor = 1e-17  # exact results still get a visible bar on the log axis
    ax.barh([v - h / 2 for v in y], [max(e, floor) if ok else 0 for e, ok in zip(err, ran)], height=h,
            color=colors, label="max qdd error / max |qdd|")
    ax.barh([v + h / 2 for v in y], [max(r, floor) if ok and r > 0 else 0 for r, ok in zip(res, ran)],
            height=h, color="tab:orange", alpha=0.7, label="max relative residual")
    ax.set_xscale("log")
    ax.set_xlabel("error")
    legend(ax)

    axes[0].set_yticks(y)
    axes[0].set_yticklabels(names, fontsize="small")
    axes[0].invert_yaxis()
    for a in axes:
        a.grid(axis="x", alpha=0.3)
    fig.suptitle(f"solver comparison: {os.path.basename(args.table)}")
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=110, bbox_inches="tight")  # the legends sit below the panels
    except OSError as e:
        fail(f"cannot write '{out}': {e}")


if __name__ == "__main__":
    main()
