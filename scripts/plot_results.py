#!/usr/bin/python3
"""Plot a Catena results file (HDF5, written by catena::results::ResultsWriter).

usage: plot_results.py RESULTS.h5 [-o OUT.png] [--coords j1.q0,j2.q0 | --max-coords N]

Writes one PNG with panels:
  * kinetic, potential and total energy against time
  * for a conservative model (/model energy_balance), the relative drift of the
    total energy, (E(t) - E(0)) / |E(0)|, an integration error; for a damped or
    driven one, the energy change E(t) - E(0), the work of its dampers and
    loads, labelled with what does the work
  * the selected coordinates q against time (by name from /model/coordinate_names;
    default the first --max-coords of them), one panel per unit: angles [rad],
    lengths [m], quaternion components
  * the largest loop-joint position and velocity violations, for models with loops
  * solver/iterations, when the file has that series and a solve iterated
    (a direct solve takes none)

Files of runs that were killed or are still running are read too (HDF5 SWMR
read; only the rows_written rows that every series holds are used).

Exit status: 0 on success, 2 for a missing or unreadable file, a missing series
or an unknown coordinate name.

Needs Debian's python3-h5py and python3-matplotlib (hence /usr/bin/python3).
"""
import argparse
import os
import sys


def fail(msg):
    print(f"plot_results.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


try:
    import h5py
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
except ImportError as e:  # e.g. a python3 without the Debian packages
    fail(f"{e}; install python3-h5py and python3-matplotlib and run with /usr/bin/python3")

MAX_POINTS = 200_000  # plot at most this many points per curve (evenly strided)


def open_results(path):
    if not os.path.exists(path):
        fail(f"results file '{path}' does not exist")
    if not h5py.is_hdf5(path):
        fail(f"'{path}' is not an HDF5 file")
    try:
        return h5py.File(path, "r"), False
    except OSError as plain_error:
        # still marked open for writing: a killed or running SWMR writer
        try:
            return h5py.File(path, "r", swmr=True, libver="latest"), True
        except OSError:
            fail(f"cannot open '{path}': {plain_error}")


def decode(s):
    return s.decode("utf-8") if isinstance(s, bytes) else str(s)


def attr_str(obj, name, default=""):
    return decode(obj.attrs[name]) if name in obj.attrs else default


class Results:
    def __init__(self, path):
        self.path = path
        self.f, self.marked_writing = open_results(path)
        self.rows = None
        if "rows_written" in self.f.attrs:
            self.rows = int(self.f.attrs["rows_written"])
        self.status = attr_str(self.f, "status", "unknown")

    def has(self, name):
        return name in self.f and isinstance(self.f[name], h5py.Dataset)

    def series(self, name):
        """rows x width array (1-D for a 1-D dataset), limited to rows_written."""
        if not self.has(name):
            fail(f"'{self.path}' has no series '{name}'")
        d = self.f[name]
        n = d.shape[0] if self.rows is None else min(self.rows, d.shape[0])
        return np.asarray(d[:n], dtype=float)

    def units(self, name):
        return attr_str(self.f[name], "units") if self.has(name) else ""

    def strings(self, name):
        if not self.has(name):
            fail(f"'{self.path}' has no dataset '{name}'")
        return [decode(s) for s in self.f[name][()]]


# the unit of each coordinate of a joint type, in order
COORD_UNITS = {
    "Revolute": ["rad"], "Prismatic": ["m"], "Cylindrical": ["rad", "m"], "Universal": ["rad", "rad"],
    "Spherical": ["quaternion"] * 4, "Planar": ["m", "m", "rad"], "Free": ["m"] * 3 + ["quaternion"] * 4,
    "Weld": [],
}
GROUP_LABEL = {"rad": "angles [rad]", "m": "lengths [m]", "quaternion": "quaternion components"}


def coordinate_groups(r, names, cols):
    """The selected coordinate columns grouped by unit: [(unit, [col, ...]), ...]."""
    units = [""] * len(names)
    if r.has("model/joint_types") and r.has("model/q_adr") and r.has("model/q_num"):
        types = r.strings("model/joint_types")
        adr = np.asarray(r.f["model/q_adr"][()], dtype=int)
        num = np.asarray(r.f["model/q_num"][()], dtype=int)
        for jt, a, m in zip(types, adr, num):
            for i, u in enumerate(COORD_UNITS.get(jt, [""] * m)[:m]):
                if a + i < len(units):
                    units[a + i] = u
    order = []
    for c in cols:
        if units[c] not in order:
            order.append(units[c])
    order.sort(key=lambda u: ["rad", "m", "quaternion", ""].index(u) if u in ("rad", "m", "quaternion", "") else 9)
    return [(u, [c for c in cols if units[c] == u]) for u in order]


def stride_for(n):
    return max(1, -(-n // MAX_POINTS))


def label(text, units):
    return f"{text} [{units}]" if units else text


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results file (.h5)")
    ap.add_argument("-o", "--output", help="PNG to write (default: RESULTS with .png)")
    sel = ap.add_mutually_exclusive_group()
    sel.add_argument("--coords", help="comma-separated coordinate names, e.g. j1.q0,j2.q0")
    sel.add_argument("--max-coords", type=int, default=6,
                     help="plot the first N coordinates (default 6)")
    args = ap.parse_args(argv)

    r = Results(args.results)
    out = args.output or os.path.splitext(args.results)[0] + ".png"

    t = r.series("time").reshape(-1)
    energies = {}
    for part in ("kinetic", "potential", "total"):
        name = f"energy/{part}"
        if r.has(name):
            energies[part] = r.series(name).reshape(-1)
    if "total" not in energies:
        fail(f"'{args.results}' has no series 'energy/total'")

    q = r.series("q")
    if q.ndim == 1:
        q = q.reshape(-1, 1)
    names = r.strings("model/coordinate_names")
    if len(names) != q.shape[1]:
        fail(f"/model/coordinate_names has {len(names)} names but q has {q.shape[1]} columns")
    if args.coords:
        wanted = [c.strip() for c in args.coords.split(",") if c.strip()]
        unknown = [c for c in wanted if c not in names]
        if unknown:
            fail(f"unknown coordinate(s) {', '.join(unknown)}; the file has: {', '.join(names)}")
        cols = [names.index(c) for c in wanted]
    else:
        if args.max_coords < 0:
            fail("--max-coords must not be negative")
        cols = list(range(min(args.max_coords, len(names))))

    groups = coordinate_groups(r, names, cols)
    has_loops = r.has("constraints/position_violation")
    has_iter = False
    if r.has("solver/iterations"):
        it = r.series("solver/iterations").reshape(-1)
        # a direct solve takes no iterations: the panel would carry nothing
        has_iter = bool(np.isfinite(it).any() and np.nanmax(np.abs(it)) > 0)
    npanel = 2 + max(len(groups), 1) + (1 if has_loops else 0) + (1 if has_iter else 0)
    fig, axes = plt.subplots(npanel, 1, figsize=(10, 2.4 * npanel + 0.8), sharex=True,
                             constrained_layout=True)
    n = len(t)
    s = stride_for(n)
    ts = t[::s]

    # energies
    ax = axes[0]
    eunits = r.units("energy/total") or "J"
    styles = {"total": dict(color="k", lw=1.6), "kinetic": dict(color="tab:red", lw=1.0),
              "potential": dict(color="tab:blue", lw=1.0)}
    for part in ("total", "kinetic", "potential"):
        if part in energies:
            ax.plot(ts, energies[part][::s], label=part, **styles[part])
    panels = ["energies"]
    ax.set_ylabel(label("energy", eunits))
    ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize="small", ncol=3,
              frameon=False, borderaxespad=0.1)
    ax.grid(True, alpha=0.3)

    # the total energy: a conservative model's drift (an error) or a damped or
    # driven one's energy change (the work of its dampers and loads)
    ax = axes[1]
    balance = attr_str(r.f["model"], "energy_balance") if "model" in r.f else ""
    E = energies["total"]
    finite = np.isfinite(E)
    if finite.any():
        e0 = E[np.argmax(finite)]
        if balance.startswith("not conservative"):
            change = E - e0
            ax.plot(ts, change[::s], color="tab:orange", lw=1.0)
            ax.set_ylabel(label("E - E(0)", eunits))
            panels.append("energy change")
            ax.set_title(f"energy change (the work of dampers and applied loads, not an error): "
                         f"{balance[len('not conservative: '):]}", fontsize="small", loc="left")
            ax.set_title(f"E(end) - E(0) = {np.nanmax(change[finite][-1:]):.4g} {eunits}", fontsize="small", loc="right")
        else:
            # |E0| is a poor scale when the total is near zero: use the energy swing then
            scale = abs(e0)
            swing = max((np.nanmax(np.abs(v)) if np.isfinite(v).any() else 0.0) for v in energies.values())
            basis = "|E(0)|"
            if scale < 1e-6 * swing or scale == 0.0:
                scale, basis = (swing if swing > 0 else 1.0), "max |E|"
            drift = (E - e0) / scale
            ax.plot(ts, drift[::s], color="tab:purple", lw=1.0)
            worst = np.nanmax(np.abs(drift))
            what = ("energy drift (a conservative model: the integration error)" if balance == "conservative"
                    else "relative energy change")
            ax.set_title(what, fontsize="small", loc="left")
            panels.append("energy drift" if balance == "conservative" else "relative energy change")
            ax.set_title(f"max |drift| = {worst:.3g}", fontsize="small", loc="right")
            ax.set_ylabel(f"(E - E(0)) / {basis}")
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    else:
        ax.text(0.5, 0.5, "no finite total energy", transform=ax.transAxes, ha="center")
    ax.grid(True, alpha=0.3)

    # coordinates, one panel per unit
    panel = 2
    for unit, members in groups or [("", [])]:
        ax = axes[panel]
        panel += 1
        for c in members:
            ax.plot(ts, q[::s, c], lw=1.0, label=names[c])
        ax.set_ylabel(GROUP_LABEL.get(unit, label("q", unit)))
        panels.append(GROUP_LABEL.get(unit, label("q", unit)))
        if members:
            ax.legend(loc="best", fontsize="small", ncol=min(len(members), 4))
        ax.grid(True, alpha=0.3)
    if not args.coords and len(names) > len(cols):
        axes[2].set_title(f"first {len(cols)} of {len(names)} coordinates (--coords to choose)",
                          fontsize="small", loc="right")

    if has_loops:
        ax = axes[panel]
        panel += 1
        for name, color, text in (("constraints/position_violation", "tab:red", "position"),
                                  ("constraints/velocity_violation", "tab:blue", "velocity")):
            if r.has(name):
                y = np.abs(r.series(name).reshape(-1))
                ax.semilogy(ts, np.maximum(y[::s], 1e-300), color=color, lw=1.0,
                            label=label(text, r.units(name)))
        ax.set_ylabel("loop violation")
        panels.append("loop violations")
        ax.set_title("largest loop-joint violation", fontsize="small", loc="left")
        ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize="small", ncol=2,
                  frameon=False, borderaxespad=0.1)
        ax.grid(True, alpha=0.3, which="both")

    if has_iter:
        ax = axes[panel]
        if n > 500:  # dense integer data: faint raw steps and a moving mean
            ax.plot(ts, it[::s], drawstyle="steps-post", color="tab:green", lw=0.6, alpha=0.3,
                    label="per row")
            w = max(2, n // 100)
            ok = np.isfinite(it)
            csum = np.concatenate([[0.0], np.cumsum(np.where(ok, it, 0.0))])
            cnt = np.concatenate([[0], np.cumsum(ok)])
            lo = np.maximum(np.arange(n) - w + 1, 0)
            k = cnt[1:] - cnt[lo]
            with np.errstate(invalid="ignore", divide="ignore"):
                mean = (csum[1:] - csum[lo]) / k
            ax.plot(ts, mean[::s], color="darkgreen", lw=1.4, label=f"mean over {w} rows")
            ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize="small", ncol=2,
                      frameon=False, borderaxespad=0.1)
        else:
            ax.plot(ts, it[::s], drawstyle="steps-post", color="tab:green", lw=1.0)
        ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.set_ylabel("solver iterations")
        panels.append("solver iterations")
        ax.grid(True, alpha=0.3)

    axes[-1].set_xlabel(label("time", r.units("time") or "s"))
    title = os.path.basename(args.results)
    deck = attr_str(r.f["model"], "deck_path") if "model" in r.f else ""
    if deck:
        title += f"  (deck {deck})"
    status = r.status
    if status != "complete":
        status += ", incomplete" if status == "running" else ""
    sub = f"status: {status}; {n} rows"
    if s > 1:
        sub += f" (1 of every {s} plotted)"
    if r.marked_writing:
        sub += "; file still marked open for writing (killed or running)"
    fig.suptitle(f"{title}\n{sub}", fontsize="medium")
    try:
        fig.savefig(out, dpi=110)
    except OSError as e:
        fail(f"cannot write '{out}': {e}")
    print(f"wrote {out} (panels: {'; '.join(panels)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
