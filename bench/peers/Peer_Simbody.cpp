// Simbody (Debian libsimbody-dev 3.7): one MobilizedBody::Pin per body, its
// inboard frame F the joint frame Jp, its outboard frame M the body frame.
// One evaluation is realize(Stage::Acceleration): kinematics, the uniform
// gravity force and Simbody's O(n) articulated-body forward dynamics.
//
// Compiled without NDEBUG (bench/peers/CMakeLists.txt): Debian builds
// Simbody with asserts on, and its headers change class layout under NDEBUG.
#include <Simbody.h>

#include "Peer_Engine.hpp"

namespace catena::bench::peers {

namespace {

SimTK::Rotation rotationOf(const Mat3d& R)
{
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R[3 * i + j];
  return SimTK::Rotation(m, true);  // orthonormal to roundoff: no re-orthogonalization
}

SimTK::Vec3 vectorOf(const Vec3d& v) { return SimTK::Vec3(v[0], v[1], v[2]); }

class SimbodyPeer : public PeerEngine {
public:
  explicit SimbodyPeer(const PeerModel& model)
      : matter_(system_), forces_(system_),
        gravity_(forces_, matter_, vectorOf(model.gravity))
  {
    std::vector<SimTK::MobilizedBody> mobods;
    mobods.reserve(model.nbody());
    for (const PeerBody& b : model.bodies) {
      const Mat3d& I = b.inertia;
      // Simbody wants the inertia about the body origin
      const SimTK::Inertia centralInertia(I[0], I[4], I[8], I[1], I[2], I[5]);
      const SimTK::MassProperties mp(b.mass, vectorOf(b.com),
                                     centralInertia.shiftFromMassCenter(vectorOf(b.com), b.mass));
      SimTK::MobilizedBody& parent = b.parent < 0 ? matter_.updGround() : mobods[b.parent];
      mobods.push_back(SimTK::MobilizedBody::Pin(
          parent, SimTK::Transform(rotationOf(b.jointR), vectorOf(b.jointP)), SimTK::Body::Rigid(mp),
          SimTK::Transform()));
    }
    state_ = system_.realizeTopology();
    system_.realizeModel(state_);
    for (const SimTK::MobilizedBody& mb : mobods) {
      qIndex_.push_back(mb.getFirstQIndex(state_));
      uIndex_.push_back(mb.getFirstUIndex(state_));
    }
  }

  void setState(const double* q, const double* qdot) override
  {
    SimTK::Vector& Q = state_.updQ();
    SimTK::Vector& U = state_.updU();
    for (size_t k = 0; k < qIndex_.size(); ++k) {
      Q[qIndex_[k]] = q[k];
      U[uIndex_[k]] = qdot[k];
    }
  }

  void forwardDynamics(double* qdd) override
  {
    system_.realize(state_, SimTK::Stage::Acceleration);
    const SimTK::Vector& udot = state_.getUDot();
    for (size_t k = 0; k < uIndex_.size(); ++k) qdd[k] = udot[uIndex_[k]];
  }

private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::UniformGravity gravity_;
  SimTK::State state_;
  std::vector<SimTK::QIndex> qIndex_;
  std::vector<SimTK::UIndex> uIndex_;
};

}  // namespace

std::unique_ptr<PeerEngine> makeSimbodyPeer(const PeerModel& model)
{
  return std::make_unique<SimbodyPeer>(model);
}

}  // namespace catena::bench::peers
