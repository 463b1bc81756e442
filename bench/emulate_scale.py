#!/usr/bin/python3
"""Emulates one evaluation of the hybrid method on N_P ranks with the state
distributed, as `catena run` runs it (issue 14), from what
catena-bench-scale measured on one process, and draws its critical path.

Every rank holds one or more balanced subchains (CutSet::balanced(N_P),
cutjoint::distribute). Per rank r, from scale-ranks.csv (rank r's own work,
its messages answered at once): kin_r (kinematics phase: the parents' path
states of its cuts to other ranks, path_r, its own world kinematics and
the distal bases' geometry), base_r (the phase of the parents' states: the
prefix's compositions, or, swept in its base's frame, the motion after the
state came), sweep_r (triangularization with the handles, the Gamma/Psi
blocks), back_r, gather_r (the cut joints' qdd shares). A message of b bytes
costs alpha + beta b (catena-bench-pingpong, pingpong-fit.csv) and nothing
else: sends do not block the sender, the ranks have a core each, messages
do not contend.

The evaluation, rank by rank (events in this order; a receive waits):
 1. (t = 0) the cut joints' q, v to the proximal rank (13 doubles).
 2. the state of each cut's parent (21 doubles) to the distal rank:
    hop     (before this work) a rank waits for its base's parent's state,
            forms its distal cuts' parents from it (path_r) and sends them,
            so the states travel the cut tree hop after hop; a rank swept in
            its base's frame (relative_pose_subchains > 0) runs the inertia
            half of its sweep (its kin_r) while it waits and forwards at
            once (O(1)), then base_r;
    prefix  (this work) every rank forms path_r at t = 0 and the partial
            states are composed by pointer jumping over the cuts between
            ranks: ceil(log2 D) rounds for a depth of D such cuts, each a
            message (from the rank holding the cut pointed to) and one
            composition (base_r / compositions); then one message to each
            distal rank.
 3. own kinematics (kin_r - path_r) and sweep_r.
 4. Gamma F_c = Psi, three ways:
    reduction (this branch's "Sparse LDLT" where the cuts between ranks
            join neighbours only, CutJoint_RankReduction.hpp) each rank
            forms its element (one merge's cost), then up a binary tree of
            ranks: at stride s = 1, 2, 4, ... rank r (a multiple of 2s)
            receives the element of rank r + s (158 doubles: every cut's
            block padded to 6 rows) and merges it (merge_ns: the same Eigen
            operations, measured), then the loads come down the same tree
            (12 doubles per message, 50 ns per level); no rank waits for
            any but its partners;
    direct  (Catena before this branch, and the tree systems, whose cuts
            between ranks do not form such a path) every rank sums all of Gamma and Psi
            (sum_doubles doubles) with one MPI_Allreduce and factors and
            solves the whole, redundantly: direct_solve_ns of one process
            with every subchain (scale-solve.csv). Allreduce of n bytes:
            ceil(log2 P) (alpha + n beta) for n <= 8 KiB (recursive doubling),
            2 ceil(log2 P) alpha + 2 n beta (P-1)/P above (Rabenseifner), from
            when the last rank enters;
    cg      Jacobi-CG on Gamma's distributed rows (not measured in parallel):
            one process's solve time / P plus, per iteration, 2 Allreduce of
            8 bytes and one halo exchange (alpha + 40 beta), plus 2 Allreduce
            to start; iterations along a trajectory from rest (scale-solve.csv).
 5. back_r, then gather_r; each proximal rank sends the parent's share of
    its cut joint's qdd (13 doubles) to the distal one, which ends when
    it has it. T = the last rank's end.

The speedup is T(uncut, one process) / T, the uncut recursion timed beside
every N_P's measurements (the median of those). The files may hold several
runs appended: every timing is then the median over the runs. The variants in scale-emulated.csv:
today (hop, direct: Catena before this branch), prefix_summed (prefix,
direct), branch (prefix, reduction where it applies, else direct: what this
branch runs), prefix_cg (prefix, cg) and branch_ideal (branch with alpha =
beta = 0). Writes scale-emulated.csv, scale-emulated.png (speedup
and efficiency) and scale-gantt.png (the critical path per rank, N = 4096
chain, N_P = 16, today and this branch).
"""
import csv
import math
import os
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "bench/results"


def rows(name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        sys.exit(f"emulate_scale.py: {path} is missing (run catena-bench-scale phases, bench/README.md)")
    with open(path) as f:
        return list(csv.DictReader(f))


fit = rows("pingpong-fit.csv")[0]
ALPHA, BETA = float(fit["alpha_ns"]), float(fit["beta_ns_per_byte"])
STATE, CUTSTATE = 21 * 8, 13 * 8

def medians(rs):
    """Several runs' rows of one key: the median of every timing (fields ending in _ns)."""
    out_ = dict(rs[0])
    for k in out_:
        if k.endswith("_ns"):
            v = sorted(float(r[k]) for r in rs)
            out_[k] = str(v[len(v) // 2])
    return out_


# the files may hold several runs (appended): per key, the median of each timing
runs = {}
for r in rows("scale-ranks.csv"):
    key = (r["system"], int(r["bodies"]), int(r["np"]), int(r["prefix"]))
    runs.setdefault(key, {}).setdefault(int(r["rank"]), []).append(r)
ranks = {k: {rank: medians(rs) for rank, rs in v.items()} for k, v in runs.items()}
cuts = {}
for r in rows("scale-cuts.csv"):
    key = (r["system"], int(r["bodies"]), int(r["np"]))
    cuts.setdefault(key, {})[int(r["cut"])] = r
solve_runs = {}
for r in rows("scale-solve.csv"):
    solve_runs.setdefault((r["system"], int(r["bodies"]), int(r["np"])), []).append(r)
solve = {k: medians(v) for k, v in solve_runs.items()}
# the uncut recursion, timed beside each N_P (in each run): the median over them
uncut_of = {}
for (s_, n_, p_), rs in solve_runs.items():
    uncut_of.setdefault((s_, n_), []).extend(float(r["uncut_ns"]) for r in rs)
uncut_of = {k: sorted(v)[len(v) // 2] for k, v in uncut_of.items()}


def lg(p):
    return math.ceil(math.log2(p)) if p > 1 else 0


def msg(nbytes, a, b):
    return a + b * nbytes


def allreduce(nbytes, p, a, b):
    if p == 1:
        return 0.0
    if nbytes <= 8192:
        return lg(p) * (a + b * nbytes)
    return 2 * lg(p) * a + 2 * b * nbytes * (p - 1) / p


def emulate(system, n, p, variant, solver, a, b):
    """Returns (T, per-rank list of (label, start, end) segments)."""
    # (one process: the same code either way; the prefix run's numbers)
    rk = ranks[(system, n, p, 1 if variant == "prefix" or p == 1 else 0)]
    sv = solve[(system, n, p)]
    segs = {r: [] for r in rk}
    if p == 1:
        r = rk[0]
        t = sum(float(r[k]) for k in ("kinematics_ns", "base_state_ns", "sweep_ns", "backsub_ns", "gather_ns"))
        segs[0].append(("kinematics + sweep + back-substitution", 0.0, t))
        return t, segs
    cs = cuts[(system, n, p)]
    cross = {c: x for c, x in cs.items() if int(x["proximal_rank"]) >= 0 and x["proximal_rank"] != x["distal_rank"]}
    f = lambda r, k: float(rk[r][k])  # noqa: E731
    arrival = {}  # cut -> time its parent's state reaches the distal rank
    ready = {}    # rank -> time its own kinematics can start
    if variant == "hop":
        # proximal first: a rank's base state comes from a rank nearer the ground
        order = sorted(cross, key=lambda c: depth(c, cross))
        sent = {}
        for c in order:
            prox = int(cross[c]["proximal_rank"])
            base = [c2 for c2 in cross if int(cross[c2]["distal_rank"]) == prox]
            recv = max([arrival[c2] for c2 in base], default=0.0)
            if int(rk[prox]["relative_pose_subchains"]) > 0:
                start = max(f(prox, "kinematics_ns"), recv)
                t_send = start + 50.0
                if prox not in sent:
                    segs[prox].append(("inertia half (base frame)", 0.0, f(prox, "kinematics_ns")))
                    if recv > f(prox, "kinematics_ns"):
                        segs[prox].append(("wait: parent's state", f(prox, "kinematics_ns"), recv))
            else:
                t_send = recv + f(prox, "path_ns")
                if prox not in sent:
                    if recv > 0:
                        segs[prox].append(("wait: parent's state", 0.0, recv))
                    segs[prox].append(("parents' path states", recv, t_send))
            sent[prox] = True
            arrival[c] = t_send + msg(STATE, a, b)
        for r in rk:
            base = [c for c in cross if int(cross[c]["distal_rank"]) == r]
            recv = max([arrival[c] for c in base], default=0.0)
            if int(rk[r]["relative_pose_subchains"]) > 0:
                start = max(f(r, "kinematics_ns"), recv)
                if r not in sent:
                    segs[r].append(("inertia half (base frame)", 0.0, f(r, "kinematics_ns")))
                    if recv > f(r, "kinematics_ns"):
                        segs[r].append(("wait: parent's state", f(r, "kinematics_ns"), recv))
                segs[r].append(("motion after the state (base frame)", start, start + f(r, "base_state_ns")))
                ready[r] = (start + f(r, "base_state_ns"), 0.0)
            else:
                if r not in sent:
                    if recv > 0:
                        segs[r].append(("wait: parent's state", 0.0, recv))
                    segs[r].append(("parents' path states", recv, recv + f(r, "path_ns")))
                ready[r] = (recv + f(r, "path_ns"), f(r, "kinematics_ns") - f(r, "path_ns"))
    else:
        # pointer jumping: every held cut's partial state from t = 0
        holder = {c: int(x["proximal_rank"]) for c, x in cross.items()}
        jump = {c: int(x["below_cut"]) for c, x in cross.items()}
        clock = {r: f(r, "path_ns") for r in rk}
        for r in rk:
            if f(r, "path_ns") > 0:
                segs[r].append(("parents' path states", 0.0, f(r, "path_ns")))
        steps_of = {r: 0 for r in rk}
        rounds = []
        while any(j >= 0 for j in jump.values()):
            rounds.append(dict(jump))
            for c, j in jump.items():
                if j >= 0:
                    steps_of[holder[c]] += 1
            jump = {c: (jump[j] if j >= 0 else -1) for c, j in jump.items()}
        compose = {r: (f(r, "base_state_ns") / steps_of[r] if steps_of[r] else 0.0) for r in rk}
        for jmp in rounds:
            posted = dict(clock)  # each rank sends this round's partial states when it has finished the last round
            for c in sorted(jmp):
                j = jmp[c]
                if j < 0:
                    continue
                h = holder[c]
                got = posted[holder[j]] + (msg(STATE, a, b) if holder[j] != h else 0.0)
                if got > clock[h]:
                    segs[h].append(("wait: prefix round", clock[h], got))
                clock[h] = max(clock[h], got) + compose[h]
                segs[h].append(("prefix composition", clock[h] - compose[h], clock[h]))
        for c in cross:
            arrival[c] = clock[holder[c]] + msg(STATE, a, b)
        for r in rk:
            base = [c for c in cross if int(cross[c]["distal_rank"]) == r]
            recv = max([arrival[c] for c in base], default=0.0)
            if recv > clock[r]:
                segs[r].append(("wait: parent's state", clock[r], recv))
            ready[r] = (max(clock[r], recv), f(r, "kinematics_ns") - f(r, "path_ns"))
    swept = {}
    for r in rk:
        t0, own = ready[r]
        segs[r].append(("own kinematics", t0, t0 + own))
        segs[r].append(("sweep + Gamma blocks", t0 + own, t0 + own + f(r, "sweep_ns")))
        swept[r] = t0 + own + f(r, "sweep_ns")
    last = max(swept.values())
    if solver == "reduction" and eligible(cross, p):
        # the elimination over the ranks (CutJoint_RankReduction.cpp): up a
        # binary tree of ranks, each level one element message and one merge,
        # then the loads down, one message per level
        merge = float(sv["merge_ns"])
        up_bytes, down_bytes = 8 * (2 + 12 * 12 + 12), 8 * 12  # every cut padded to 6 rows
        t = {r: swept.get(r, 0.0) + merge for r in range(p)}  # the rank's own element
        stride = 1
        levels = []
        while stride < p:
            for r in range(0, p, 2 * stride):
                if r + stride < p:
                    t[r] = max(t[r], t[r + stride] + msg(up_bytes, a, b)) + merge
            levels.append(stride)
            stride *= 2
        lam = {0: t[0]}
        for stride in reversed(levels):
            for r in range(0, p, 2 * stride):
                if r + stride < p:
                    lam[r] += 50.0
                    lam[r + stride] = lam[r] + msg(down_bytes, a, b)
        done = {}
        for r in rk:
            segs[r].append(("Gamma: elimination over the ranks", swept[r], lam[r]))
            t0 = lam[r]
            segs[r].append(("back-substitution", t0, t0 + f(r, "backsub_ns")))
            done[r] = t0 + f(r, "backsub_ns") + f(r, "gather_ns")
            segs[r].append(("cut joints' qdd shares", t0 + f(r, "backsub_ns"), done[r]))
        return finish(done, cross, segs, a, b)
    if solver in ("direct", "reduction"):
        solver = "direct"
        red = allreduce(8 * int(sv["sum_doubles"]), p, a, b)
        work = float(sv["direct_solve_ns"])
        label = "Allreduce of Gamma"
    else:
        it = float(sv["cg_iterations_per_solve"])
        red = (it + 1) * 2 * lg(p) * (a + 8 * b) + it * msg(40, a, b)
        work = float(sv["cg_solve_ns"]) / p
        label = "CG messages"
    done = {}
    for r in rk:
        if last > swept[r]:
            segs[r].append(("wait: slowest rank", swept[r], last))
        segs[r].append((label, last, last + red))
        segs[r].append(("Gamma solve (" + solver + ")", last + red, last + red + work))
        t = last + red + work
        segs[r].append(("back-substitution", t, t + f(r, "backsub_ns")))
        done[r] = t + f(r, "backsub_ns") + f(r, "gather_ns")
        segs[r].append(("cut joints' qdd shares", t + f(r, "backsub_ns"), done[r]))
    return finish(done, cross, segs, a, b)


def finish(done, cross, segs, a, b):
    """The parents' shares of the cut joints' qdd: the distal ranks end on them."""
    end = dict(done)
    for c, x in cross.items():
        prox, dist = int(x["proximal_rank"]), int(x["distal_rank"])
        got = done[prox] + msg(CUTSTATE, a, b)
        if got > end[dist]:
            segs[dist].append(("wait: parent's share", end[dist], got))
            end[dist] = got
    return max(end.values()), segs


def eligible(cross, p):
    """Whether the cuts between ranks join neighbours only, one per pair
    (CutJoint_RankReduction.hpp; the tree systems usually are not)."""
    pairs = set()
    for x in cross.values():
        lo, hi = sorted((int(x["proximal_rank"]), int(x["distal_rank"])))
        if hi != lo + 1 or lo in pairs:
            return False
        pairs.add(lo)
    return True


def depth(c, cross):
    d, x = 0, cross[c]
    prox = int(x["proximal_rank"])
    while True:
        below = [c2 for c2 in cross if int(cross[c2]["distal_rank"]) == prox]
        if not below:
            return d
        d += 1
        prox = int(cross[below[0]]["proximal_rank"])


keys = sorted({(s, n, p) for (s, n, p, _) in ranks if (s, n, p, 0) in ranks and (s, n, p, 1) in ranks and (s, n, p) in solve})
variants = [("today", "hop", "direct", ALPHA, BETA), ("prefix_summed", "prefix", "direct", ALPHA, BETA),
            ("branch", "prefix", "reduction", ALPHA, BETA), ("prefix_cg", "prefix", "cg", ALPHA, BETA),
            ("branch_ideal", "prefix", "reduction", 0.0, 0.0)]
table = {}
with open(os.path.join(out, "scale-emulated.csv"), "w", newline="") as fcsv:
    w = csv.writer(fcsv)
    w.writerow(["system", "bodies", "np", "cuts", "uncut_ns"] + [v[0] + "_ns" for v in variants] +
               [v[0] + "_speedup" for v in variants] + ["alpha_ns", "beta_ns_per_byte"])
    for key in keys:
        s, n, p = key
        sv = solve[key]
        uncut = uncut_of[(s, n)]
        ts = []
        for name, how, solver, a, b in variants:
            if solver == "cg" and (p == 1 or float(sv["cg_solve_ns"]) == 0.0):
                ts.append(float("nan") if p > 1 else emulate(s, n, p, how, "direct", a, b)[0])
                continue
            ts.append(emulate(s, n, p, how, solver, a, b)[0])
        table[key] = (uncut, ts)
        w.writerow([s, n, p, sv["cuts"], round(uncut)] + [round(t) if t == t else "" for t in ts] +
                   [f"{uncut / t:.3f}" if t == t else "" for t in ts] + [ALPHA, BETA])
print("emulated scale-out in", os.path.join(out, "scale-emulated.csv"), f"(alpha {ALPHA} ns, beta {BETA} ns/byte)")
for key in keys:
    uncut, ts = table[key]
    print(f"{key[0]:5s} {key[1]:6d} N_P {key[2]:3d}: uncut {uncut / 1e3:8.1f} us; " +
          ", ".join(f"{v[0]} {t / 1e3:7.1f} us ({uncut / t:5.2f}x)" for v, t in zip(variants, ts) if t == t))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

measured = []
for name in ("scale-out.csv",):
    path = os.path.join(out, name)
    if os.path.exists(path):
        with open(path) as fm:
            measured += list(csv.DictReader(fm))
systems = sorted({(k[0], k[1]) for k in keys})
fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
colors = {}
for s, n in systems:
    ps = sorted(p for (s2, n2, p) in keys if (s2, n2) == (s, n))
    for i, (name, style) in enumerate((("today", ":"), ("branch", "-"))):
        idx = [v[0] for v in variants].index(name)
        sp = [table[(s, n, p)][0] / table[(s, n, p)][1][idx] for p in ps]
        lbl = f"{s} {n}: {'today' if name == 'today' else 'this branch'}"
        line, = ax[0].plot(ps, sp, style, marker="o", ms=3,
                           color=colors.get((s, n)), label=lbl)
        colors[(s, n)] = line.get_color()
        ax[1].plot(ps, [x / p for x, p in zip(sp, ps)], style, marker="o", ms=3, color=line.get_color())
    mine = [m for m in measured if m.get("system", "chain") == s and int(m["bodies"]) == n]
    if mine:
        mp = sorted({int(m["ranks"]) for m in mine})
        med = []
        for p in mp:
            v = sorted(float(m["speedup"]) for m in mine if int(m["ranks"]) == p)
            med.append(v[len(v) // 2])
        ax[0].plot(mp, med, "s", ms=8, mfc="none", color=colors[(s, n)], label=f"{s} {n}: measured (MPI)")
        ax[1].plot(mp, [x / p for x, p in zip(med, mp)], "s", ms=8, mfc="none", color=colors[(s, n)])
ax[0].plot([1, 64], [1, 64], "k-", lw=0.5, alpha=0.4)
for a_ in ax:
    a_.set_xscale("log", base=2)
    a_.set_xlabel("ranks N_P")
    a_.grid(True, which="both", alpha=0.3)
ax[0].set_yscale("log", base=2)
ax[0].set_ylabel("speedup over the uncut chain on one process")
ax[0].set_title(f"emulated (alpha = {ALPHA:.0f} ns, beta = {BETA:.3f} ns/B); squares: measured")
ax[1].set_ylabel("efficiency (speedup / N_P)")
ax[1].set_ylim(0, 1.6)
ax[0].legend(fontsize=6.5, ncol=2)
fig.tight_layout()
fig.savefig(os.path.join(out, "scale-emulated.png"), dpi=120)

gkey = ("chain", 4096, 16)
if gkey in solve and (gkey + (0,)) in ranks and (gkey + (1,)) in ranks:
    palette = {"wait": "#dddddd", "parents' path states": "#ff7f0e", "prefix composition": "#d62728",
               "inertia half (base frame)": "#9467bd", "motion after the state (base frame)": "#c5b0d5",
               "own kinematics": "#1f77b4", "sweep + Gamma blocks": "#2ca02c", "Allreduce of Gamma": "#8c564b",
               "Gamma solve (direct)": "#e377c2", "Gamma: elimination over the ranks": "#e377c2",
               "back-substitution": "#17becf", "cut joints' qdd shares": "#bcbd22"}
    fig, axes = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
    used = {}
    for axg, (name, how, solver) in zip(axes, (("today: states hop by hop, Gamma summed on every rank", "hop", "direct"),
                                               ("this branch: parallel prefix, elimination over the ranks", "prefix",
                                                "reduction"))):
        T, segs = emulate("chain", 4096, 16, how, solver, ALPHA, BETA)
        for r, ss in segs.items():
            for label, t0, t1 in ss:
                if t1 <= t0:
                    continue
                c = palette["wait"] if label.startswith("wait") else palette.get(label, "#7f7f7f")
                key = "wait" if label.startswith("wait") else label
                h = axg.barh(r, (t1 - t0) / 1e3, left=t0 / 1e3, color=c, edgecolor="none", height=0.8)
                used.setdefault(key, h)
        axg.axvline(T / 1e3, color="k", lw=0.8)
        axg.set_ylabel("rank")
        axg.invert_yaxis()
        uncut = uncut_of[("chain", 4096)]
        axg.set_title(f"{name}: {T / 1e3:.1f} us, {uncut / T:.2f}x the uncut chain ({uncut / 1e3:.0f} us)")
    axes[-1].set_xlabel("µs from the start of the evaluation")
    fig.legend(used.values(), used.keys(), fontsize=7.5, ncol=5, loc="lower center")
    fig.suptitle("critical path, 4096-body chain on 16 ranks (emulated from one-process phases; measured alpha, beta)")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(os.path.join(out, "scale-gantt.png"), dpi=120)
