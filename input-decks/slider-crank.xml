<!-- A slider-crank: crank (1 m) and connecting rod (3 m) on parallel hinges, a 5 kg slider on a prismatic joint with a spring, the rod's end pinned to the slider by a revolute loop joint. Planar, so the spatial loop joint repeats three constraints (Gamma rank 2 of 5, reported once); the loads are minimum-norm, the motion unique. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="slider-crank"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="crank">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.0833333333333, 0.0833333333333, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="rod">
        <Parameter name="Mass" type="double" value="2"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{1.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.002, 1.5, 1.5, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="slider">
        <Parameter name="Mass" type="double" value="5.0"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.05, 0.05, 0.05, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="crank hinge">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="crank"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{-1.0471975512}"/>
        <Parameter name="Initial Velocity" type="Array(double)" value="{4}"/>
      </ParameterList>
      <ParameterList name="wrist pin">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="crank"/>
        <Parameter name="Child" type="string" value="rod"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{1.34004032293}"/>
      </ParameterList>
      <ParameterList name="slide">
        <Parameter name="Type" type="string" value="Prismatic"/>
        <Parameter name="Parent" type="string" value="ground"/>
        <Parameter name="Child" type="string" value="slider"/>
        <Parameter name="Axis" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{3.37228132327}"/>
        <Parameter name="Stiffness" type="double" value="20.0"/>
        <Parameter name="Rest Position" type="Array(double)" value="{3.0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Loop Joints">
      <ParameterList name="gudgeon pin">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Parent" type="string" value="rod"/>
        <Parameter name="Child" type="string" value="slider"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{3, 0, 0}"/>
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
