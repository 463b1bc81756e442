<!-- The full descriptor method (paper section III.B) on the Fig. 4 chain with N = 32: identical unit bodies (mass 1, principal
     inertias 1, length 1) joined by arbitrarily oriented revolute joints. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="32-body spatial chain, full descriptor (every joint cut), Jacobi CG"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Generators">
      <ParameterList name="link">
        <Parameter name="Kind" type="string" value="Chain"/>
        <Parameter name="Bodies" type="int" value="32"/>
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
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="All"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="Pseudo Block CG"/>
    <Parameter name="Convergence Tolerance" type="double" value="1e-12"/>
    <Parameter name="Hold Order" type="int" value="2"/>
  </ParameterList>
  <ParameterList name="Preconditioner">
    <Parameter name="Type" type="string" value="RELAXATION"/>
    <Parameter name="relaxation: type" type="string" value="Jacobi"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="0.02"/>
  </ParameterList>
</ParameterList>
