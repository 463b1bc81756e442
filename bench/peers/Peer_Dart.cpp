// DART (Debian libdart-dev 6.12): one RevoluteJoint + BodyNode per body, the
// joint's parent-side transform the joint frame Jp, its child-side
// transform identity (the body frame is the joint's child frame). One
// evaluation is computeForwardDynamics(): DART's O(n) articulated-body
// method on the skeleton's cached kinematics.
//
// <dart/dart.hpp> pulls in an ikfast header Debian does not ship: only the
// dynamics headers are included. Every body and joint gets a unique name when
// created, so DART does not search for a free name per body.
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include "Peer_Engine.hpp"

namespace catena::bench::peers {

namespace {

using dart::dynamics::BodyNode;
using dart::dynamics::RevoluteJoint;

class DartPeer : public PeerEngine {
public:
  explicit DartPeer(const PeerModel& model) : skeleton_(dart::dynamics::Skeleton::create("catena-peer"))
  {
    std::vector<BodyNode*> nodes;
    for (int k = 0; k < model.nbody(); ++k) {
      const PeerBody& b = model.bodies[k];
      RevoluteJoint::Properties joint;
      joint.mName = "j" + std::to_string(k);
      joint.mT_ParentBodyToJoint.linear() = Eigen::Map<const Eigen::Matrix3d>(b.jointR.data()).transpose();
      joint.mT_ParentBodyToJoint.translation() = Eigen::Map<const Eigen::Vector3d>(b.jointP.data());
      joint.mT_ChildBodyToJoint.setIdentity();
      joint.mAxis = Eigen::Vector3d::UnitZ();
      // DART's moment of inertia is about the mass center, body-frame axes
      const dart::dynamics::Inertia inertia(
          b.mass, Eigen::Map<const Eigen::Vector3d>(b.com.data()),
          Eigen::Map<const Eigen::Matrix3d>(b.inertia.data()).transpose());
      BodyNode* parent = b.parent < 0 ? nullptr : nodes[b.parent];
      auto pair = skeleton_->createJointAndBodyNodePair<RevoluteJoint>(
          parent, joint, BodyNode::AspectProperties("b" + std::to_string(k), inertia));
      nodes.push_back(pair.second);
      dof_.push_back(static_cast<int>(pair.first->getIndexInSkeleton(0)));
    }
    skeleton_->setGravity(Eigen::Map<const Eigen::Vector3d>(model.gravity.data()));
    q_.resize(model.nbody());
    qdot_.resize(model.nbody());
  }

  void setState(const double* q, const double* qdot) override
  {
    for (size_t k = 0; k < dof_.size(); ++k) {
      q_[dof_[k]] = q[k];
      qdot_[dof_[k]] = qdot[k];
    }
    skeleton_->setPositions(q_);
    skeleton_->setVelocities(qdot_);
  }

  void forwardDynamics(double* qdd) override
  {
    skeleton_->computeForwardDynamics();
    const Eigen::VectorXd& a = skeleton_->getAccelerations();
    for (size_t k = 0; k < dof_.size(); ++k) qdd[k] = a[dof_[k]];
  }

private:
  dart::dynamics::SkeletonPtr skeleton_;
  std::vector<int> dof_;  ///< skeleton index of body k's coordinate
  Eigen::VectorXd q_, qdot_;
};

}  // namespace

std::unique_ptr<PeerEngine> makeDartPeer(const PeerModel& model)
{
  return std::make_unique<DartPeer>(model);
}

}  // namespace catena::bench::peers
