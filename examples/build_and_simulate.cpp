// Catena as a library: build a model in code, evaluate the dynamics with both
// formulations, integrate it and watch the energy.
//
//   ./build/examples/build_and_simulate
#include <cstdio>

#include <catena/Dynamics_Integrator.hpp>
#include <catena/Dynamics_MassMatrix.hpp>
#include <catena/Dynamics_Recursive.hpp>
#include <catena/Model_Model.hpp>

using namespace catena;

int main()
{
  // a three-link spatial arm: universal shoulder, revolute elbow, spherical wrist
  model::ModelBuilder b;
  for (const char* name : {"upper", "fore", "hand"}) {
    model::Body body;
    body.name = name;
    body.mass = 2.0;
    body.com = spatial::Vec3(0.25, 0.0, 0.0);
    body.inertia = spatial::Vec3(0.002, 0.04, 0.04).asDiagonal();
    b.addBody(body);
  }
  model::Joint shoulder, elbow, wrist;
  shoulder.name = "shoulder";
  shoulder.type = model::JointType::Universal;
  shoulder.child = 0;
  elbow.name = "elbow";
  elbow.parent = 0;
  elbow.child = 1;
  elbow.inParent.p = spatial::Vec3(0.5, 0.0, 0.0);
  wrist.name = "wrist";
  wrist.type = model::JointType::Spherical;
  wrist.parent = 1;
  wrist.child = 2;
  wrist.inParent.p = spatial::Vec3(0.5, 0.0, 0.0);
  b.addJoint(shoulder);
  b.addJoint(elbow, spatial::Vec3(0.0, 1.0, 0.0));
  b.addJoint(wrist);
  b.setGravity(spatial::Vec3(0.0, 0.0, -9.81));
  const model::Model m = b.build();

  // state: q = [a, b | elbow | quaternion], v = [adot, bdot | elbow rate | wrist omega]
  std::vector<double> x = {0.3, -0.2, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.2, 0.0, 3.0};
  dynamics::RecursiveDynamics recursive(m);
  dynamics::MassMatrixDynamics dense(m);
  std::vector<double> a(m.nv()), c(m.nv());
  recursive.accelerations(0.0, x.data(), x.data() + m.nq(), a.data());
  dense.accelerations(0.0, x.data(), x.data() + m.nq(), c.data());
  std::printf("%-10s %22s %22s\n", "speed", "O(n) recursion", "O(n^3) mass matrix");
  for (int i = 0; i < m.nv(); ++i) std::printf("%-10d %22.15g %22.15g\n", i, a[i], c[i]);

  dynamics::IntegratorOptions opt;
  opt.absTol = opt.relTol = 1e-10;
  dynamics::Integrator integrator(m, recursive, opt);
  double t = 0.0;
  for (int i = 0; i <= 4; ++i) {
    if (i > 0) integrator.advance(t, x, 0.5 * i);
    recursive.accelerations(t, x.data(), x.data() + m.nq(), a.data());
    const dynamics::Energy e = dynamics::computeEnergy(m, x.data(), recursive.kinematics());
    std::printf("t = %.1f s  energy %.12f J  (%lld steps)\n", t, e.total(),
                static_cast<long long>(integrator.stats().steps));
  }
  return 0;
}
