<!-- Specified motion: a crank driven at a steady 2 rad/s (q = 2 t) carries a
     free-swinging arm; the results hold the torque the drive needs
     (joints/driving_force). -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="crank-driven arm"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Bodies">
      <ParameterList name="crank">
        <Parameter name="Center of Mass" type="Array(double)" value="{0.25, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.02, 0.02, 0, 0, 0}"/>
      </ParameterList>
      <ParameterList name="arm">
        <Parameter name="Center of Mass" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.001, 0.08, 0.08, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="drive">
        <Parameter name="Child" type="string" value="crank"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <ParameterList name="Specified Motion">
          <ParameterList name="q0">
            <Parameter name="Polynomial" type="Array(double)" value="{0, 2}"/>
          </ParameterList>
        </ParameterList>
      </ParameterList>
      <ParameterList name="elbow">
        <Parameter name="Parent" type="string" value="crank"/>
        <Parameter name="Child" type="string" value="arm"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.5, 0, 0}"/>
        <Parameter name="Axis" type="Array(double)" value="{0, 1, 0}"/>
        <Parameter name="Damping" type="double" value="0.05"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="5.0"/>
  </ParameterList>
</ParameterList>
