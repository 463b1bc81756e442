<!-- A planar double pendulum of two slender rods (1 m, 1 kg), released from rest: chaotic. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="double pendulum"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="upper">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0833, 0.0833, 0.001, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="lower">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0833, 0.0833, 0.001, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="shoulder">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="upper"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{2.0}"/>
      </ParameterList>
      <ParameterList name="elbow">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="upper"/>
        <Parameter name="Child" type="string" value="lower"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, -1}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.5}"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="10.0"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-11"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-11"/>
  </ParameterList>
</ParameterList>
