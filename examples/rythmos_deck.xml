<!-- A spatial triple pendulum of three slender rods (1 m, 1 kg) on revolute joints, the last turned
     about another axis, with a damped elbow and a sprung wrist; fixed-step RK4 for 0.5 s. Scalar
     coordinates only, so Rythmos' explicit RK4 and Catena's own follow the same trajectory
     (examples/rythmos_integration.cpp). -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="triple pendulum for Rythmos"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="upper">
        <Parameter name="Mass" type="double" value="1.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.5}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.0833, 0.0833, 0.001, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="middle">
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
        <Parameter name="Initial Position" type="Array(double)" value="{1.2}"/>
      </ParameterList>
      <ParameterList name="elbow">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="upper"/>
        <Parameter name="Child" type="string" value="middle"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, -1}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.5}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{-1.0}"/>
        <Parameter name="Damping" type="double" value="0.05"/>
      </ParameterList>
      <ParameterList name="wrist">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="middle"/>
        <Parameter name="Child" type="string" value="lower"/>
        <Parameter name="Axis" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, -1}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.3}"/>
        <Parameter name="Stiffness" type="double" value="2.0"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Method" type="string" value="Runge-Kutta 4"/>
    <Parameter name="Time Step" type="double" value="1e-3"/>
    <Parameter name="Final Time" type="double" value="0.5"/>
  </ParameterList>
  <!-- one subchain per rank: on 2 ranks the middle joint is cut and each
       rank integrates its own subchain's share of the state -->
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="Balanced"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Convergence Tolerance" type="double" value="1e-13"/>
  </ParameterList>
</ParameterList>
