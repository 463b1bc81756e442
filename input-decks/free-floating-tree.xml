<!-- A free-floating satellite: a hub on a 6-DOF free joint with two solar-panel
     booms (revolute) and an antenna on a spherical joint, tumbling without
     gravity. Linear and angular momentum and energy are conserved. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="free-floating tree"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, 0}"/>
    <ParameterList name="Bodies">
      <ParameterList name="hub">
        <Parameter name="Mass" type="double" value="20"/>
        <Parameter name="Inertia" type="Array(double)" value="{2.0, 2.5, 3.0, 0.1, 0, 0}"/>
      </ParameterList>
      <ParameterList name="panel-left">
        <Parameter name="Mass" type="double" value="2"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 1.0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.7, 0.05, 0.7, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="panel-right">
        <Parameter name="Mass" type="double" value="2"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, -1.0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.7, 0.05, 0.7, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="antenna">
        <Parameter name="Mass" type="double" value="0.5"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, 0.4}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.03, 0.03, 0.002, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="orbit">
        <Parameter name="Type" type="string" value="Free"/>
        <Parameter name="Child" type="string" value="hub"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0, 0, 10, 1, 0, 0, 0}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0.2, 0.1, 0.5, 0.3, 0, 0}"/>
      </ParameterList>
      <ParameterList name="left-hinge">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="hub"/>
        <Parameter name="Child" type="string" value="panel-left"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0.5, 0}"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0.8}"/>
      </ParameterList>
      <ParameterList name="right-hinge">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="hub"/>
        <Parameter name="Child" type="string" value="panel-right"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, -0.5, 0}"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{-0.8}"/>
      </ParameterList>
      <ParameterList name="gimbal">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="hub"/>
        <Parameter name="Child" type="string" value="antenna"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, 0.6}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{0.5, -0.3, 2.0}"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="20.0"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-11"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-11"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="0.05"/>
  </ParameterList>
</ParameterList>
