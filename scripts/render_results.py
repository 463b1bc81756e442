#!/usr/bin/python3
"""Draw the mechanism of a Catena results file (its /visual geometry) without a GUI.

usage: render_results.py RESULTS.h5 [-o OUT.png|OUT.gif|OUT.mp4] [--time T[,T2,...]]
                         [--frames N] [--fps F] [--size WxH]

  OUT.png   one picture: the mechanism at --frames evenly spaced rows
            (default 6), earlier ones fainter, or at the rows nearest the
            --time values (one or several, comma-separated, in s)
  OUT.gif   an animation (Pillow), --frames frames (default: every row, at most 120)
  OUT.mp4   the same as H.264 video (needs ffmpeg)

The camera is fitted to the motion: the bounding box of every point of every
row, equal scale on the three axes, looking along the direction in which the
mechanism moves least (a planar mechanism is seen face on).

Each body is drawn as a line from its inboard joint to each child joint (to
its mass center for a tip body), lines to its loop-joint frames, and a box at
its mass center (deck: Body/'Visual Size'). Files of killed or running runs
are read too (HDF5 SWMR read; the rows_written rows).

Exit status: 0 on success, 2 for a missing or unreadable file, a file without
geometry (written with Output/'Poses' = false), or a bad option.

Needs Debian's python3-h5py, python3-matplotlib (python3-pil for GIF, ffmpeg
for MP4), hence /usr/bin/python3.
"""
import argparse
import os
import shutil
import sys


def fail(msg):
    print(f"render_results.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


try:
    import h5py
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
except ImportError as e:
    fail(f"{e}; install python3-h5py and python3-matplotlib and run with /usr/bin/python3")

FACES = [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
LINE, HEXAHEDRON = 2, 9


def open_results(path):
    if not os.path.exists(path):
        fail(f"results file '{path}' does not exist")
    if not h5py.is_hdf5(path):
        fail(f"'{path}' is not an HDF5 file")
    try:
        return h5py.File(path, "r")
    except OSError as plain_error:
        try:
            return h5py.File(path, "r", swmr=True, libver="latest")
        except OSError:
            fail(f"cannot open '{path}': {plain_error}")


class Geometry:
    """The rows of /visual/points and the cells of /visual/topology."""

    def __init__(self, path):
        f = open_results(path)
        for name in ("time", "visual/points", "visual/topology", "visual/cell_body"):
            if name not in f:
                fail(f"'{path}' has no /{name}: no geometry to draw (written with Output/'Poses' = false, "
                     "or by an older Catena)")
        rows = int(f.attrs["rows_written"]) if "rows_written" in f.attrs else f["time"].shape[0]
        rows = min(rows, f["time"].shape[0], f["visual/points"].shape[0])
        if rows < 1:
            fail(f"'{path}' holds no complete row")
        self.time = np.asarray(f["time"][:rows], dtype=float).reshape(-1)
        pts = np.asarray(f["visual/points"][:rows], dtype=float)
        if pts.shape[1] % 3:
            fail(f"'{path}': /visual/points has {pts.shape[1]} columns, not a multiple of 3")
        self.points = pts.reshape(rows, -1, 3)
        topo = np.asarray(f["visual/topology"][()], dtype=int)
        self.cell_body = np.asarray(f["visual/cell_body"][()], dtype=int)
        self.lines, self.line_body, self.boxes, self.box_body = [], [], [], []
        i, cell = 0, 0
        while i < len(topo):
            if topo[i] == LINE and i + 1 < len(topo):
                npt = topo[i + 1]
                ids = topo[i + 2:i + 2 + npt]
                for a, b in zip(ids[:-1], ids[1:]):
                    self.lines.append((a, b))
                    self.line_body.append(self.cell_body[cell])
                i += 2 + npt
            elif topo[i] == HEXAHEDRON:
                self.boxes.append(topo[i + 1:i + 9])
                self.box_body.append(self.cell_body[cell])
                i += 9
            else:
                fail(f"'{path}': /visual/topology has an unknown cell type {topo[i]} at {i}")
            cell += 1
        self.lines = np.array(self.lines, dtype=int).reshape(-1, 2)
        self.boxes = np.array(self.boxes, dtype=int).reshape(-1, 8)
        self.nbody = int(f["model"].attrs["nbody"]) if "model" in f and "nbody" in f["model"].attrs else (
            int(self.cell_body.max()) + 1)
        if not np.isfinite(self.points).all():
            bad = np.where(~np.isfinite(self.points).all(axis=(1, 2)))[0]
            fail(f"'{path}': /visual/points is not finite in row {bad[0]}")
        f.close()

    def row_at(self, t):
        return int(np.argmin(np.abs(self.time - t)))


class Camera:
    """Bounds of the whole motion and a view along its least-moving direction."""

    def __init__(self, g):
        allp = g.points.reshape(-1, 3)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        self.center = 0.5 * (lo + hi)
        self.half = 0.55 * max(float((hi - lo).max()), 1e-9)
        # the direction of least spread of the joints and mass centers (not
        # the boxes) over the motion: zero for a planar mechanism
        skeleton = np.ones(g.points.shape[1], dtype=bool)
        skeleton[g.boxes.reshape(-1)] = False
        sk = g.points[:, skeleton].reshape(-1, 3) if skeleton.any() else allp
        c = sk - sk.mean(axis=0)
        w, v = np.linalg.eigh(c.T @ c)
        n = v[:, 0]
        planar = w[0] <= 1e-6 * max(w[2], 1e-300)
        if not planar:  # a three-quarter view from that side
            n = n + 0.6 * v[:, 1] + 0.4 * v[:, 2]
        # from the side where screen-right is +x (else +y), z up
        if n[1] > 1e-9 or (abs(n[1]) <= 1e-9 and n[0] < -1e-9) or (np.abs(n[:2]).max() <= 1e-9 and n[2] < 0):
            n = -n
        n = n / np.linalg.norm(n)
        self.elev = float(np.degrees(np.arcsin(np.clip(n[2], -1, 1))))
        self.azim = float(np.degrees(np.arctan2(n[1], n[0])))
        if not planar:  # a 3-D mechanism: from a little above, z up
            self.elev = float(np.clip(self.elev, 15.0, 35.0))
            if abs(n[2]) > 0.95:
                self.azim = -60.0

    def __str__(self):
        c = ", ".join(f"{x:.4g}" for x in self.center)
        return (f"camera: a cube of {2 * self.half:.4g} m about ({c}), elevation {self.elev:.0f}, "
                f"azimuth {self.azim:.0f}")

    def apply(self, ax):
        for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), self.center):
            set_lim(c - self.half, c + self.half)
        try:
            ax.set_box_aspect((1, 1, 1), zoom=1.2)
        except TypeError:  # matplotlib before 3.6
            ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=self.elev, azim=self.azim)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")


def colors(g):
    cmap = plt.get_cmap("tab10")
    return np.array([cmap(k % 10) for k in range(max(g.nbody, 1))])


def draw(ax, g, row, palette, alpha=1.0):
    p = g.points[row]
    artists = []
    if len(g.lines):
        segs = p[g.lines]
        lc = Line3DCollection(segs, colors="0.15", linewidths=2.2, alpha=alpha)
        ax.add_collection3d(lc)
        artists.append(lc)
    if len(g.boxes):
        faces = [p[box][face] for box in g.boxes for face in FACES]
        fc = [palette[b] for b in g.box_body for _ in FACES]
        pc = Poly3DCollection(faces, facecolors=fc, edgecolors="0.2", linewidths=0.3, alpha=0.85 * alpha)
        ax.add_collection3d(pc)
        artists.append(pc)
    return artists


def parse_size(text):
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        fail(f"--size '{text}': give WIDTHxHEIGHT in pixels, e.g. 800x600")
    if not (64 <= w <= 4096 and 64 <= h <= 4096):
        fail(f"--size '{text}': width and height must be 64 to 4096 pixels")
    return w, h


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results file (.h5)")
    ap.add_argument("-o", "--output", help="OUT.png, OUT.gif or OUT.mp4 (default: RESULTS with .png)")
    ap.add_argument("--time", help="draw the rows nearest these times [s], comma-separated (PNG)")
    ap.add_argument("--frames", type=int, help="frames of an animation, or times of a PNG")
    ap.add_argument("--fps", type=float, default=20.0, help="frames per second of an animation (default 20)")
    ap.add_argument("--size", default="800x600", help="picture size in pixels (default 800x600)")
    args = ap.parse_args(argv)

    out = args.output or os.path.splitext(args.results)[0] + ".png"
    kind = os.path.splitext(out)[1].lower()
    if kind not in (".png", ".gif", ".mp4"):
        fail(f"-o '{out}': a rendering is written as .png, .gif or .mp4")
    if args.frames is not None and not (1 <= args.frames <= 10000):
        fail(f"--frames {args.frames}: give 1 to 10000")
    if not (0.1 <= args.fps <= 120.0) or not np.isfinite(args.fps):
        fail(f"--fps {args.fps}: give 0.1 to 120")
    times = None
    if args.time is not None:
        try:
            times = [float(x) for x in args.time.split(",")]
        except ValueError:
            times = []
        if kind != ".png" or not times or not all(np.isfinite(times)):
            fail(f"--time '{args.time}': give finite times in s, comma-separated, with a .png")
    if kind == ".mp4" and not shutil.which("ffmpeg"):
        fail("an .mp4 needs ffmpeg (Debian package ffmpeg); write a .gif instead")
    w, h = parse_size(args.size)

    g = Geometry(args.results)
    cam = Camera(g)
    palette = colors(g)
    dpi = 100
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    cam.apply(ax)
    name = os.path.basename(args.results)
    rows = len(g.time)

    if kind == ".png":
        if times is not None:
            picked = list(dict.fromkeys(g.row_at(t) for t in sorted(times)))
        else:
            picked = sorted(set(np.linspace(0, rows - 1, min(args.frames or 6, rows)).round().astype(int)))
        for i, row in enumerate(picked):
            draw(ax, g, row, palette, alpha=1.0 if i == len(picked) - 1 else 0.15 + 0.5 * i / max(len(picked), 1))
        when = (f"t = {g.time[picked[0]]:.4g} s" if len(picked) == 1 else
                f"t = {', '.join(f'{g.time[r]:.3g}' for r in picked)} s (latest solid)")
        ax.set_title(f"{name}\n{when}", fontsize="small")
        try:
            fig.savefig(out, dpi=dpi)
        except OSError as e:
            fail(f"cannot write '{out}': {e}")
        print(f"wrote {out} ({len(picked)} time{'s' if len(picked) > 1 else ''}; {cam})")
        return 0

    nframes = min(args.frames or min(rows, 120), rows)
    picked = np.linspace(0, rows - 1, nframes).round().astype(int)
    title = ax.set_title("", fontsize="small")
    current = []

    def frame(i):
        for a in current:
            a.remove()
        current[:] = draw(ax, g, picked[i], palette)
        title.set_text(f"{name}\nt = {g.time[picked[i]]:.4g} s")
        return current

    if kind == ".gif":
        writer = animation.PillowWriter(fps=args.fps)
    else:
        writer = animation.FFMpegWriter(fps=args.fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    anim = animation.FuncAnimation(fig, frame, frames=nframes, blit=False)
    try:
        anim.save(out, writer=writer, dpi=dpi)
    except (OSError, RuntimeError, ValueError) as e:
        fail(f"cannot write '{out}': {e}")
    print(f"wrote {out} ({nframes} frames, {args.fps:g} fps; {cam})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
