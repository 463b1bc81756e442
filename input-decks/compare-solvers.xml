<!-- Solver comparison (catena compare) on the paper's Fig. 4 chain with N = 128: identical unit
     bodies joined by arbitrarily oriented revolute joints. The deck's own cut set is 8 balanced
     subchains with a direct solve; "Compare" lists hand-written configurations and a sweep
     (Pseudo Block CG + Jacobi at hold orders 0-2, on the full descriptor and on the hybrid cut).
     One configuration is capped at 5 iterations to show how a failure is reported. With Debian's
     Trilinos 13.2, MINRES fails on its first warm-started solve here (it stalls near a relative
     residual of 5e-8, with any preconditioner or hold order) and is reported as failed.
     `catena run` ignores "Compare"; `catena compare` replays the run's trajectory, 163 evaluations. -->
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="128-body spatial chain: Gamma solver comparison"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, 0, -9.81}"/>
    <ParameterList name="Generators">
      <ParameterList name="link">
        <Parameter name="Kind" type="string" value="Chain"/>
        <Parameter name="Bodies" type="int" value="128"/>
        <Parameter name="Joint Type" type="string" value="Revolute"/>
        <Parameter name="Axis Pattern" type="string" value="Random"/>
        <Parameter name="Seed" type="int" value="4"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.2}"/>
        <Parameter name="Initial Position Pattern" type="string" value="Random"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Method" type="string" value="Dormand-Prince 5"/>
    <Parameter name="Final Time" type="double" value="0.25"/>
    <Parameter name="Absolute Tolerance" type="double" value="1e-8"/>
    <Parameter name="Relative Tolerance" type="double" value="1e-8"/>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Interval" type="double" value="0.01"/>
  </ParameterList>
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="Balanced"/>
    <Parameter name="Subchains" type="int" value="8"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="Direct"/>
  </ParameterList>

  <ParameterList name="Compare">
    <ParameterList name="Configurations">
      <ParameterList name="direct-descriptor">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="Direct"/>
        </ParameterList>
        <ParameterList name="Cut Joints">
          <Parameter name="Method" type="string" value="All"/>
        </ParameterList>
      </ParameterList>
      <!-- no Cut Joints: the deck's own (8 balanced subchains) -->
      <ParameterList name="direct-hybrid">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="Direct"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="minres-jacobi-descriptor">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="MINRES"/>
          <Parameter name="Hold Order" type="int" value="1"/>
          <Parameter name="Convergence Tolerance" type="double" value="1e-10"/>
          <Parameter name="Maximum Iterations" type="int" value="500"/>
        </ParameterList>
        <ParameterList name="Preconditioner">
          <Parameter name="Type" type="string" value="RELAXATION"/>
          <Parameter name="relaxation: type" type="string" value="Jacobi"/>
        </ParameterList>
        <ParameterList name="Cut Joints">
          <Parameter name="Method" type="string" value="All"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="gmres-ilut-descriptor">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="GMRES"/>
          <Parameter name="Hold Order" type="int" value="2"/>
          <Parameter name="Convergence Tolerance" type="double" value="1e-10"/>
          <Parameter name="Num Blocks" type="int" value="50"/>
        </ParameterList>
        <ParameterList name="Preconditioner">
          <Parameter name="Type" type="string" value="ILUT"/>
          <Parameter name="fact: ilut level-of-fill" type="double" value="1.0"/>
        </ParameterList>
        <ParameterList name="Cut Joints">
          <Parameter name="Method" type="string" value="All"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="bicgstab-ilut-descriptor">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="BiCGStab"/>
          <Parameter name="Hold Order" type="int" value="2"/>
          <Parameter name="Convergence Tolerance" type="double" value="1e-10"/>
        </ParameterList>
        <ParameterList name="Preconditioner">
          <Parameter name="Type" type="string" value="ILUT"/>
        </ParameterList>
        <ParameterList name="Cut Joints">
          <Parameter name="Method" type="string" value="All"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="cg-chebyshev-descriptor">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="Pseudo Block CG"/>
          <Parameter name="Hold Order" type="int" value="1"/>
          <Parameter name="Convergence Tolerance" type="double" value="1e-10"/>
        </ParameterList>
        <ParameterList name="Preconditioner">
          <Parameter name="Type" type="string" value="CHEBYSHEV"/>
          <Parameter name="chebyshev: degree" type="int" value="2"/>
        </ParameterList>
        <ParameterList name="Cut Joints">
          <Parameter name="Method" type="string" value="All"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="gmres-gauss-seidel-hybrid">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="GMRES"/>
          <Parameter name="Hold Order" type="int" value="1"/>
          <Parameter name="Convergence Tolerance" type="double" value="1e-10"/>
        </ParameterList>
        <ParameterList name="Preconditioner">
          <Parameter name="Type" type="string" value="RELAXATION"/>
          <Parameter name="relaxation: type" type="string" value="Gauss-Seidel"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="cg-capped-descriptor">
        <ParameterList name="Linear Solver">
          <Parameter name="Solver Type" type="string" value="Pseudo Block CG"/>
          <Parameter name="Maximum Iterations" type="int" value="5"/>
        </ParameterList>
        <ParameterList name="Preconditioner">
          <Parameter name="Type" type="string" value="RELAXATION"/>
        </ParameterList>
        <ParameterList name="Cut Joints">
          <Parameter name="Method" type="string" value="All"/>
        </ParameterList>
      </ParameterList>
    </ParameterList>
    <!-- 1 solver x 1 preconditioner x 3 hold orders x 2 cut sets = 6 configurations -->
    <ParameterList name="Sweep">
      <Parameter name="Solver Types" type="Array(string)" value="{Pseudo Block CG}"/>
      <Parameter name="Preconditioner Types" type="Array(string)" value="{Jacobi}"/>
      <Parameter name="Hold Orders" type="Array(int)" value="{0, 1, 2}"/>
      <Parameter name="Cut Methods" type="Array(string)" value="{All, Balanced}"/>
      <ParameterList name="Linear Solver">
        <Parameter name="Convergence Tolerance" type="double" value="1e-10"/>
        <Parameter name="Maximum Iterations" type="int" value="500"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
</ParameterList>
