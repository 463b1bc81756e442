<!-- A spatial closed chain: five unit rods on revolute joints with skew axes, from ground, the last rod's tip held to ground by a spherical loop joint (5 - 3 = 2 degrees of freedom, no redundant constraint). -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="spatial closed chain"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="link1">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833333333333, 0.0833333333333, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="link2">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833333333333, 0.0833333333333, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="link3">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833333333333, 0.0833333333333, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="link4">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833333333333, 0.0833333333333, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="link5">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833333333333, 0.0833333333333, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="hinge1">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="link1"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 0, 1}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, 0.5}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.4}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0.5}"/>
      </ParameterList>
      <ParameterList name="hinge2">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="link1"/>
        <Parameter name="Child" type="string" value="link2"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-0.7}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0}"/>
      </ParameterList>
      <ParameterList name="hinge3">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="link2"/>
        <Parameter name="Child" type="string" value="link3"/>
        <Parameter name="Axis" type="Array(double)" value="{1, 0, 1}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.5}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0}"/>
      </ParameterList>
      <ParameterList name="hinge4">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="link3"/>
        <Parameter name="Child" type="string" value="link4"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 1}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.9}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0}"/>
      </ParameterList>
      <ParameterList name="hinge5">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="link4"/>
        <Parameter name="Child" type="string" value="link5"/>
        <Parameter name="Axis" type="Array(double)" value="{1, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-0.3}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loop Joints">
      <ParameterList name="ball to ground">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="link5"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{2.22624765914, 3.23771807658, 2.01316619934}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{1, 0, 0}"/>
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
