// Catena's closed loops against Simbody's (Peer_SimbodyFourBar.cpp, itself
// checked against a dense KKT solve): the same planar four-bar as a tree of
// three revolute joints (crank, coupler, rocker) whose rocker tip is held at
// ground point D by a spherical loop-closing joint, like Simbody's
// Constraint::Ball. The loop is planar, so one of the ball's three rows is
// redundant: Catena's minimum-norm loads, like Simbody's, carry no force
// normal to the plane, and then the in-plane force is unique.
#include <gtest/gtest.h>

#include <cstdio>

#include "Dynamics_Hybrid.hpp"
#include "Peer_FourBar.hpp"

using namespace catena;
using namespace catena::bench::peers;

namespace {

model::Model catenaFourBar(const FourBar& fb)
{
  model::ModelBuilder b;
  int parent = -1;
  for (int i = 0; i < 3; ++i) {
    const FourBarLink& l = fb.links[i];
    model::Body body;
    body.name = "link" + std::to_string(i);
    body.mass = l.mass;
    body.com = model::Vec3(l.length / 2, 0, 0);
    body.inertia = model::Vec3(l.principalMoments[0], l.principalMoments[1], l.principalMoments[2]).asDiagonal();
    const int k = b.addBody(body);
    model::Joint j;
    j.name = "hinge" + std::to_string(i);
    j.parent = parent;
    j.child = k;
    if (parent >= 0) j.inParent.p = model::Vec3(fb.links[i - 1].length, 0, 0);
    b.addJoint(j, model::Vec3::UnitZ());
    parent = k;
  }
  model::Joint ball;
  ball.name = "ball at D";
  ball.type = model::JointType::Spherical;
  ball.parent = -1;
  ball.child = parent;
  ball.inParent.p = model::Vec3(fb.groundLength, 0, 0);
  ball.inChild.p = model::Vec3(fb.links[2].length, 0, 0);
  b.addLoopJoint(ball);
  b.setGravity(model::Vec3(fb.gravity[0], fb.gravity[1], fb.gravity[2]));
  return b.build();
}

}  // namespace

TEST(CatenaFourBar, QddAndLoopForceMatchSimbody)
{
  const FourBar fb = crankRockerExample();
  const model::Model m = catenaFourBar(fb);
  double worstQdd = 0.0, worstForce = 0.0;
  for (double crank : {0.0, 0.7, 2.5, -1.9}) {
    const FourBarState s = assembleFourBar(fb, crank, 1.5);
    const FourBarDynamics sim = simbodyFourBarDynamics(fb, s);
    // every cut set: the loop alone, every joint cut as well
    for (const model::CutSet& cuts : {model::CutSet::none(m), model::CutSet::all(m)}) {
      dynamics::DenseCutSolver solver;
      solver.setWarningSink({});
      dynamics::HybridDynamics hyb(m, cuts, solver);
      std::vector<double> qdd(3);
      hyb.accelerations(0.0, s.q.data(), s.qdot.data(), qdd.data());
      const double qddScale = std::max({std::abs(sim.qdd[0]), std::abs(sim.qdd[1]), std::abs(sim.qdd[2]), 1.0});
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(qdd[i], sim.qdd[i], 1e-10 * qddScale) << "crank " << crank;
        worstQdd = std::max(worstQdd, std::abs(qdd[i] - sim.qdd[i]) / qddScale);
      }
      // the loop's load on the rocker (the child), world, about its mass center: its force part
      const spatial::Vec6 F = hyb.cutLoad(cuts.loopCutAt(0));
      const double fScale = std::max({std::abs(sim.loopForceOnRocker[0]), std::abs(sim.loopForceOnRocker[1]), 1.0});
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(F[3 + i], sim.loopForceOnRocker[i], 1e-9 * fScale) << "crank " << crank << " component " << i;
        worstForce = std::max(worstForce, std::abs(F[3 + i] - sim.loopForceOnRocker[i]) / fScale);
      }
      EXPECT_EQ(solver.singularSolves(), 1);  // the redundant row, found and named
    }
  }
  std::printf("Catena vs Simbody four-bar: max relative difference qdd %.2g, loop force %.2g\n", worstQdd, worstForce);
}
