#include <gtest/gtest.h>

#include <cmath>

#include "Dynamics_Integrator.hpp"
#include "Dynamics_Recursive.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using namespace catena::dynamics;
using model::JointType;

namespace {

std::vector<double> stateOf(const std::vector<double>& q, const std::vector<double>& v)
{
  std::vector<double> x = q;
  x.insert(x.end(), v.begin(), v.end());
  return x;
}

double energyAt(const Model& m, RecursiveDynamics& rec, const std::vector<double>& x)
{
  std::vector<double> qdd(m.nv());
  rec.accelerations(0.0, x.data(), x.data() + m.nq(), qdd.data());
  return computeEnergy(m, x.data(), rec.kinematics()).total();
}

// a conservative spatial chain: random revolute axes, gravity, no loads
Model conservativeChain(int nbody, JointType type = JointType::Revolute)
{
  test::RandomTreeOptions o;
  o.nbody = nbody;
  o.types = {type};
  o.branching = 0.0;
  o.loads = false;
  o.seed = 11;
  return test::randomTree(o);
}

}  // namespace

// Energy is conserved by the adaptive integrator at tight tolerance: a
// 10-body chain swinging under gravity for 10 s.
TEST(Integrator, TenBodyChainConservesEnergyOverTenSeconds)
{
  const Model m = conservativeChain(10);
  RecursiveDynamics rec(m);
  IntegratorOptions opt;
  opt.method = IntegratorOptions::Method::DormandPrince5;
  opt.absTol = opt.relTol = 1e-13;
  opt.timeStep = 1e-4;
  Integrator integ(m, rec, opt);
  std::vector<double> q(m.nq(), 0.4), v(m.nv(), 0.0);
  std::vector<double> x = stateOf(q, v);
  const double e0 = energyAt(m, rec, x);
  double t = 0.0, worst = 0.0, scale = 0.0;
  // the energy scale: potential swing of the chain (e0 alone may be near zero)
  for (int k = 0; k < m.nbody(); ++k) scale += m.body(k).mass * m.gravity().norm();
  for (int i = 1; i <= 100; ++i) {
    integ.advance(t, x, 0.1 * i);
    worst = std::max(worst, std::abs(energyAt(m, rec, x) - e0));
  }
  EXPECT_DOUBLE_EQ(t, 10.0);
  EXPECT_LT(worst / scale, 1e-8) << "steps " << integ.stats().steps;
  RecordProperty("relative_energy_drift", std::to_string(worst / scale));
}

// RK4 is fourth order: halving the step cuts the error about 16 times.
TEST(Integrator, RungeKutta4ConvergesAtFourthOrder)
{
  const Model m = conservativeChain(3);
  RecursiveDynamics rec(m);
  auto runWith = [&](double h) {
    IntegratorOptions opt;
    opt.method = IntegratorOptions::Method::RungeKutta4;
    opt.timeStep = h;
    Integrator integ(m, rec, opt);
    std::vector<double> x = stateOf(std::vector<double>(m.nq(), 0.5), std::vector<double>(m.nv(), 0.0));
    double t = 0.0;
    integ.advance(t, x, 1.0);
    return x;
  };
  const auto ref = runWith(1e-4), a = runWith(0.02), b = runWith(0.01);
  double ea = 0, eb = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ea = std::max(ea, std::abs(a[i] - ref[i]));
    eb = std::max(eb, std::abs(b[i] - ref[i]));
  }
  EXPECT_GT(ea / eb, 12.0);
  EXPECT_LT(ea / eb, 20.0);
}

// A torque-free tumbling body: momentum is conserved and the quaternion stays unit.
TEST(Integrator, FreeBodyConservesMomentumAndQuaternionNorm)
{
  model::ModelBuilder b;
  model::Body body;
  body.name = "brick";
  body.mass = 3.0;
  body.com = Vec3(0.1, -0.2, 0.05);
  body.inertia = Vec3(0.1, 0.25, 0.3).asDiagonal();
  b.addBody(body);
  model::Joint j;
  j.name = "float";
  j.type = JointType::Free;
  j.child = 0;
  b.addJoint(j);
  const Model m = b.build();
  RecursiveDynamics rec(m);
  IntegratorOptions opt;
  opt.absTol = opt.relTol = 1e-12;
  Integrator integ(m, rec, opt);
  std::vector<double> x = {0, 0, 0, 1, 0, 0, 0, 0.3, 4.0, -1.0, 0.5, 0.2, -0.1};
  std::vector<double> qdd(6);
  rec.accelerations(0, x.data(), x.data() + 7, qdd.data());
  const Momentum p0 = computeMomentum(m, rec.kinematics());
  const double e0 = computeEnergy(m, x.data(), rec.kinematics()).kinetic;
  double t = 0.0;
  integ.advance(t, x, 5.0);
  rec.accelerations(t, x.data(), x.data() + 7, qdd.data());
  const Momentum p1 = computeMomentum(m, rec.kinematics());
  EXPECT_LT((p1.linear - p0.linear).norm(), 1e-9);
  EXPECT_LT((p1.angular - p0.angular).norm(), 1e-8 * p0.angular.norm());
  EXPECT_NEAR(computeEnergy(m, x.data(), rec.kinematics()).kinetic, e0, 1e-9 * e0);
  EXPECT_NEAR(Eigen::Vector4d(x[3], x[4], x[5], x[6]).norm(), 1.0, 1e-14);
}

// A specified joint follows its function exactly while the rest moves freely.
TEST(Integrator, SpecifiedJointFollowsItsFunction)
{
  model::ModelBuilder b;
  for (const char* n : {"crank", "arm"}) {
    model::Body body;
    body.name = n;
    body.com = Vec3(0.5, 0, 0);
    b.addBody(body);
  }
  model::Joint j0, j1;
  j0.name = "drive";
  j0.child = 0;
  j1.name = "free";
  j1.parent = 0;
  j1.child = 1;
  j1.inParent.p = Vec3(1, 0, 0);
  b.addJoint(j0, Vec3::UnitY());
  b.addJoint(j1, Vec3::UnitY());
  b.setGravity(Vec3(0, 0, -9.81));
  model::PrescribedMotion pm;
  pm.coordinate.resize(1);
  pm.coordinate[0].polynomial = {0.0, 2.0};  // constant rate 2 rad/s
  b.setPrescribedMotion(0, pm);
  const Model m = b.build();
  RecursiveDynamics rec(m);
  Integrator integ(m, rec, IntegratorOptions{});
  std::vector<double> x = {0.0, 0.3, 2.0, 0.0};
  double t = 0.0;
  integ.advance(t, x, 1.5);
  EXPECT_NEAR(x[0], 3.0, 1e-12);
  EXPECT_NEAR(x[2], 2.0, 1e-12);
  EXPECT_NE(x[1], 0.3);
}
