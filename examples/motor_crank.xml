<!-- A two-link arm on horizontal revolute joints, hanging at rest under gravity, whose shoulder a DC
     motor drives (examples/pike_motor_crank.cpp and pike_split_ranks.cpp couple Catena with the
     motor's circuit through Pike; the motor is not in this deck, its torque arrives as the
     shoulder's joint force). Upper link: a 0.3 m rod of 0.5 kg; lower link: a 0.2 m rod of 0.25 kg
     on a lightly damped elbow. The elbow is cut (two balanced subchains, Gamma F_c = Psi solved
     directly), so that under mpirun two ranks share the arm, one subchain each, and one rank
     gives the same motion to rounding. Fixed-step Runge-Kutta 4: every coupling step of the
     examples is integrated with the same 1 ms steps. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="motor-driven two-link arm"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="upper">
        <Parameter name="Mass" type="double" value="0.5"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.15}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.00375, 0.00375, 0.0001, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="lower">
        <Parameter name="Mass" type="double" value="0.25"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, -0.1}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.000833333333333333, 0.000833333333333333, 0.00005, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="shoulder">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="upper"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
      </ParameterList>
      <ParameterList name="elbow">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="upper"/>
        <Parameter name="Child" type="string" value="lower"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0, 0, -0.3}"/>
        <Parameter name="Damping" type="double" value="0.005"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Method" type="string" value="Runge-Kutta 4"/>
    <Parameter name="Time Step" type="double" value="0.001"/>
    <Parameter name="Final Time" type="double" value="1.0"/>
  </ParameterList>
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="Balanced"/>
    <Parameter name="Subchains" type="int" value="2"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="Direct"/>
  </ParameterList>
</ParameterList>
