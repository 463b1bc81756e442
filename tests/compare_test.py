#!/usr/bin/env python3
"""End-to-end tests of `catena compare` (solver comparisons on one trajectory).

usage: compare_test.py CATENA_EXECUTABLE SOURCE_DIR [MPIEXEC]

Without MPIEXEC (the serial checks): a small deck with hand-written configurations and a sweep;
the CSV rows, direct solves exact, iterative ones within their tolerance
bound, a failing configuration reported but not fatal, bad parameters named
with their deck path. With MPIEXEC (only these): the same deck on 2 ranks agrees with one
rank, and a configuration with one subchain is skipped. Prints
'N passed, N failed'.
"""
import csv
import os
import subprocess
import sys
import tempfile

CATENA, SRC = sys.argv[1], sys.argv[2]
MPIEXEC = sys.argv[3] if len(sys.argv) > 3 else None
TMP = tempfile.mkdtemp(prefix="catena-compare-")
passed = failed = 0

TOL = 1e-10  # Convergence Tolerance of the iterative configurations
# |Psi - Gamma F_c| <= TOL |Psi| bounds the relative error of F_c by cond(Gamma) TOL,
# and q-double-dot inherits it through M^-1 C^T; cond(Gamma) of this 16-body chain,
# fully cut, is below 400 (Belos' CG estimate along the trajectory), so:
QDD_BOUND = 1e3 * TOL


def check(name, cond, detail=""):
    global passed, failed
    passed, failed = (passed + 1, failed) if cond else (passed, failed + 1)
    print(("PASS " if cond else "FAIL ") + name + ("" if cond else f" {detail}"))


def run(*args, np_=None, timeout=300):
    cmd = [CATENA, *args]
    if np_:
        cmd = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", str(np_)] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def write_deck(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def read_csv(path):
    with open(path, newline="") as f:
        return {r["configuration"]: r for r in csv.DictReader(f)}


def solver(type_, hold=None, max_its=None, extra=""):
    lines = [f'<Parameter name="Solver Type" type="string" value="{type_}"/>']
    if hold is not None:
        lines.append(f'<Parameter name="Hold Order" type="int" value="{hold}"/>')
    if type_ != "Direct":
        lines.append(f'<Parameter name="Convergence Tolerance" type="double" value="{TOL}"/>')
    if max_its is not None:
        lines.append(f'<Parameter name="Maximum Iterations" type="int" value="{max_its}"/>')
    return '<ParameterList name="Linear Solver">' + "".join(lines) + extra + "</ParameterList>"


def preconditioner(type_, relaxation=None):
    extra = f'<Parameter name="relaxation: type" type="string" value="{relaxation}"/>' if relaxation else ""
    return f'<ParameterList name="Preconditioner"><Parameter name="Type" type="string" value="{type_}"/>{extra}</ParameterList>'


def cuts(method, subchains=None):
    extra = f'<Parameter name="Subchains" type="int" value="{subchains}"/>' if subchains else ""
    return f'<ParameterList name="Cut Joints"><Parameter name="Method" type="string" value="{method}"/>{extra}</ParameterList>'


def configuration(name, *lists):
    return f'<ParameterList name="{name}">' + "".join(lists) + "</ParameterList>"


CONFIGURATIONS = [
    configuration("direct-all", solver("Direct"), cuts("All")),
    configuration("direct-deck", solver("Direct")),  # the deck's cut set: 4 balanced subchains
    configuration("cg-jacobi-all", solver("Pseudo Block CG", hold=1), preconditioner("RELAXATION", "Jacobi"), cuts("All")),
    configuration("gmres-ilut-deck", solver("GMRES", hold=2), preconditioner("ILUT")),
    configuration("capped", solver("Pseudo Block CG", hold=0, max_its=1), preconditioner("RELAXATION"), cuts("All")),
]
SWEEP = """
    <ParameterList name="Sweep">
      <Parameter name="Solver Types" type="Array(string)" value="{Pseudo Block CG, Direct}"/>
      <Parameter name="Preconditioner Types" type="Array(string)" value="{Jacobi}"/>
      <Parameter name="Hold Orders" type="Array(int)" value="{0, 2}"/>
      <Parameter name="Cut Methods" type="Array(string)" value="{All, Balanced}"/>
      <ParameterList name="Linear Solver">
        <Parameter name="Convergence Tolerance" type="double" value="%g"/>
      </ParameterList>
    </ParameterList>""" % TOL
SWEEP_NAMES = ["Pseudo Block CG/Jacobi/h0/All", "Pseudo Block CG/Jacobi/h2/All", "Direct/All",
               "Pseudo Block CG/Jacobi/h0/Balanced", "Pseudo Block CG/Jacobi/h2/Balanced", "Direct/Balanced"]


def deck_text(configurations=CONFIGURATIONS, sweep=SWEEP, extra=""):
    return f"""
<ParameterList name="Catena">
  <ParameterList name="Model">
    <ParameterList name="Generators">
      <ParameterList name="link">
        <Parameter name="Kind" type="string" value="Chain"/>
        <Parameter name="Bodies" type="int" value="16"/>
        <Parameter name="Axis Pattern" type="string" value="Random"/>
        <Parameter name="Seed" type="int" value="3"/>
        <Parameter name="Initial Position" type="Array(double)" value="{{0.3}}"/>
        <Parameter name="Initial Position Pattern" type="string" value="Random"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="0.2"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="File" type="string" value="{TMP}/small.h5"/>
  </ParameterList>
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="Balanced"/>
    <Parameter name="Subchains" type="int" value="4"/>
  </ParameterList>
  <ParameterList name="Compare">
    {extra}
    <ParameterList name="Configurations">{"".join(configurations)}</ParameterList>
    {sweep}
  </ParameterList>
</ParameterList>
"""


def serial_checks():
    deck = write_deck("small.xml", deck_text())
    out = os.path.join(TMP, "table.csv")
    r = run("compare", deck, "--out", out, "--quiet")
    check("compare runs and exits 0 despite a failing configuration", r.returncode == 0, r.stderr[-600:])
    check("compare writes the CSV at --out", os.path.exists(out))
    rows = read_csv(out) if os.path.exists(out) else {}
    names = ["direct-all", "direct-deck", "cg-jacobi-all", "gmres-ilut-deck", "capped"] + SWEEP_NAMES
    with open(out) as f:
        order = [row["configuration"] for row in csv.DictReader(f)] if os.path.exists(out) else []
    check("one CSV row per configuration, explicit ones then the sweep's, in order", order == names, order)
    check("the table on stdout names every configuration", all(n in r.stdout for n in names), r.stdout[-800:])
    png = os.path.join(TMP, "table.png")
    check("the plot lies next to the CSV", os.path.exists(png) and os.path.getsize(png) > 10000)

    if len(rows) == len(names):
        ok = {n: rows[n] for n in names if n != "capped"}
        check("every configuration but the capped one is ok", all(v["status"] == "ok" for v in ok.values()),
              {n: v["status"] + " " + v["message"] for n, v in ok.items()})
        evals = {v["evaluations"] for v in ok.values()}
        check("all configurations evaluate the same trajectory", len(evals) == 1 and int(evals.pop()) > 20)
        check("Gamma rows: 16 cuts x 5 for All, 3 x 5 for 4 balanced subchains",
              rows["direct-all"]["gamma_rows"] == "80" and rows["direct-deck"]["gamma_rows"] == "15"
              and rows["direct-all"]["subchains"] == "16" and rows["direct-deck"]["subchains"] == "4")
        # the reference is the direct solve on the deck's cut set: the same
        # computation gives the same bits, another cut set agrees to rounding
        for n in ("direct-deck", "Direct/Balanced"):
            check(f"{n}: the reference's own method has zero qdd error", float(rows[n]["max_qdd_error"]) == 0.0, rows[n])
        for n in ("direct-all", "Direct/All"):
            e = float(rows[n]["max_qdd_error"])
            check(f"{n}: a direct solve on another cut set agrees to rounding (qdd error {e:.1e})", e < 1e-12)
        for n in ("direct-all", "direct-deck", "Direct/All", "Direct/Balanced"):
            check(f"{n}: no iterations", float(rows[n]["max_iterations"]) == 0)
        for n in ("cg-jacobi-all", "gmres-ilut-deck") + tuple(s for s in SWEEP_NAMES if "CG" in s):
            e, res = float(rows[n]["max_qdd_error"]), float(rows[n]["max_relative_residual"])
            check(f"{n}: qdd error {e:.1e} within the tolerance bound {QDD_BOUND:g}", e < QDD_BOUND)
            check(f"{n}: residual {res:.1e} within 10 x the tolerance", res <= 10 * TOL)
            check(f"{n}: iterates", float(rows[n]["mean_iterations"]) > 0 and float(rows[n]["mean_solve_time_s"]) > 0)
        # a warm start from a second-order hold saves iterations over a zero-order one along a smooth trajectory
        for c in ("All", "Balanced"):
            h0 = float(rows[f"Pseudo Block CG/Jacobi/h0/{c}"]["mean_iterations"])
            h2 = float(rows[f"Pseudo Block CG/Jacobi/h2/{c}"]["mean_iterations"])
            check(f"{c}: hold order 2 needs fewer iterations than 0 ({h2:.2f} < {h0:.2f})", h2 < h0)
        cap = rows["capped"]
        check("Maximum Iterations = 1: reported as failed, with why",
              cap["status"] == "failed" and "did not converge" in cap["message"] and "evaluation 1 " in cap["message"],
              cap)
        check("the failure is in the printed table", "capped FAILED" in r.stdout, r.stdout[-800:])
        check("hold order column empty for direct solves", rows["direct-all"]["hold_order"] == ""
              and rows["cg-jacobi-all"]["hold_order"] == "1")

    # default paths: next to the results file (Output/File), plot off by --no-plot
    r = run("compare", deck, "--quiet", "--no-plot")
    check("default CSV next to the results file", r.returncode == 0 and os.path.exists(os.path.join(TMP, "small-compare.csv"))
          and not os.path.exists(os.path.join(TMP, "small-compare.png")), r.stderr[-300:])

    # the recursion as the reference: every direct solve agrees with it to rounding
    rdeck = write_deck("recursive.xml", deck_text(CONFIGURATIONS[:3], "",
                                                  '<Parameter name="Reference" type="string" value="Recursive"/>'))
    r = run("compare", rdeck, "--out", os.path.join(TMP, "recursive.csv"), "--no-plot", "--quiet")
    rr = read_csv(os.path.join(TMP, "recursive.csv")) if r.returncode == 0 else {}
    check("Reference = Recursive: integrated with the recursion", "the uncut O(n) recursion" in r.stdout, r.stdout[:400])
    check("Reference = Recursive: direct solves agree to rounding",
          len(rr) == 3 and all(float(rr[n]["max_qdd_error"]) < 1e-12 for n in ("direct-all", "direct-deck")), rr)

    # a progress line on stderr (Progress Interval 0 would silence it)
    fast = write_deck("progress.xml", deck_text(extra="").replace(
        '<ParameterList name="Output">', '<ParameterList name="Output"><Parameter name="Progress Interval" type="double" value="1e-9"/>'))
    r = run("compare", fast, "--out", os.path.join(TMP, "progress.csv"), "--no-plot")
    check("progress lines on stderr", r.returncode == 0 and "catena compare: reference: t =" in r.stderr
          and "[3/11] cg-jacobi-all" in r.stderr, r.stderr[-300:])


    def one_line_error(r):
        lines = r.stderr.strip().splitlines()
        return r.returncode == 1 and len(lines) == 1, lines[-1] if lines else ""


    # bad input: one line with the file, the deck path and what was expected
    cases = [
        ("misspelled list in a configuration",
         [configuration("cg", solver("Pseudo Block CG"), '<ParameterList name="Cut Joint"/>')], SWEEP,
         ["bad1.xml", "Catena/Compare/Configurations/cg", "'Cut Joint'", "did you mean 'Cut Joints'"]),
        ("misspelled sweep parameter",
         CONFIGURATIONS[:1], SWEEP.replace('"Hold Orders"', '"Hold Ordrs"'),
         ["bad2.xml", "Catena/Compare/Sweep", "'Hold Ordrs'", "did you mean 'Hold Orders'"]),
        ("misspelled Belos parameter in a configuration",
         [configuration("gm", solver("GMRES", extra='<Parameter name="Num Blcks" type="int" value="5"/>'))], "",
         ["bad3.xml", "Catena/Compare/Configurations/gm", "'Num Blcks'"]),
        ("bad cut method in the sweep",
         CONFIGURATIONS[:1], SWEEP.replace("{All, Balanced}", "{All, Balancd}"),
         ["bad4.xml", "Catena/Compare/Sweep/Cut Joints", "'Balancd'", "'Balanced'"]),
        ("bad hold order in a configuration",
         [configuration("h", solver("Pseudo Block CG", hold=3))], "",
         ["bad5.xml", "Catena/Compare/Configurations/h/Linear Solver", "'Hold Order' must be 0, 1 or 2"]),
        ("unknown Ifpack2 preconditioner in a configuration",
         [configuration("p", solver("Pseudo Block CG"), preconditioner("ILUTT"))], "",
         ["bad6.xml", "Catena/Compare/Configurations/p", "'ILUTT'"]),
        ("no configurations", [], "", ["bad7.xml", "Catena/Compare", "no solver configurations"]),
    ]
    for i, (what, configs, sweep, needles) in enumerate(cases, 1):
        bad = write_deck(f"bad{i}.xml", deck_text(configs, sweep))
        r = run("compare", bad, "--out", os.path.join(TMP, f"bad{i}.csv"), "--no-plot")
        one, line = one_line_error(r)
        check(f"{what}: one line naming {needles[1:]}", one and all(n in line for n in needles), r.stderr[-500:])


def closed_loop_checks():
    # a closed-loop deck: the reference is the hybrid direct solve (the uncut
    # recursion ignores the loop), so a direct configuration is exact and CG
    # lands within its tolerance bound; 'Reference' = 'Recursive' is refused
    with open(os.path.join(SRC, "input-decks", "spatial-closed-chain.xml")) as f:
        text = f.read().replace('<Parameter name="Final Time" type="double" value="10.0"/>',
                                '<Parameter name="Final Time" type="double" value="0.2"/>')
    compare = "\n".join([
        '  <ParameterList name="Compare">', '    <ParameterList name="Configurations">',
        configuration("direct-all", solver("Direct"), cuts("All")),
        configuration("cg-all", solver("Pseudo Block CG"), preconditioner("RELAXATION", "Jacobi"), cuts("All")),
        "    </ParameterList>", "  </ParameterList>"])
    at = text.rstrip().rfind("</ParameterList>")
    loop_deck = write_deck("loops.xml", text[:at] + compare + "\n</ParameterList>\n")
    out = os.path.join(TMP, "loops.csv")
    r = run("compare", loop_deck, "--out", out, "--no-plot")
    check("closed-loop deck: compare runs", r.returncode == 0, r.stderr[-500:])
    if r.returncode == 0:
        rows = read_csv(out)
        e_direct, e_cg = float(rows["direct-all"]["max_qdd_error"]), float(rows["cg-all"]["max_qdd_error"])
        check(f"closed loop: direct configuration exact ({e_direct:.1e})", e_direct < 1e-12)
        check(f"closed loop: CG within its bound ({e_cg:.1e})", e_cg < QDD_BOUND)
    recursive = write_deck("loops-recursive.xml", text[:at] + compare.replace(
        '  <ParameterList name="Compare">',
        '  <ParameterList name="Compare">\n    <Parameter name="Reference" type="string" value="Recursive"/>') +
        "\n</ParameterList>\n")
    r = run("compare", recursive, "--out", os.path.join(TMP, "loops-recursive.csv"), "--no-plot")
    lines = r.stderr.strip().splitlines()
    one, line = r.returncode == 1 and len(lines) == 1, lines[-1] if lines else ""
    check("closed loop: 'Reference' = 'Recursive' refused in one line",
          one and "loop-closing joints" in line and "Catena/Compare" in line, r.stderr[-500:])


def mpi_checks():
    # two ranks: the same numbers as one rank (to the solver tolerance), one
    # table, and a configuration with one subchain skipped
    configs = CONFIGURATIONS[:4] + [configuration("direct-one-subchain", solver("Direct"), cuts("Balanced", 1))]
    mdeck = write_deck("mpi.xml", deck_text(configs, ""))
    one_csv, two_csv = os.path.join(TMP, "np1.csv"), os.path.join(TMP, "np2.csv")
    r1 = run("compare", mdeck, "--out", one_csv, "--quiet", "--no-plot")
    r2 = run("compare", mdeck, "--out", two_csv, "--quiet", "--no-plot", np_=2)
    check("compare on 2 ranks", r1.returncode == 0 and r2.returncode == 0, r2.stderr[-600:])
    if r2.returncode == 0:
        check("one table from 2 ranks", r2.stdout.count("configuration ") == 1, r2.stdout)
        a, b = read_csv(one_csv), read_csv(two_csv)
        skip = b["direct-one-subchain"]
        check("one subchain on 2 ranks: skipped with why",
              skip["status"] == "skipped" and "1 subchain for 2 ranks" in skip["message"], skip)
        check("one subchain on 1 rank: ok", a["direct-one-subchain"]["status"] == "ok")
        for n in ("direct-all", "direct-deck", "cg-jacobi-all", "gmres-ilut-deck"):
            ea, eb = float(a[n]["max_qdd_error"]), float(b[n]["max_qdd_error"])
            bound = 1e-12 if n.startswith("direct") else QDD_BOUND
            check(f"{n} on 2 ranks: ok, qdd error {eb:.1e} within {bound:g}",
                  b[n]["status"] == "ok" and eb < bound and a[n]["evaluations"] == b[n]["evaluations"], (ea, eb))


if MPIEXEC:
    mpi_checks()
else:
    serial_checks()
    closed_loop_checks()

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
