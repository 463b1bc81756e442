<!-- A tree with two loops: a beam turning about a vertical axis carries two arms (spherical shoulder, revolute elbow); the arms' forearms are joined tip to tip by a spherical 'bridge' and one forearm is tied to ground by a spherical 'anchor'. Tree: 1 + 2 x (3 + 1) = 9 speeds; loops: 6 constraints. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="tree with loops"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="beam">
        <Parameter name="Mass" type="double" value="2"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.002, 0.666666666667, 0.666666666667, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="upper A">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0833333333333, 0.0833333333333, 0.001, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="lower A">
        <Parameter name="Mass" type="double" value="0.8"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.4, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0008, 0.0426666666667, 0.0426666666667, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="upper B">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0833333333333, 0.0833333333333, 0.001, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="lower B">
        <Parameter name="Mass" type="double" value="0.8"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{-0.4, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0008, 0.0426666666667, 0.0426666666667, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="yaw">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="beam"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 0, 1}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, 2}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0.3}"/>
      </ParameterList>
      <ParameterList name="shoulder A">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="beam"/>
        <Parameter name="Child" type="string" value="upper A"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.2, 0, 0}"/>
      </ParameterList>
      <ParameterList name="elbow A">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="upper A"/>
        <Parameter name="Child" type="string" value="lower A"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, -1}"/>
      </ParameterList>
      <ParameterList name="shoulder B">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="beam"/>
        <Parameter name="Child" type="string" value="upper B"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1.8, 0, 0}"/>
      </ParameterList>
      <ParameterList name="elbow B">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="upper B"/>
        <Parameter name="Child" type="string" value="lower B"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, -1}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loop Joints">
      <ParameterList name="bridge">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="lower A"/>
        <Parameter name="Child" type="string" value="lower B"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.8, 0, 0}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{-0.8, 0, 0}"/>
      </ParameterList>
      <ParameterList name="anchor">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="lower B"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1.4, 0, 1}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{-0.4, 0, 0}"/>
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
