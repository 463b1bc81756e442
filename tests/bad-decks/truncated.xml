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
        <Parameter name="Type" type="string" value="Rev