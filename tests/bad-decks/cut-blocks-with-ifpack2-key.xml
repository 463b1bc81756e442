<!-- A simple pendulum: a 1 kg bob 0.5 m below a horizontal pivot, released at 0.5 rad.
     qdd = -m g l sin(q) / (I + m l^2). -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="simple pendulum"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="bob">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.001, 0.001, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="pivot">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="bob"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.5}"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Method" type="string" value="Dormand-Prince 5"/>
    <Parameter name="Final Time" type="double" value="5.0"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-10"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-10"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="0.01"/>
  </ParameterList>
  <ParameterList name="Preconditioner">
    <Parameter name="Type" type="string" value="CUT BLOCKS"/>
    <Parameter name="relaxation: sweeps" type="int" value="2"/>
  </ParameterList>
</ParameterList>
