<!-- The branched tree deck cut at the shoulder, the ball and the shaft joints (cuts below
     any body, not only terminal ones), solved with GMRES + ILUT. A branched tree with mixed joints: a trunk on a universal joint carries a
     revolute arm with a prismatic slider and a cylindrical sleeve, a spherical
     pendulum, a planar puck and a welded weight; a joint spring, a damper, a
     tabulated joint torque and a point-to-point spring-damper tie it together. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="branched tree, mixed joint types, cut below three bodies"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="trunk">
        <Parameter name="Mass" type="double" value="4.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, 0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.35, 0.35, 0.02, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="arm">
        <Parameter name="Mass" type="double" value="1.5"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.4, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.005, 0.08, 0.08, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="slider">
        <Parameter name="Mass" type="double" value="0.5"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.002, 0.002, 0.002, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="sleeve">
        <Parameter name="Mass" type="double" value="0.3"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.001, 0.0015, 0.0002, 0, 0}"/>
      </ParameterList>
      <ParameterList name="bob">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.6}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.01, 0.012, 0.008, 0.001, 0, 0.0005}"/>
      </ParameterList>
      <ParameterList name="puck">
        <Parameter name="Mass" type="double" value="0.8"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.004, 0.004, 0.007, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="weight">
        <Parameter name="Mass" type="double" value="2.0"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.01, 0.01, 0.01, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="base">
        <Parameter name="Type" type="string" value="Universal"/>
        <Parameter name="Child" type="string" value="trunk"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.1, -0.05}"/>
        <Parameter name="Stiffness" type="double" value="60"/>
        <Parameter name="Damping" type="double" value="0.5"/>
      </ParameterList>
      <ParameterList name="shoulder">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="trunk"/>
        <Parameter name="Child" type="string" value="arm"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, 1}"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 0, 1}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{1.0}"/>
        <ParameterList name="Force Table">
          <Parameter name="Times" type="Array(double)" value="{0, 0.5, 1.0, 1.5}"/>
          <Parameter name="Values" type="Array(double)" value="{0, 0.8, 0, 0}"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="rail">
        <Parameter name="Type" type="string" value="Prismatic"/>
        <Parameter name="Parent" type="string" value="arm"/>
        <Parameter name="Child" type="string" value="slider"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.3, 0, 0}"/>
        <Parameter name="Axis" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Stiffness" type="double" value="40"/>
        <Parameter name="Damping" type="double" value="0.2"/>
      </ParameterList>
      <ParameterList name="shaft">
        <Parameter name="Type" type="string" value="Cylindrical"/>
        <Parameter name="Parent" type="string" value="arm"/>
        <Parameter name="Child" type="string" value="sleeve"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.8, 0, 0}"/>
        <Parameter name="Axis" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{3.0, 0.0}"/>
        <Parameter name="Stiffness" type="double" value="30"/>
      </ParameterList>
      <ParameterList name="ball">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="trunk"/>
        <Parameter name="Child" type="string" value="bob"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0.2, 0.8}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.98, 0.2, 0, 0}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0, 0.5, 1.0}"/>
      </ParameterList>
      <ParameterList name="table">
        <Parameter name="Type" type="string" value="Planar"/>
        <Parameter name="Parent" type="string" value="trunk"/>
        <Parameter name="Child" type="string" value="puck"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, -0.2, 0.3}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0.2, -0.1, 2.0}"/>
        <Parameter name="Stiffness" type="double" value="20"/>
      </ParameterList>
      <ParameterList name="bolt">
        <Parameter name="Type" type="string" value="Weld"/>
        <Parameter name="Parent" type="string" value="trunk"/>
        <Parameter name="Child" type="string" value="weight"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.1, 0, 0.2}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loads">
      <ParameterList name="Point-to-Point">
        <ParameterList name="tether">
          <Parameter name="Body A" type="string" value="ground"/>
          <Parameter name="Point A" type="Array(double)" value="{1.0, 0, 1.0}"/>
          <Parameter name="Body B" type="string" value="arm"/>
          <Parameter name="Point B" type="Array(double)" value="{0.8, 0, 0}"/>
          <Parameter name="Free Length" type="double" value="0.3"/>
          <Parameter name="Stiffness" type="double" value="50"/>
          <Parameter name="Damping" type="double" value="1.0"/>
        </ParameterList>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="List"/>
    <Parameter name="Joints" type="Array(string)" value="{shoulder, bal, shaft}"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="GMRES"/>
    <Parameter name="Convergence Tolerance" type="double" value="1e-12"/>
  </ParameterList>
  <ParameterList name="Preconditioner">
    <Parameter name="Type" type="string" value="ILUT"/>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="3.0"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-9"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-9"/>
  </ParameterList>
</ParameterList>
