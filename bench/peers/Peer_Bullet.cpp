// Bullet (Debian libbullet-dev 3.24, the double-precision build): one
// btMultiBody with a fixed base at the world origin and one revolute link
// per body. One evaluation is computeAccelerationsArticulatedBodyAlgorithmMultiDof
// with dt = 0 (Featherstone's O(n) articulated-body method; the joint
// accelerations are left in the scratch array, velocities untouched).
//
// Bullet puts each link frame at the body's mass center, along its principal
// axes (the inertia is a diagonal), takes gravity as a force on each link, and
// damps every link by 0.04 unless told otherwise: damping is set to zero.
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>

#include "Peer_Engine.hpp"

namespace catena::bench::peers {

namespace {

btMatrix3x3 matrixOf(const Mat3d& R)
{
  return btMatrix3x3(R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]);
}

btVector3 vectorOf(const Vec3d& v) { return btVector3(v[0], v[1], v[2]); }

class BulletPeer : public PeerEngine {
public:
  explicit BulletPeer(const PeerModel& model)
      : body_(model.nbody(), 0.0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false)
  {
    for (int k = 0; k < model.nbody(); ++k) {
      const PeerBody& b = model.bodies[k];
      // link frame L: at the mass center, principal axes; Rp: L's axes in the body frame
      const btMatrix3x3 Rp = matrixOf(b.principalAxes);
      const btMatrix3x3 RpParent = b.parent < 0 ? btMatrix3x3::getIdentity()
                                                : matrixOf(model.bodies[b.parent].principalAxes);
      const btVector3 comParent = b.parent < 0 ? btVector3(0, 0, 0) : vectorOf(model.bodies[b.parent].com);
      // orientation of this link in the parent link at q = 0; Bullet wants its inverse
      const btMatrix3x3 R_parentLink_link = RpParent.transpose() * matrixOf(b.jointR) * Rp;
      btQuaternion rotParentToThis;
      R_parentLink_link.transpose().getRotation(rotParentToThis);
      body_.setupRevolute(k, b.mass, vectorOf(b.principalMoments), b.parent, rotParentToThis,
                          Rp.transpose() * btVector3(0, 0, 1),                         // axis, link frame
                          RpParent.transpose() * (vectorOf(b.jointP) - comParent),  // parent link frame
                          Rp.transpose() * vectorOf(b.com));                          // link frame
    }
    body_.finalizeMultiDof();
    body_.setLinearDamping(0.0);
    body_.setAngularDamping(0.0);
    body_.setUseGyroTerm(true);
    // gravity: a constant force at each mass center, kept until cleared
    for (int k = 0; k < model.nbody(); ++k)
      body_.addLinkForce(k, model.bodies[k].mass * vectorOf(model.gravity));
  }

  void setState(const double* q, const double* qdot) override
  {
    for (int k = 0; k < body_.getNumLinks(); ++k) {
      body_.setJointPos(k, q[k]);
      body_.setJointVel(k, qdot[k]);
    }
  }

  void forwardDynamics(double* qdd) override
  {
    body_.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratchR_, scratchV_, scratchM_,
                                                                false, false, false);
    // the joint accelerations follow the dof count and the base's 6 entries
    const int n = body_.getNumDofs();
    for (int k = 0; k < n; ++k) qdd[k] = scratchR_[n + 6 + k];
  }

private:
  btMultiBody body_;
  btAlignedObjectArray<btScalar> scratchR_;
  btAlignedObjectArray<btVector3> scratchV_;
  btAlignedObjectArray<btMatrix3x3> scratchM_;
};

}  // namespace

std::unique_ptr<PeerEngine> makeBulletPeer(const PeerModel& model)
{
  return std::make_unique<BulletPeer>(model);
}

}  // namespace catena::bench::peers
