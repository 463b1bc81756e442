#!/usr/bin/python3
"""Emulates the paper's Fig. 5 (CPU time of one evaluation vs the number of
processors N_P) from what catena-bench-fig5 measured on one process, as the
paper did: the critical path of one evaluation on N_P processors.

Per N_P and method (hybrid: N_P subchains; descriptor: every joint cut, the
bodies dealt out in contiguous runs), with p over the emulated ranks:

  T = max_p(kin_p + sweep_p) + solve + max_p(back_p + gather_p) + comm

  sweep_p, back_p   measured for rank p's own subchains (fig5-ranks.csv)
  solve             the one-process solve time / N_P (rows and work of
                    Gamma F_c = Psi dealt out evenly; optimistic for small
                    Gamma, where Belos' fixed cost per iteration dominates)
                    + iterations * (3 alpha log2 N_P + (6 log2 N_P + 10) beta)
                    + 2 alpha + 76 beta             (the paper's Table 1)
  kin_p, gather_p   two models:
    paper   each processor forms only its own bodies' kinematics and qdd:
            the one-process phases scaled by rank p's share of the bodies
    catena  as Catena runs today: every rank forms the kinematics of the
            subchains it needs, its own and the proximal ones (measured per
            rank), and gathers each rank's qdd, F_c and cut-joint shares
            with one MPI_Allgatherv of gather_doubles in all:
            log2 N_P alpha + 8 n (N_P - 1) / N_P beta

alpha, beta come from the ping-pong (pingpong-fit.csv); "ideal" is the
paper's model with alpha = beta = 0, the paper's own Fig. 5 setting.
Writes fig5-emulated.csv, with the MPI measurements (fig5-measure.csv) next
to the emulation where both exist.
"""
import csv
import math
import os
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "bench/results"


def rows(name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        sys.exit(f"emulate_fig5.py: {path} is missing (run scripts/run-benchmarks.sh)")
    with open(path) as f:
        return list(csv.DictReader(f))


fit = rows("pingpong-fit.csv")[0]
alpha, beta = float(fit["alpha_ns"]), float(fit["beta_ns_per_byte"])
phases = {(int(r["bodies"]), r["method"], int(r["np"])): r for r in rows("fig5-phases.csv")}
ranks = {}
for r in rows("fig5-ranks.csv"):
    ranks.setdefault((int(r["bodies"]), r["method"], int(r["np"])), []).append(r)
measured = {}
for r in rows("fig5-measure.csv"):
    measured[(int(r["bodies"]), r["method"], int(r["ranks"]))] = float(r["ns_per_eval_median"])


def solve_ns(ph, np_, a, b):
    iters = float(ph["iterations_per_solve"])
    t = float(ph["solve_ns"]) / np_
    if np_ > 1 and int(ph["cuts"]) > 0:
        lg = math.log2(np_)
        t += iters * (3 * a * lg + (6 * lg + 10) * b) + 2 * a + 76 * b
    return t


def emulate(key, model, a, b):
    n, _, np_ = key
    ph, rk = phases[key], ranks[key]
    kin, gather = float(ph["kinematics_ns"]), float(ph["gather_ns"])
    pre = post = 0.0
    for r in rk:
        share = int(r["bodies_on_rank"]) / n
        if model == "paper":
            k, g = kin * share, gather * share
        else:
            k, g = float(r["kinematics_ns"]), float(r["gather_ns"])
        pre = max(pre, k + float(r["sweep_ns"]))
        post = max(post, float(r["backsub_ns"]) + g)
    t = pre + solve_ns(ph, np_, a, b) + post
    if model == "catena" and np_ > 1:
        t += math.log2(np_) * a + 8 * int(ph["gather_doubles"]) * (np_ - 1) / np_ * b
    return t


with open(os.path.join(out, "fig5-emulated.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["bodies", "method", "np", "cuts", "iterations_per_solve", "ideal_ns", "paper_ns", "catena_ns",
                "measured_ns", "alpha_ns", "beta_ns_per_byte"])
    for key in sorted(phases, key=lambda k: (k[0], k[1], k[2])):
        ph = phases[key]
        m = measured.get(key)
        w.writerow([key[0], key[1], key[2], ph["cuts"], ph["iterations_per_solve"],
                    round(emulate(key, "paper", 0.0, 0.0)), round(emulate(key, "paper", alpha, beta)),
                    round(emulate(key, "catena", alpha, beta)), "" if m is None else round(m),
                    alpha, beta])
print("emulated Fig. 5 in", os.path.join(out, "fig5-emulated.csv"))
