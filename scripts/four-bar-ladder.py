#!/usr/bin/python3
"""The N four-bar benchmark as a deck: a planar ladder of N parallelogram
four-bars (2N+1 unit rods, N revolute loop joints, gravity, crank rate 1 rad/s).

    scripts/four-bar-ladder.py N [-o DECK.xml] [--final-time T] [--solver Direct|Dense|'Pseudo Block CG']
                               [--tolerance TOL] [--baumgarte GAIN]

Geometry (the plane is x-y, every hinge turns about z, gravity -9.81 along y):
crank i (i = 0..N) hinges on the ground at (i, 0); coupler i (i = 0..N-1)
hinges on the tip of crank i, and its tip closes the loop with a revolute loop
joint on the tip of crank i+1. Every rod has mass 1, length 1, its mass center
at its middle and central moment 1/12 about z (the only one planar motion
sees). At t = 0 the cranks stand vertical (angle pi/2 from x) turning at
1 rad/s, the couplers horizontal (relative angle -pi/2, rate -1 rad/s): a
parallelogram, consistent with the loops.

The mechanism has one degree of freedom away from its singular positions
(every crank and coupler on the x axis, angle 0 or pi, where it has N+1):
all cranks share one angle phi and the couplers translate with the cranks'
tips. With J = (N+1)/3 + N (cranks about their hinges: 1/12 + 1/4 each;
couplers moving with speed |phi'|) and G = g ((N+1)/2 + N) (crank mass
centers at height sin(phi)/2, couplers' at sin(phi)), Lagrange's equation of
T = J phi'^2 / 2, V = G sin(phi) is

    J phi'' = -G cos(phi)

(four_bar_ladder_reference() below; tests/four_bar_ladder_test.py).

Baumgarte's gains are 50/s here (`--baumgarte`; Catena's default is 10/s).
Near a singular position a small error e of a loop constraint is a shear of
its parallelogram of size e / sigma, sigma the sine of the angle between its
crank and coupler: as sigma falls at the rate phi' the shear grows like
1/sigma, and C'' + 2 alpha C' + beta^2 C = 0 holds it only where it acts
faster than sigma'/sigma grows. With 10/s the error the integrator leaves
comes out of the window as a fold of some parallelograms (a switch to another
branch) or a step-size underflow; with 30-100/s every crossing of N = 10-80
over 20 s stays on the parallelogram branch at every tolerance from 1e-6 to
1e-10 (bench/README.md, "20 s runs by tolerance").
"""
import argparse
import math
import sys

G_ACC = 9.81


def reference_constants(n):
    """(J, G) of the 1-DOF reduction J phi'' = -G cos(phi) (module docstring)."""
    return (n + 1) / 3.0 + n, G_ACC * ((n + 1) / 2.0 + n)


def four_bar_ladder_reference(n, times, phi0=math.pi / 2, rate0=1.0, dt=1e-4):
    """phi(t) of the first crank at the (increasing) `times`, by classical RK4
    with step dt on the reduced equation (error ~ dt^4: below 1e-12 at 1e-4)."""
    J, G = reference_constants(n)

    def f(y):
        return (y[1], -G / J * math.cos(y[0]))

    out, t, y = [], 0.0, (phi0, rate0)
    for target in times:
        while t < target - 1e-15:
            h = min(dt, target - t)
            k1 = f(y)
            k2 = f((y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]))
            k3 = f((y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]))
            k4 = f((y[0] + h * k3[0], y[1] + h * k3[1]))
            y = (y[0] + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
                 y[1] + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))
            t += h
        out.append(y[0])
    return out


def rod(name):
    return f'''      <ParameterList name="{name}">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{{0.5, 0, 0}}"/>
        <Parameter name="Inertia" type="Array(double)" value="{{0.0833333333333333, 0.0833333333333333, 0.0833333333333333, 0, 0, 0}}"/>
      </ParameterList>
'''


def hinge(name, child, parent=None, at=(0.0, 0.0), q0=None, v0=None, child_at=None):
    lines = [f'      <ParameterList name="{name}">',
             '        <Parameter name="Type" type="string" value="Revolute"/>']
    if parent:
        lines.append(f'        <Parameter name="Parent" type="string" value="{parent}"/>')
    lines.append(f'        <Parameter name="Child" type="string" value="{child}"/>')
    lines.append('        <Parameter name="Axis" type="Array(double)" value="{0, 0, 1}"/>')
    lines.append(f'        <Parameter name="Position in Parent" type="Array(double)" value="{{{at[0]:.17g}, {at[1]:.17g}, 0}}"/>')
    if child_at is not None:
        lines.append(f'        <Parameter name="Position in Child" type="Array(double)" value="{{{child_at[0]:.17g}, {child_at[1]:.17g}, 0}}"/>')
    if q0 is not None:
        lines.append(f'        <Parameter name="Initial Position" type="Array(double)" value="{{{q0:.17g}}}"/>')
    if v0 is not None:
        lines.append(f'        <Parameter name="Initial Velocity" type="Array(double)" value="{{{v0:.17g}}}"/>')
    lines.append('      </ParameterList>')
    return '\n'.join(lines) + '\n'


def deck(n, final_time=5.0, solver="Direct", output_interval=0.05, tolerance=1e-10, baumgarte=50.0):
    phi0 = math.pi / 2
    bodies = ''.join(rod(f"crank{i}") for i in range(n + 1)) + ''.join(rod(f"coupler{i}") for i in range(n))
    joints = ''
    for i in range(n + 1):
        joints += hinge(f"hinge{i}", f"crank{i}", at=(float(i), 0.0), q0=phi0, v0=1.0)
        if i < n:
            joints += hinge(f"crank{i}-coupler{i}", f"coupler{i}", parent=f"crank{i}", at=(1.0, 0.0), q0=-phi0, v0=-1.0)
    loops = ''.join(hinge(f"coupler{i}-crank{i + 1}", f"crank{i + 1}", parent=f"coupler{i}", at=(1.0, 0.0),
                          child_at=(1.0, 0.0)) for i in range(n))
    return f'''<!-- The N four-bar benchmark, N = {n}: a planar ladder of {n} parallelogram
     four-bars ({2 * n + 1} unit rods, {n} revolute loop joints), gravity, crank rate
     1 rad/s; written by scripts/four-bar-ladder.py, which derives the
     one-degree-of-freedom reference J phi'' = -G cos(phi). -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="N four-bar ladder, N = {n}"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{{0, -9.81, 0}}"/>
    <ParameterList name="Bodies">
{bodies}    </ParameterList>
    <ParameterList name="Joints">
{joints}    </ParameterList>
    <ParameterList name="Loop Joints">
{loops}    </ParameterList>
  </ParameterList>
  <ParameterList name="Constraint Stabilization">
    <Parameter name="Baumgarte Alpha" type="double" value="{baumgarte:.17g}"/>
    <Parameter name="Baumgarte Beta" type="double" value="{baumgarte:.17g}"/>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="{final_time:.17g}"/>
    <Parameter name="Absolute Tolerance" type="double" value="{tolerance:.17g}"/>
    <Parameter name="Relative Tolerance" type="double" value="{tolerance:.17g}"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="{output_interval:.17g}"/>
    <Parameter name="Progress Interval" type="double" value="0"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="{solver}"/>
  </ParameterList>
</ParameterList>
'''


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int)
    ap.add_argument("-o", "--output")
    ap.add_argument("--final-time", type=float, default=5.0)
    ap.add_argument("--output-interval", type=float, default=0.05)
    ap.add_argument("--tolerance", type=float, default=1e-10)
    ap.add_argument("--solver", default="Direct")
    ap.add_argument("--baumgarte", type=float, default=50.0, help="Baumgarte's alpha and beta [1/s]")
    a = ap.parse_args()
    if a.n < 1:
        sys.exit("four-bar-ladder.py: N must be at least 1")
    text = deck(a.n, a.final_time, a.solver, a.output_interval, a.tolerance, a.baumgarte)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
