#pragma once
/// \file Peer_Engine.hpp
/// The common face of the peer engines (MuJoCo, Simbody, DART, KDL, Bullet)
/// in the side-by-side benchmark, and the plain description of the model
/// they are built from.
///
/// The description has no Catena or Eigen types, so each adapter's
/// translation unit sees only its own engine's headers (Simbody's must be
/// compiled without NDEBUG, bench/peers/CMakeLists.txt).
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace catena::bench::peers {

using Vec3d = std::array<double, 3>;
using Mat3d = std::array<double, 9>;  ///< row-major: R[3 i + j] = R(i, j)

/// One body of a tree of revolute joints. The body frame is Catena's
/// computational frame (the child joint frame Jc): at joint angle q it is the
/// joint frame Jp turned by q about Jp's z axis (right-handed), and Jp is
/// fixed in the parent's body frame (in the world frame for ground).
struct PeerBody {
  int parent = -1;          ///< parent body, -1 for ground; parent < own index
  double mass = 0.0;        ///< [kg]
  Vec3d com{};              ///< mass center in the body frame [m]
  Mat3d inertia{};          ///< central inertia, body-frame axes [kg m^2]
  Vec3d principalMoments{}; ///< eigenvalues of `inertia`
  Mat3d principalAxes{};    ///< columns: the matching unit eigenvectors, det = +1
  Mat3d jointR{};           ///< orientation of Jp in the parent's body frame
  Vec3d jointP{};           ///< origin of Jp in the parent's body frame [m]
};

/// A grounded tree of revolute joints with uniform gravity: body k's joint
/// angle is q[k], its rate qdot[k].
struct PeerModel {
  std::vector<PeerBody> bodies;  ///< parents first                           (nbody)
  Vec3d gravity{};               ///< world frame [m/s^2]
  int nbody() const { return static_cast<int>(bodies.size()); }
  /// Every body's parent is the previous body (ground for the first).
  bool isChain() const
  {
    for (int k = 0; k < nbody(); ++k)
      if (bodies[k].parent != k - 1) return false;
    return true;
  }
};

/// Thrown by an engine's factory when it cannot represent the model (e.g. a
/// tree for a chain-only solver); the message says why.
struct PeerUnsupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One engine holding one model. setState() then forwardDynamics() is one
/// forward-dynamics evaluation, timed as a pair.
class PeerEngine {
public:
  virtual ~PeerEngine() = default;
  /// Joint angles q and rates qdot (nbody each, Catena's body order).
  virtual void setState(const double* q, const double* qdot) = 0;
  /// Joint accelerations qdd (nbody) at the last state, with gravity and no
  /// other loads.
  virtual void forwardDynamics(double* qdd) = 0;
};

using PeerFactory = std::unique_ptr<PeerEngine> (*)(const PeerModel&);

/// A named engine in the benchmark; `method` says which algorithm it runs.
struct PeerEntry {
  std::string name, method;
  PeerFactory make;
  /// Largest N benchmarked on a chain and on the other trees (0: no limit),
  /// where the next size would take minutes; `limitReason` says why.
  int maxChainBodies = 0, maxTreeBodies = 0;
  std::string limitReason;
};

/// The engines this build found (bench/peers/CMakeLists.txt), in a fixed order.
std::vector<PeerEntry> availablePeers();

// one factory per adapter translation unit (Peer_<Engine>.cpp)
std::unique_ptr<PeerEngine> makeMuJoCoPeer(const PeerModel& model);
std::unique_ptr<PeerEngine> makeSimbodyPeer(const PeerModel& model);
std::unique_ptr<PeerEngine> makeDartPeer(const PeerModel& model);
std::unique_ptr<PeerEngine> makeKdlRnePeer(const PeerModel& model);
std::unique_ptr<PeerEngine> makeKdlVereshchaginPeer(const PeerModel& model);
std::unique_ptr<PeerEngine> makeBulletPeer(const PeerModel& model);

}  // namespace catena::bench::peers
