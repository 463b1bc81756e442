<!-- The paper's Fig. 4 chain with N = 32: identical unit bodies (mass 1, principal
     inertias 1, length 1) joined by arbitrarily oriented revolute joints. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="32-body spatial chain"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Generators">
      <ParameterList name="link">
        <Parameter name="Kind" type="string" value="Chain"/>
        <Parameter name="Bodies" type="int" value="1000000000"/>
        <Parameter name="Joint Type" type="string" value="Revolute"/>
        <Parameter name="Axis Pattern" type="string" value="Random"/>
        <Parameter name="Seed" type="int" value="4"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.2}"/>
        <Parameter name="Initial Position Pattern" type="string" value="Random"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="2.0"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-9"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-9"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="0.02"/>
  </ParameterList>
</ParameterList>
