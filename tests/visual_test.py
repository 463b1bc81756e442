#!/usr/bin/python3
"""Poses and the XDMF file: /poses agree with the model and with each other,
the loop joints' two frames meet, and ParaView's XDMF reader (python3-paraview)
reads the XDMF file beside the results and gives the same body positions as
the HDF5 file at the same time.

usage: visual_test.py CATENA SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

catena, source = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def short_deck(name, tmp, final_time, output_extra=""):
    """An example deck with a shorter Final Time (and extra Output parameters)."""
    text = open(os.path.join(source, "input-decks", name + ".xml")).read()
    text, n = re.subn(r'(name="Final Time" type="double" value=")[^"]*"', rf'\g<1>{final_time}"', text)
    assert n == 1, name
    if output_extra:
        text, n = re.subn(r'(<ParameterList name="Output">\n)', rf'\g<1>{output_extra}', text)
        assert n == 1, name
    path = os.path.join(tmp, name + ".xml")
    open(path, "w").write(text)
    return path


def run(deck):
    out = deck[:-4] + ".h5"
    p = subprocess.run([catena, "run", deck, "--quiet", "--output", out], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, f"catena run {os.path.basename(deck)}: {p.stderr.strip()[-300:]}")
    return out


def quat_to_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def check_poses(h5):
    with h5py.File(h5, "r") as f:
        n = int(f["model"].attrs["nbody"])
        rows = int(f.attrs["rows_written"])
        pos = f["poses/position"][:].reshape(rows, n, 3)
        quat = f["poses/orientation"][:].reshape(rows, n, 4)
        com = f["poses/com"][:].reshape(rows, n, 3)
        com_body = f["model/com"][:]
        name = os.path.basename(h5)
        check(f["poses/position"].chunks is not None and f["poses/position"].maxshape[0] is None,
              f"{name}: /poses/position is chunked and extendible like the other series")
        norms = np.linalg.norm(quat, axis=2)
        check(np.abs(norms - 1).max() < 1e-12, f"{name}: orientations are unit quaternions (max |1 - |q|| = {np.abs(norms - 1).max():.1e})")
        err = max(np.abs(pos[r, k] + quat_to_matrix(quat[r, k]) @ com_body[k] - com[r, k]).max()
                  for r in range(rows) for k in range(n))
        check(err < 1e-12, f"{name}: position + R(orientation) * model/com = poses/com (max error {err:.1e} m)")
        if "poses/joint_frames/position" in f:
            names = [s.decode() if isinstance(s, bytes) else s for s in f["poses/joint_frames/names"][()]]
            fp = f["poses/joint_frames/position"][:].reshape(rows, len(names), 2, 3)
            gap = np.linalg.norm(fp[:, :, 0] - fp[:, :, 1], axis=2).max()
            viol = f["constraints/position_violation"][:].max() if "constraints/position_violation" in f else 0.0
            check(gap < 1e-6 + 10 * viol,
                  f"{name}: the loop joints' frames Jp and Jc meet (largest gap {gap:.2e} m, violation {viol:.2e}) for {names}")
        return rows, n


def paraview_positions(xdmf, t):
    """Mass centers of the bodies (points n..2n-1 of the geometry) at time t, through ParaView."""
    from paraview import simple, servermanager
    from paraview.vtk.util.numpy_support import vtk_to_numpy
    reader = simple.XDMFReader(FileNames=[xdmf])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    # a temporal collection reads as one grid per time step
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    pts = vtk_to_numpy(data.GetPoints().GetData())
    cells = data.GetNumberOfCells()
    body = vtk_to_numpy(data.GetCellData().GetArray("body"))
    simple.Delete(reader)
    return times, pts, cells, body


try:
    import paraview.simple  # noqa: F401  (Debian python3-paraview)
    have_paraview = True
except ImportError:
    have_paraview = False
    print("skip the ParaView read-back: no python3-paraview (scripts/install-deps.sh installs it)")

with tempfile.TemporaryDirectory() as tmp:
    for deck_name, t_final in (("double-pendulum", 0.5), ("four-bar", 0.5)):
        h5 = run(short_deck(deck_name, tmp, t_final))
        xdmf = h5[:-3] + ".xdmf"
        check(os.path.exists(xdmf), f"{deck_name}: the XDMF file is written beside the results")
        rows, n = check_poses(h5)
        text = open(xdmf).read()
        check(text.count("<Time Value=") == rows, f"{deck_name}: the XDMF file has one grid per row ({rows})")
        check("Format=\"HDF\">" + os.path.basename(h5) + ":/visual/points" in text,
              f"{deck_name}: the XDMF file references the HDF5 points by the file's name (no copy)")
        with h5py.File(h5, "r") as f:
            t = f["time"][:]
            com = f["poses/com"][:].reshape(len(t), n, 3)
            ncell = len(f["visual/cell_body"])
        row = len(t) * 2 // 3
        if not have_paraview:
            continue
        times, pts, cells, body = paraview_positions(xdmf, t[row])
        check(len(times) == rows and abs(times[row] - t[row]) < 1e-12, f"{deck_name}: ParaView sees {len(times)} time steps")
        check(cells == ncell and body.max() == n - 1, f"{deck_name}: ParaView sees {cells} cells, colored by body")
        err = np.abs(pts[n:2 * n] - com[row]).max()
        check(err < 1e-12, f"{deck_name}: mass centers read by ParaView at t = {t[row]:.3g} s equal /poses/com (max error {err:.1e} m)")
        other = np.abs(pts[n:2 * n] - com[0]).max()
        check(other > 1e-3, f"{deck_name}: and differ from the first row's (they move: {other:.2g} m)")

    # Body/'Visual Size': the box at the mass center has those edges, in body axes
    text = open(os.path.join(source, "input-decks", "pendulum.xml")).read()
    text = re.sub(r'(name="Final Time" type="double" value=")[^"]*"', r'\g<1>0.2"', text)
    text, n = re.subn(r'(<Parameter name="Inertia"[^>]*/>)', r'\1<Parameter name="Visual Size" type="Array(double)" value="{0.1, 0.2, 0.3}"/>', text, count=1)
    deck = os.path.join(tmp, "sized.xml")
    open(deck, "w").write(text)
    h5 = run(deck)
    with h5py.File(h5, "r") as f:
        size = f["visual/box_size"][0]
        rows = int(f.attrs["rows_written"])
        pts = f["visual/points"][:].reshape(rows, -1, 3)
        topo = f["visual/topology"][:]
        hexa = topo[len(topo) - 9:]
        quat = f["poses/orientation"][-1, 0:4]
    R = quat_to_matrix(quat)
    corners = pts[-1, hexa[1:]]
    edges = R.T @ (corners[6] - corners[0])  # (+,+,+) - (-,-,-) in body axes
    check(n == 1 and hexa[0] == 9 and np.allclose(size, [0.1, 0.2, 0.3]) and np.allclose(edges, [0.1, 0.2, 0.3], atol=1e-12),
          f"Visual Size {{0.1, 0.2, 0.3}}: /visual/box_size {size}, the box's edges in body axes {edges}")

    # Output/'Poses' = false: no poses, no geometry, no XDMF file; catena xdmf says why
    deck = short_deck("pendulum", tmp, 0.1, '    <Parameter name="Poses" type="bool" value="false"/>\n')
    h5 = run(deck)
    with h5py.File(h5, "r") as f:
        check("poses" not in f and "visual" not in f, "Poses = false: no /poses, no /visual")
    check(not os.path.exists(h5[:-3] + ".xdmf"), "Poses = false: no XDMF file")
    p = subprocess.run([catena, "xdmf", h5], capture_output=True, text=True)
    check(p.returncode == 1 and "no /visual/points" in p.stderr and len(p.stderr.strip().splitlines()) == 1,
          f"catena xdmf on a file without geometry: one line, exit 1 ({p.stderr.strip()})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0 if have_paraview else 77)
