<!-- Andrews' squeezing mechanism, the seven-body mechanism of Schiehlen's
     benchmark collection (Giles 1978, Manning 1981; Hairer & Wanner, Solving
     ODEs II, sec. VII.7, and the IVP test set's "andrews"): seven planar
     bodies, seven hinges, three loops meeting at point F, a spring between C
     and point D of K3, a constant driving torque on the crank K1, no gravity.

     Geometry from the problem's published constraint equations (SI units,
     the plane x-y, every hinge about z; the test set's parameter names):
       K1 hinges on ground at O = (0, 0) with angle beta; K2 on K1 at
       (rr, 0), relative angle Theta; F is K2's point (-d, 0).
       K3 hinges on ground at B = (xb, yb) with angle gamma; F is K3's
       point (0, -ss), the spring's end D its point (sd, -sc).
       K5 hinges on ground at A = (xa, ya) with angle delta; K4 on K5 at
       (zt, 0), relative angle Phi; F is K4's point (0, -e).
       K7 hinges on A with angle epsilon; K6 on K7 at (0, -u), relative
       angle Omega; F is K6's point (zf, 0).
     so that each joint coordinate is the test set's angle. Mass centers:
     K1 (ra, 0), K2 (-da, 0), K4 (0, -(e - ea)), K6 (zf - fa, 0), at the
     distances the published mass matrix gives; K3, K5 and K7 turn about
     fixed hinges, where only the distance of the mass center counts (no
     gravity): (sa, sb), (ta, tb), (ua, ub). Inertias are the central i1..i7
     (the planar motion sees only Izz). Spring: c0 = 4530 N/m, free length
     l0 = 0.07785 m from C = (xc, yc) to D. Torque mom = 0.033 N m on beta.
     The three loops close with spatial revolute joints at F: Gamma has 15
     rows of rank 6 (each planar loop repeats 3 constraints).
     Solver: 'Direct' (sparse, the 9 redundant rows dropped and each loop's
     rows turned onto its own row space; with the rows kept as detected at
     t = 0 it stopped at t = 0.011 s, where they turn nearly parallel).
     Initial state: the test set's consistent angles, at rest. Its reference
     at t = 0.03 s (PSIDE at 1e-14; tests/seven_body_test.py):
       beta 15.81077119629904, Theta -15.75637105984298,
       gamma 0.04082224013073101, Phi -0.5347301163226948,
       delta 0.5244099658805304, Omega 0.5347301163226948,
       epsilon 1.048080741042263. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="Andrews' squeezing mechanism (seven-body mechanism)"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, 0}"/>
    <ParameterList name="Bodies">
      <ParameterList name="K1">
        <Parameter name="Mass" type="double" value="0.04325"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.00092, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{2.194e-6, 2.194e-6, 2.194e-6, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="K2">
        <Parameter name="Mass" type="double" value="0.00365"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{-0.0115, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{4.410e-7, 4.410e-7, 4.410e-7, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="K3">
        <Parameter name="Mass" type="double" value="0.02373"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.01874, 0.01043, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{5.255e-6, 5.255e-6, 5.255e-6, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="K4">
        <Parameter name="Mass" type="double" value="0.00706"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, -0.00579, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{5.667e-7, 5.667e-7, 5.667e-7, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="K5">
        <Parameter name="Mass" type="double" value="0.07050"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.02308, 0.00916, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{1.169e-5, 1.169e-5, 1.169e-5, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="K6">
        <Parameter name="Mass" type="double" value="0.00706"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.00579, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{5.667e-7, 5.667e-7, 5.667e-7, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="K7">
        <Parameter name="Mass" type="double" value="0.05498"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.01228, 0.00449, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{1.912e-5, 1.912e-5, 1.912e-5, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="beta">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="K1"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-0.0617138900142764496358948458001}"/>
        <Parameter name="Force" type="Array(double)" value="{0.033}"/>
      </ParameterList>
      <ParameterList name="Theta">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="K1"/>
        <Parameter name="Child" type="string" value="K2"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.007, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0}"/>
      </ParameterList>
      <ParameterList name="gamma">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="K3"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{-0.03635, 0.03273, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.455279819163070380255912382449}"/>
      </ParameterList>
      <ParameterList name="delta">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="K5"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{-0.06934, -0.00227, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.487364979543842550225598953530}"/>
      </ParameterList>
      <ParameterList name="Phi">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="K5"/>
        <Parameter name="Child" type="string" value="K4"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.04, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.222668390165885884674473185609}"/>
      </ParameterList>
      <ParameterList name="epsilon">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="K7"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{-0.06934, -0.00227, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{1.23054744454982119249735015568}"/>
      </ParameterList>
      <ParameterList name="Omega">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="K7"/>
        <Parameter name="Child" type="string" value="K6"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, -0.04, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-0.222668390165885884674473185609}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loop Joints">
      <ParameterList name="F K2-K3">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="K2"/>
        <Parameter name="Child" type="string" value="K3"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{-0.028, 0, 0}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{0, -0.035, 0}"/>
      </ParameterList>
      <ParameterList name="F K2-K4">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="K2"/>
        <Parameter name="Child" type="string" value="K4"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{-0.028, 0, 0}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{0, -0.02, 0}"/>
      </ParameterList>
      <ParameterList name="F K2-K6">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="K2"/>
        <Parameter name="Child" type="string" value="K6"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{-0.028, 0, 0}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{0.02, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loads">
      <ParameterList name="Point-to-Point">
        <ParameterList name="spring">
          <Parameter name="Body A" type="string" value="ground"/>
          <Parameter name="Point A" type="Array(double)" value="{0.014, 0.072, 0}"/>
          <Parameter name="Body B" type="string" value="K3"/>
          <Parameter name="Point B" type="Array(double)" value="{0.02, -0.018, 0}"/>
          <Parameter name="Free Length" type="double" value="0.07785"/>
          <Parameter name="Stiffness" type="double" value="4530"/>
        </ParameterList>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="0.03"/>
    <Parameter name="Time Step" type="double" value="1e-6"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-12"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-12"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="0.001"/>
    <Parameter name="Progress Interval" type="double" value="0"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="Direct"/>
  </ParameterList>
</ParameterList>
