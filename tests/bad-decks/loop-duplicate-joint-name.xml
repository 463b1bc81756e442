<!-- A planar four-bar linkage (crank 1 m, coupler 3 m, rocker 2.5 m, ground 3 m:
     a Grashof crank-rocker) swinging under gravity. The tree is crank + coupler
     on one hinge and the rocker on another; the loop is closed by a revolute
     loop joint between the coupler's tip and the rocker's tip. A spatial
     revolute closing a planar loop repeats three constraints that the parallel
     hinges already enforce: Gamma has rank 2 of 5, and Catena says so once
     and uses the minimum-norm loads (the accelerations are unique). -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="planar four-bar linkage"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="crank">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833, 0.0833, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="coupler">
        <Parameter name="Mass" type="double" value="3.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{1.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.003, 2.25, 2.25, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="rocker">
        <Parameter name="Mass" type="double" value="2.5"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{1.25, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0025, 1.302, 1.302, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="crank hinge">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="crank"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-1.0472}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{3.0}"/>
      </ParameterList>
      <ParameterList name="crank-coupler">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="crank"/>
        <Parameter name="Child" type="string" value="coupler"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.4712}"/>
      </ParameterList>
      <ParameterList name="rocker hinge">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="rocker"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{3, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-1.5644}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loop Joints">
      <ParameterList name="crank hinge">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="coupler"/>
        <Parameter name="Child" type="string" value="rocker"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{3, 0, 0}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{2.5, 0, 0}"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="10.0"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-10"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-10"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="Direct"/>
  </ParameterList>
</ParameterList>
