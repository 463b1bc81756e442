// The planar four-bar of Peer_FourBar.hpp in Simbody: three pins from ground
// (crank, coupler, rocker) and the loop closed by a Constraint::Ball holding
// the rocker's tip at ground point D. The ball's out-of-plane equation is
// redundant for a planar loop; Simbody's constraint solve takes the
// minimum-norm multipliers, so its z force is zero.
//
// Compiled without NDEBUG, like Peer_Simbody.cpp.
#include <Simbody.h>

#include "Peer_FourBar.hpp"

namespace catena::bench::peers {

namespace {

SimTK::Body::Rigid linkBody(const FourBarLink& link)
{
  const SimTK::Vec3 com(0.5 * link.length, 0.0, 0.0);
  const SimTK::Inertia central(link.principalMoments[0], link.principalMoments[1], link.principalMoments[2]);
  return SimTK::Body::Rigid(SimTK::MassProperties(link.mass, com, central.shiftFromMassCenter(com, link.mass)));
}

}  // namespace

FourBarDynamics simbodyFourBarDynamics(const FourBar& fb, const FourBarState& s)
{
  using SimTK::Transform;
  using SimTK::Vec3;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::UniformGravity gravity(forces, matter, Vec3(fb.gravity[0], fb.gravity[1], fb.gravity[2]));

  SimTK::MobilizedBody::Pin crank(matter.updGround(), Transform(), linkBody(fb.links[0]), Transform());
  SimTK::MobilizedBody::Pin coupler(crank, Transform(Vec3(fb.links[0].length, 0, 0)), linkBody(fb.links[1]),
                                    Transform());
  SimTK::MobilizedBody::Pin rocker(coupler, Transform(Vec3(fb.links[1].length, 0, 0)), linkBody(fb.links[2]),
                                   Transform());
  SimTK::Constraint::Ball loop(matter.updGround(), Vec3(fb.groundLength, 0, 0), rocker,
                               Vec3(fb.links[2].length, 0, 0));

  SimTK::State state = system.realizeTopology();
  const SimTK::MobilizedBody::Pin* pins[3] = {&crank, &coupler, &rocker};
  for (int i = 0; i < 3; ++i) {
    pins[i]->setOneQ(state, 0, s.q[i]);
    pins[i]->setOneU(state, 0, s.qdot[i]);
  }
  system.realize(state, SimTK::Stage::Acceleration);

  FourBarDynamics out;
  for (int i = 0; i < 3; ++i) out.qdd[i] = pins[i]->getOneUDot(state, 0);
  // Simbody 3.7's "reaction force on body 2" is the force body 2 exerts on the
  // constraint: the force on the rocker is its negative (the dense KKT in
  // Peer_SimbodyFourBar_test.cpp has the opposite sign otherwise)
  const Vec3 F = -(rocker.getBodyRotation(state) * loop.getBallReactionForceOnBody2(state));
  const Vec3 lambda = loop.getMultipliers(state);
  const Vec3 aErr = loop.getAccelerationErrors(state);
  for (int i = 0; i < 3; ++i) {
    out.loopForceOnRocker[i] = F[i];
    out.multipliers[i] = lambda[i];
    out.accelerationError = std::max(out.accelerationError, std::abs(aErr[i]));
  }
  return out;
}

}  // namespace catena::bench::peers
