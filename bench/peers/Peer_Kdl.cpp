// Orocos KDL (Debian liborocos-kdl-dev 1.5.1): the model as a KDL::Chain of
// Segments with RotAxis joints. KDL has no forward-dynamics solver for
// trees, so only chains are accepted. Two solvers:
//   ChainFdSolver_RNE           joint-space mass matrix (ChainDynParam) and LDL: O(n^3)
//   ChainHdSolver_Vereshchagin  O(n) hybrid dynamics, here with no end-effector constraints
//
// KDL's Segment(joint, f_tip, inertia) takes f_tip as the tip pose at q = 0
// in the segment's base frame (not relative to the joint), and the inertia
// in the tip frame. The tip frame is our body frame, so f_tip is the joint
// frame Jp and the joint is the line through Jp's origin along Jp's z axis.
#include <kdl/chain.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainhdsolver_vereshchagin.hpp>

#include "Peer_Engine.hpp"

namespace catena::bench::peers {

namespace {

KDL::Chain chainOf(const PeerModel& model)
{
  if (!model.isChain())
    throw PeerUnsupported("KDL has no forward-dynamics solver for trees (chains only)");
  KDL::Chain chain;
  for (int k = 0; k < model.nbody(); ++k) {
    const PeerBody& b = model.bodies[k];
    const Mat3d& R = b.jointR;
    const KDL::Rotation Rjp(R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]);
    const KDL::Vector origin(b.jointP[0], b.jointP[1], b.jointP[2]);
    const KDL::Joint joint("j" + std::to_string(k), origin, Rjp.UnitZ(), KDL::Joint::RotAxis);
    const Mat3d& I = b.inertia;
    const KDL::RigidBodyInertia inertia(b.mass, KDL::Vector(b.com[0], b.com[1], b.com[2]),
                                        KDL::RotationalInertia(I[0], I[4], I[8], I[1], I[2], I[5]));
    chain.addSegment(KDL::Segment("b" + std::to_string(k), joint, KDL::Frame(Rjp, origin), inertia));
  }
  return chain;
}

KDL::Vector vectorOf(const Vec3d& v) { return KDL::Vector(v[0], v[1], v[2]); }

// state and result arrays shared by both solvers
class KdlPeerBase : public PeerEngine {
public:
  explicit KdlPeerBase(const PeerModel& model)
      : chain_(chainOf(model)), q_(model.nbody()), qdot_(model.nbody()), qdd_(model.nbody()),
        torque_(model.nbody()), fext_(model.nbody(), KDL::Wrench::Zero())
  {
  }

  void setState(const double* q, const double* qdot) override
  {
    for (unsigned k = 0; k < q_.rows(); ++k) {
      q_(k) = q[k];
      qdot_(k) = qdot[k];
    }
  }

protected:
  void copyResult(double* qdd) const
  {
    for (unsigned k = 0; k < qdd_.rows(); ++k) qdd[k] = qdd_(k);
  }
  static void check(int status, const char* solver)
  {
    if (status < 0) throw std::runtime_error(std::string("KDL peer: ") + solver + " failed, code " +
                                             std::to_string(status));
  }

  KDL::Chain chain_;
  KDL::JntArray q_, qdot_, qdd_, torque_;
  KDL::Wrenches fext_;
};

class KdlRnePeer : public KdlPeerBase {
public:
  explicit KdlRnePeer(const PeerModel& model)
      : KdlPeerBase(model), solver_(chain_, vectorOf(model.gravity))
  {
  }
  void forwardDynamics(double* qdd) override
  {
    check(solver_.CartToJnt(q_, qdot_, torque_, fext_, qdd_), "ChainFdSolver_RNE");
    copyResult(qdd);
  }

private:
  KDL::ChainFdSolver_RNE solver_;
};

class KdlVereshchaginPeer : public KdlPeerBase {
public:
  explicit KdlVereshchaginPeer(const PeerModel& model)
      : KdlPeerBase(model),
        // this solver takes the base's acceleration: gravity with the opposite sign
        solver_(chain_, KDL::Twist(-vectorOf(model.gravity), KDL::Vector::Zero()), 0),
        alpha_(0), beta_(0), constraintTorque_(model.nbody())
  {
  }
  void forwardDynamics(double* qdd) override
  {
    check(solver_.CartToJnt(q_, qdot_, qdd_, alpha_, beta_, fext_, torque_, constraintTorque_),
          "ChainHdSolver_Vereshchagin");
    copyResult(qdd);
  }

private:
  KDL::ChainHdSolver_Vereshchagin solver_;
  KDL::Jacobian alpha_;
  KDL::JntArray beta_, constraintTorque_;
};

}  // namespace

std::unique_ptr<PeerEngine> makeKdlRnePeer(const PeerModel& model)
{
  return std::make_unique<KdlRnePeer>(model);
}

std::unique_ptr<PeerEngine> makeKdlVereshchaginPeer(const PeerModel& model)
{
  return std::make_unique<KdlVereshchaginPeer>(model);
}

}  // namespace catena::bench::peers
