// Catena as a library, the model built in code: the double pendulum of
// input-decks/double-pendulum.xml (two slender 1 m, 1 kg rods on revolute
// joints about y), its qdd at the deck's initial state printed one value
// per line (%.17g) in deck joint order, as `catena accel` prints it. The
// install test compares the two outputs.
//
//   ./model_in_code > code.txt && catena accel double-pendulum.xml > deck.txt
#include <cstdio>

#include <catena/Dynamics_Recursive.hpp>
#include <catena/Model_Model.hpp>

using namespace catena;

int main()
{
  model::ModelBuilder b;
  for (const char* name : {"upper", "lower"}) {
    model::Body rod;
    rod.name = name;
    rod.mass = 1.0;
    rod.com = spatial::Vec3(0.0, 0.0, -0.5);
    rod.inertia = spatial::Vec3(0.0833, 0.0833, 0.001).asDiagonal();
    b.addBody(rod);
  }
  model::Joint shoulder, elbow;
  shoulder.name = "shoulder";
  shoulder.child = 0;  // parent -1: the ground
  elbow.name = "elbow";
  elbow.parent = 0;
  elbow.child = 1;
  elbow.inParent.p = spatial::Vec3(0.0, 0.0, -1.0);
  b.addJoint(shoulder, spatial::Vec3(0.0, 1.0, 0.0));
  b.addJoint(elbow, spatial::Vec3(0.0, 1.0, 0.0));
  b.setGravity(spatial::Vec3(0.0, 0.0, -9.81));
  const model::Model m = b.build();

  std::vector<double> q(m.nq()), v(m.nv(), 0.0), qdd(m.nv());
  q[m.qAdr(m.jointIndex("shoulder"))] = 2.0;  // the deck's Initial Position
  q[m.qAdr(m.jointIndex("elbow"))] = 0.5;
  dynamics::RecursiveDynamics(m).accelerations(0.0, q.data(), v.data(), qdd.data());
  for (const int k : m.deckOrder())
    for (int i = 0; i < m.vNum(k); ++i) std::printf("%.17g\n", qdd[m.vAdr(k) + i]);
  return 0;
}
