#!/usr/bin/python3
"""The N four-bar benchmark (scripts/four-bar-ladder.py): cost per evaluation
and 20 s runs against N, before and after the redundant rows of Gamma are
dropped, in one run.

    bench/four_bar_ladder.py CATENA [--n 10,20,40,80] [--final-time 20] [--repeat 2000]
                             [--before-runs 10] [--runs 10,20,40,80] [--solvers dense,direct,...]
                             [--tolerances 1e-10] [--out bench/results/four-bar-ladder.csv]

"before" is `Solver Type` `Dense`: Gamma assembled densely and solved in the
minimum-norm sense by its eigendecomposition, what every solve of a
redundant loop did before (the sparse LDL^T found Gamma singular and fell
back to that solve, O(m^3) in Gamma's m rows). "after" is `Direct` (sparse
LDL^T of Gamma with the redundant rows dropped, the regularized solve at
singular positions) and `Pseudo Block CG` with `BLOCK_RELAXATION` (Ifpack2),
`CUT BLOCKS` or `RANK LDLT` (Catena's) (Belos on the same rows). "tree" is the uncut O(n) recursion of the same 2N+1 bodies with
the loop joints removed (the issue's yardstick). The error is that of the
first crank's tip against the one-degree-of-freedom reduction over every
output row (every 0.05 s) of the run; "branch" is the largest |sin| of a
crank's angle less the first crank's over the rows (zero on the
parallelogram branch: a value near 1 is a switch to another branch of the
mechanism at a singular position). Every whole run is made at each of
`--tolerances` (Dormand-Prince's absolute and relative tolerance; the
steps are at most the output interval, 0.05 s). `catena accel` repeats one
evaluation, whose warm start is then exact (no Krylov iteration); the runs
give the cost per evaluation along the motion too (`run_us_per_eval`: the
run's own timer over its evaluations, the integrator and output included),
beside the uncut tree's along its own run at the same tolerance.
"""
import argparse
import csv
import importlib.util
import os
import re
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("ladder", os.path.join(HERE, "..", "scripts", "four-bar-ladder.py"))
ladder = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ladder)

SOLVERS = {"dense": ("before: Dense (dense minimum-norm)", "Dense", None),
           "direct": ("after: Direct (sparse LDLT, rows dropped)", "Direct", None),
           "cg-block": ("after: Pseudo Block CG + BLOCK_RELAXATION", "Pseudo Block CG", "BLOCK_RELAXATION"),
           "cg-cut-blocks": ("after: Pseudo Block CG + CUT BLOCKS", "Pseudo Block CG", "CUT BLOCKS"),
           "cg-rank-ldlt": ("after: Pseudo Block CG + RANK LDLT", "Pseudo Block CG", "RANK LDLT")}


def write_deck(path, n, final_time, solver, prec, loops=True, tolerance=1e-10, baumgarte=50.0):
    text = ladder.deck(n, final_time=final_time, solver=solver, tolerance=tolerance, baumgarte=baumgarte)
    if prec:
        text = text.replace('</ParameterList>\n</ParameterList>\n',
                            f'</ParameterList>\n  <ParameterList name="Preconditioner">\n'
                            f'    <Parameter name="Type" type="string" value="{prec}"/>\n'
                            f'  </ParameterList>\n</ParameterList>\n')
    if not loops:
        text = re.sub(r'<ParameterList name="Loop Joints">.*?\n    </ParameterList>\n', '', text, flags=re.S)
        text = re.sub(r'<ParameterList name="Linear Solver">.*?</ParameterList>\n', '', text, flags=re.S)
        text = re.sub(r'<ParameterList name="Constraint Stabilization">.*?</ParameterList>\n', '', text, flags=re.S)
    with open(path, "w") as f:
        f.write(text)


def accel_ns(catena, deck, repeat, method=None):
    cmd = [catena, "accel", deck, "--repeat", str(repeat)] + (["--method", method] if method else [])
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    m = re.search(r"median (\d+) ns, min (\d+) ns", p.stderr)
    return float(m.group(1)), float(m.group(2))


def gamma_rows(catena, deck):
    p = subprocess.run([catena, "info", deck], capture_output=True, text=True, check=True)
    # "redundant X of Y rows of Gamma dropped": Y every loop row, Y - X kept
    # (the out-of-plane ones never formed, Gamma's own row count the kept)
    rows = int(re.search(r"Gamma\s+(\d+) rows", p.stdout).group(1))
    m = re.search(r"redundant\s+(\d+) of (\d+) rows", p.stdout)
    return (int(m.group(2)), int(m.group(2)) - int(m.group(1))) if m else (rows, rows)


def run(catena, deck, n, timeout):
    out = deck.replace(".xml", ".h5")
    t0 = time.perf_counter()
    try:
        p = subprocess.run([catena, "run", deck, "--output", out, "--overwrite", "--quiet"], capture_output=True,
                           text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"wall_s": float("nan"), "status": f"over {timeout} s"}
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        m = re.search(r"stopped at t = ([0-9.]+)", p.stderr)
        return {"wall_s": wall, "simulated_s": float(m.group(1)) if m else float("nan"),
                "status": "failed: " + p.stderr.strip().splitlines()[-1][:120]}
    with h5py.File(out, "r") as h:
        names = [s.decode() if isinstance(s, bytes) else s for s in h["model/coordinate_names"][()]]
        t = h["time"][()]
        q = h["q"][()]
        phi = q[:, names.index("hinge0.q0")]
        cranks = np.array([q[:, names.index(f"hinge{i}.q0")] for i in range(n + 1)])
        evals = int(h["stats/evaluations"][()][-1])
        run_wall = float(h["stats/wall_time"][()][-1])
        singular = int(h["solver/singular_solves"][()][-1]) if "solver/singular_solves" in h else 0
        iterations = float(h["solver/iterations"][()][-1]) if "solver/iterations" in h else float("nan")
    ref = np.array(ladder.four_bar_ladder_reference(n, list(t)))
    err = np.hypot(np.cos(phi) - np.cos(ref), np.sin(phi) - np.sin(ref))
    branch = float(np.abs(np.sin(cranks - cranks[0])).max())
    return {"wall_s": wall, "evaluations": evals, "tip_error": float(err.max()), "branch": branch,
            "singular_solves": singular, "simulated_s": float(t[-1]), "status": "ok",
            "iterations_per_solve": iterations, "run_us_per_eval": 1e6 * run_wall / max(evals, 1)}


def tree_run_us_per_eval(catena, deck, timeout):
    """The uncut tree's wall per evaluation along its own 20 s run (the run's
    own timer, stats/wall_time: integrator and output included, start-up not)"""
    out = deck.replace(".xml", ".h5")
    if os.path.exists(out):
        os.remove(out)
    subprocess.run([catena, "run", deck, "--output", out, "--quiet"], capture_output=True, text=True, timeout=timeout,
                   check=True)
    with h5py.File(out, "r") as h:
        return 1e6 * float(h["stats/wall_time"][()][-1]) / int(h["stats/evaluations"][()][-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("catena")
    ap.add_argument("--n", default="10,20,40,80")
    ap.add_argument("--final-time", type=float, default=20.0)
    ap.add_argument("--repeat", type=int, default=2000)
    ap.add_argument("--before-runs", default="10", help="N for which the 'before' solver runs the whole trajectory")
    ap.add_argument("--runs", default="10,20,40,80", help="N for which the 'after' solvers run the whole trajectory")
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--solvers", default=",".join(SOLVERS), help="of " + ", ".join(SOLVERS))
    ap.add_argument("--tolerances", default="1e-10", help="Dormand-Prince tolerances of the whole runs")
    ap.add_argument("--baumgarte", type=float, default=50.0, help="Baumgarte's alpha and beta of the ladder [1/s]")
    ap.add_argument("--out", default=os.path.join(HERE, "results", "four-bar-ladder.csv"))
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="catena-ladder-bench-")
    before_runs = {int(x) for x in a.before_runs.split(",") if x}
    after_runs = {int(x) for x in a.runs.split(",") if x}
    rows = []
    tree_runs = {}
    for n in [int(x) for x in a.n.split(",")]:
        tree = os.path.join(tmp, f"tree-{n}.xml")
        write_deck(tree, n, a.final_time, "Direct", None, loops=False)
        tree_med, tree_min = accel_ns(a.catena, tree, a.repeat * 4, "recursive")
        for label, solver, prec in [SOLVERS[k] for k in a.solvers.split(",")]:
            deck = os.path.join(tmp, f"ladder-{n}-{solver.replace(' ', '_')}.xml")
            write_deck(deck, n, a.final_time, solver, prec)
            before, after = gamma_rows(a.catena, deck)
            med, mn = accel_ns(a.catena, deck, max(20, a.repeat // (n if solver == "Dense" else 1)))
            row = {"N": n, "bodies": 2 * n + 1, "solver": label, "baumgarte": a.baumgarte, "gamma_rows": before, "gamma_rows_kept": after,
                   "eval_median_us": med / 1e3, "eval_min_us": mn / 1e3, "tree_sweep_us": tree_med / 1e3,
                   "eval_over_tree": med / tree_med}
            if not ((solver != "Dense" and n in after_runs) or (solver == "Dense" and n in before_runs)):
                rows.append(row)
                print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()), flush=True)
                continue
            for tol in [float(x) for x in a.tolerances.split(",")]:
                runDeck = deck.replace(".xml", f"-{tol:g}.xml")
                write_deck(runDeck, n, a.final_time, solver, prec, tolerance=tol, baumgarte=a.baumgarte)
                r = dict(row, tolerance=tol)
                r.update(run(a.catena, runDeck, n, a.timeout))
                if (n, tol) not in tree_runs:
                    treeRun = tree.replace(".xml", f"-{tol:g}.xml")
                    write_deck(treeRun, n, a.final_time, "Direct", None, loops=False, tolerance=tol)
                    tree_runs[(n, tol)] = tree_run_us_per_eval(a.catena, treeRun, a.timeout)
                r["tree_run_us_per_eval"] = tree_runs[(n, tol)]
                if "run_us_per_eval" in r:
                    r["run_eval_over_tree"] = r["run_us_per_eval"] / r["tree_run_us_per_eval"]
                rows.append(r)
                print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in r.items()), flush=True)
    keys = ["N", "bodies", "solver", "baumgarte", "gamma_rows", "gamma_rows_kept", "eval_median_us", "eval_min_us",
            "tree_sweep_us", "eval_over_tree", "tolerance", "wall_s", "evaluations", "tip_error", "branch", "singular_solves",
            "simulated_s", "status", "iterations_per_solve", "run_us_per_eval", "tree_run_us_per_eval", "run_eval_over_tree"]
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    print("wrote", a.out)


if __name__ == "__main__":
    sys.exit(main())
