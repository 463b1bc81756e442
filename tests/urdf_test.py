#!/usr/bin/python3
"""URDF import: a branched robot written here (floating base, revolute,
continuous, prismatic, fixed with and without mass, planar; joint origins
with rpy, an inertial with rpy, damping, limits) gives the same qdd as the
same robot written by hand as a deck, through Model/Import (with deck-side
overrides of the initial state) and through `catena import`; each malformed
URDF gets one line that names the element.

usage: urdf_test.py CATENA SOURCE_DIR
"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

catena, source = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(*args):
    return subprocess.run([catena, *args], capture_output=True, text=True, timeout=60)


def inertial(mass, xyz, diag, rpy="0 0 0", off=(0, 0, 0)):
    ixx, iyy, izz = diag
    ixy, ixz, iyz = off
    return (f'<inertial><origin xyz="{xyz}" rpy="{rpy}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/></inertial>')


ROBOT = f"""<?xml version="1.0"?>
<robot name="branched">
  <link name="world"/>
  <link name="torso">{inertial(5.0, "0 0 0.1", (0.3, 0.25, 0.1))}</link>
  <link name="l_upper">{inertial(1.2, "0 0 -0.2", (0.02, 0.018, 0.004), rpy="0 0.5 0", off=(0.001, 0, 0))}</link>
  <link name="l_lower">{inertial(0.8, "0 0 -0.15", (0.01, 0.01, 0.002))}</link>
  <link name="r_link">{inertial(0.6, "0.05 0 0", (0.002, 0.004, 0.004))}</link>
  <link name="r_tool"/>
  <link name="finger">{inertial(0.1, "0.02 0 0", (0.0001, 0.0002, 0.0002))}</link>
  <link name="head">{inertial(1.0, "0 0 0.1", (0.005, 0.005, 0.005))}</link>
  <link name="plate">{inertial(0.5, "0 0.05 0.05", (0.003, 0.002, 0.002))}</link>
  <joint name="float" type="floating">
    <parent link="world"/><child link="torso"/><origin xyz="0 0 1"/>
  </joint>
  <joint name="l_shoulder" type="revolute">
    <parent link="torso"/><child link="l_upper"/>
    <origin xyz="0 0.2 0.3" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="2.0" effort="40" velocity="3"/>
  </joint>
  <joint name="l_elbow" type="continuous">
    <parent link="l_upper"/><child link="l_lower"/>
    <origin xyz="0 0 -0.4"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="r_slide" type="prismatic">
    <parent link="torso"/><child link="r_link"/>
    <origin xyz="0 -0.2 0.3" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 2"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="0.5"/>
    <dynamics damping="0.5"/>
  </joint>
  <joint name="r_tool" type="fixed">
    <parent link="r_link"/><child link="r_tool"/><origin xyz="0 0 0.05"/>
  </joint>
  <joint name="r_finger" type="revolute">
    <parent link="r_tool"/><child link="finger"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="head_mount" type="fixed">
    <parent link="torso"/><child link="head"/><origin xyz="0 0 0.4"/>
  </joint>
  <joint name="plate" type="planar">
    <parent link="torso"/><child link="plate"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/>
  </joint>
</robot>
"""


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def arr(v):
    return "{" + ", ".join(repr(float(x)) for x in v) + "}"


def body(name, mass, com, I):
    return (f'<ParameterList name="{name}"><Parameter name="Mass" type="double" value="{mass}"/>'
            f'<Parameter name="Center of Mass" type="Array(double)" value="{arr(com)}"/>'
            f'<Parameter name="Inertia" type="Array(double)" value="{arr(I)}"/></ParameterList>\n')


def joint(name, type_, parent, child, pos=(0, 0, 0), rot=(0, 0, 0), axis=None, extra=""):
    s = (f'<ParameterList name="{name}"><Parameter name="Type" type="string" value="{type_}"/>'
         f'<Parameter name="Parent" type="string" value="{parent}"/><Parameter name="Child" type="string" value="{child}"/>'
         f'<Parameter name="Position in Parent" type="Array(double)" value="{arr(pos)}"/>'
         f'<Parameter name="Rotation in Parent" type="Array(double)" value="{arr(rot)}"/>')
    if axis is not None:
        s += f'<Parameter name="Axis" type="Array(double)" value="{arr(axis)}"/>'
    return s + extra + "</ParameterList>\n"


def state(q, v):
    return (f'<Parameter name="Initial Position" type="Array(double)" value="{arr(q)}"/>'
            f'<Parameter name="Initial Velocity" type="Array(double)" value="{arr(v)}"/>')


# the initial state given on the deck side (Model/Import overrides), deck joint order
STATE = {
    "float": ([0.1, 0.0, 1.0, math.cos(0.2), 0.0, math.sin(0.2), 0.0], [0.3, -0.2, 0.5, 0.1, 0.0, -0.4]),
    "l_shoulder": ([0.4], [1.0]),
    "l_elbow": ([-0.7], [0.5]),
    "plate": ([0.01, -0.02, 0.3], [0.1, 0.0, -1.0]),
    "r_slide": ([0.05], [-0.2]),
    "r_finger": ([0.2], [2.0]),
}


def hand_deck(with_state):
    """The same robot as the URDF, written by hand in the deck's terms."""
    Il = ry(0.5) @ np.array([[0.02, 0.001, 0], [0.001, 0.018, 0], [0, 0, 0.004]]) @ ry(0.5).T
    bodies = (body("torso", 5.0, (0, 0, 0.1), (0.3, 0.25, 0.1, 0, 0, 0))
              + body("head", 1.0, (0, 0, 0.1), (0.005, 0.005, 0.005, 0, 0, 0))
              + body("l_upper", 1.2, (0, 0, -0.2), (Il[0, 0], Il[1, 1], Il[2, 2], Il[0, 1], Il[0, 2], Il[1, 2]))
              + body("l_lower", 0.8, (0, 0, -0.15), (0.01, 0.01, 0.002, 0, 0, 0))
              + body("plate", 0.5, (0, 0.05, 0.05), (0.003, 0.002, 0.002, 0, 0, 0))
              + body("r_link", 0.6, (0.05, 0, 0), (0.002, 0.004, 0.004, 0, 0, 0))
              + body("finger", 0.1, (0.02, 0, 0), (0.0001, 0.0002, 0.0002, 0, 0, 0)))
    st = (lambda j: state(*STATE[j])) if with_state else (lambda j: "")
    # the planar joint moves in the plane normal to x: its frames turned by +90 degrees about y
    joints = (joint("float", "Free", "ground", "torso", pos=(0, 0, 1), extra=st("float"))
              + joint("head_mount", "Weld", "torso", "head", pos=(0, 0, 0.4))
              + joint("l_shoulder", "Revolute", "torso", "l_upper", pos=(0, 0.2, 0.3), rot=(0.3, 0, 0), axis=(0, 1, 0),
                      extra=st("l_shoulder"))
              + joint("l_elbow", "Revolute", "l_upper", "l_lower", pos=(0, 0, -0.4), axis=(1, 0, 0), extra=st("l_elbow"))
              + joint("plate", "Planar", "torso", "plate", pos=(0.2, 0, 0), rot=(0, math.pi / 2, 0),
                      extra='<Parameter name="Rotation in Child" type="Array(double)" value="{0, 1.5707963267948966, 0}"/>'
                      + st("plate"))
              + joint("r_slide", "Prismatic", "torso", "r_link", pos=(0, -0.2, 0.3), rot=(0, 0, math.pi / 2), axis=(0, 0, 1),
                      extra='<Parameter name="Damping" type="double" value="0.5"/>' + st("r_slide"))
              + joint("r_finger", "Revolute", "r_link", "finger", pos=(0.1, 0, 0.05), axis=(0, 0, 1), extra=st("r_finger")))
    return (f'<ParameterList name="Catena"><ParameterList name="Model">\n<ParameterList name="Bodies">\n{bodies}'
            f'</ParameterList>\n<ParameterList name="Joints">\n{joints}</ParameterList>\n</ParameterList></ParameterList>\n')


def import_deck(urdf):
    overrides = "".join(f'<ParameterList name="{j}">{state(*qv)}</ParameterList>\n' for j, qv in STATE.items())
    return (f'<ParameterList name="Catena"><ParameterList name="Model">\n'
            f'<ParameterList name="Import"><Parameter name="URDF" type="string" value="{urdf}"/></ParameterList>\n'
            f'<ParameterList name="Joints">\n{overrides}</ParameterList>\n</ParameterList></ParameterList>\n')


def qdd(deck):
    p = run("accel", deck, "--method", "recursive")
    check(p.returncode == 0, f"accel {os.path.basename(deck)} ({p.stderr.strip()[-300:]})")
    return np.array([float(x) for x in p.stdout.split()]) if p.returncode == 0 else np.zeros(0)


def compare(a, b, what):
    ok = a.shape == b.shape and a.size > 0 and np.abs(a - b).max() <= 1e-12 * max(1.0, np.abs(b).max())
    err = np.abs(a - b).max() if a.shape == b.shape and a.size else float("nan")
    check(ok, f"{what}: qdd equal ({a.size} values, max difference {err:.2e})")


with tempfile.TemporaryDirectory() as tmp:
    urdf = os.path.join(tmp, "branched.urdf")
    open(urdf, "w").write(ROBOT)
    p = run("import", urdf)
    if "built without liburdfdom" in p.stderr:
        print("skip: this catena was built without liburdfdom (Debian liburdfdom-dev)")
        sys.exit(77)
    files = {}
    for name, text in (("hand.xml", hand_deck(True)), ("hand0.xml", hand_deck(False)),
                       ("import.xml", import_deck("branched.urdf"))):
        files[name] = os.path.join(tmp, name)
        open(files[name], "w").write(text)

    ref = qdd(files["hand.xml"])
    check(ref.size == 6 + 1 + 1 + 3 + 1 + 1 and np.abs(ref).max() > 0.1, f"the hand-written robot has 13 speeds in motion")
    compare(qdd(files["import.xml"]), ref, "Model/Import with the initial state given on the deck side")

    p = run("import", urdf)
    check(p.returncode == 0 and p.stdout.startswith("<ParameterList name=\"Catena\">"),
          f"catena import prints a deck ({p.stderr.strip()[-300:]})")
    imported = os.path.join(tmp, "imported.xml")
    open(imported, "w").write(p.stdout)
    compare(qdd(imported), qdd(files["hand0.xml"]), "catena import's deck at the neutral state")
    check('name="Limits"' in p.stdout and 'name="Lower" type="double" value="-1.5"' in p.stdout,
          "URDF limits are kept as the joints' Limits")
    check("r_tool" not in p.stdout.split('name="Joints"')[1].split("<ParameterList name=\"r_finger\">")[0]
          or 'name="r_tool"' not in p.stdout, "the massless link joined by a fixed joint is merged into its parent")
    out = os.path.join(tmp, "written.xml")
    p = run("import", urdf, "-o", out, "--gravity", "0,0,-1.62", "--title", "moon")
    check(p.returncode == 0 and "{0, 0, -1.6200000000000001}" in open(out).read(), "catena import -o FILE --gravity")
    p = run("import", urdf, "-o", out)
    check(p.returncode == 1 and "exists; it was left untouched" in p.stderr, "catena import -o refuses an existing file")
    p = run("import", urdf, "--gravity", "0,0")
    check(p.returncode == 2 and "--gravity needs three numbers" in p.stderr, "catena import --gravity 0,0 is a usage error")
    p = run("run", files["import.xml"], "--quiet", "--output", os.path.join(tmp, "import.h5"))
    check(p.returncode == 0, f"catena run of the imported robot ({p.stderr.strip()[-200:]})")

    # malformed URDF: one line each, naming the element
    def variant(old, new):
        assert old in ROBOT, old
        return ROBOT.replace(old, new)

    cases = [
        ("not XML", "<robot name='x'><link name='a'>", ["URDF"]),
        ("a joint without a child", variant('<child link="l_lower"/>', ""), ["l_elbow"]),
        ("a joint to an undefined link", variant('<child link="l_lower"/>', '<child link="l_forearm"/>'), ["l_forearm"]),
        ("an unknown joint type", variant('name="l_elbow" type="continuous"', 'name="l_elbow" type="ball"'), ["l_elbow"]),
        ("a moving link without mass", variant(f'<link name="l_lower">{inertial(0.8, "0 0 -0.15", (0.01, 0.01, 0.002))}</link>',
                                                '<link name="l_lower"/>'), ["l_lower", "l_elbow"]),
        ("a zero axis", variant('<axis xyz="1 0 0"/>', '<axis xyz="0 0 0"/>'), ["l_elbow", "axis"]),
        ("limits upside down", variant('lower="-1.5" upper="2.0"', 'lower="2.5" upper="2.0"'), ["l_shoulder", "limit"]),
        ("a bad inertia", variant('<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002"/>',
                                  '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/>'), ["l_lower"]),
        ("a mass that is not a number", variant('<mass value="0.8"/>', '<mass value="heavy"/>'), ["l_lower"]),
        ("a negative mass", variant('<mass value="0.8"/>', '<mass value="-0.8"/>'), ["l_lower", "-0.8"]),
        ("two links of one name", variant('<link name="r_tool"/>', '<link name="head"/>'), ["head"]),
        ("a loop in the links", variant('<parent link="torso"/><child link="head"/>', '<parent link="finger"/><child link="head"/>')
         .replace('<parent link="world"/><child link="torso"/>', '<parent link="head"/><child link="torso"/>'),
         ["not reached from the root link 'world'", "torso"]),
    ]
    for what, text, names in cases:
        bad = os.path.join(tmp, "bad.urdf")
        open(bad, "w").write(text)
        p = run("import", bad)
        lines = p.stderr.strip().splitlines()
        ok = p.returncode == 1 and len(lines) == 1 and all(n in lines[0] for n in names) and "bad.urdf" in lines[0]
        check(ok, f"malformed URDF, {what}: exit 1, one line naming {names}: {p.stderr.strip()[:300]}")
    # the deck's section names the deck and the URDF both
    bad_deck = os.path.join(tmp, "bad-import.xml")
    open(bad_deck, "w").write(import_deck("missing.urdf"))
    p = run("accel", bad_deck)
    check(p.returncode == 1 and "Model/Import" in p.stderr and "missing.urdf" in p.stderr and len(p.stderr.strip().splitlines()) == 1,
          f"Model/Import of a missing URDF: one line ({p.stderr.strip()[:300]})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
