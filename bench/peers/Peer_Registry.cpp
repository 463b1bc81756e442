// The engines compiled into this build: CMake defines CATENA_PEER_<ENGINE>
// for each one it found (bench/peers/CMakeLists.txt).
#include "Peer_Engine.hpp"

namespace catena::bench::peers {

std::vector<PeerEntry> availablePeers()
{
  std::vector<PeerEntry> peers;
#ifdef CATENA_PEER_MUJOCO
  peers.push_back({"MuJoCo", "joint-space mass matrix, sparse LDL (mj_forward)", makeMuJoCoPeer});
#endif
#ifdef CATENA_PEER_SIMBODY
  peers.push_back({"Simbody", "O(n) articulated body (realize Acceleration)", makeSimbodyPeer});
#endif
#ifdef CATENA_PEER_DART
  peers.push_back({"DART", "O(n) articulated body (computeForwardDynamics)", makeDartPeer});
#endif
#ifdef CATENA_PEER_KDL
  peers.push_back({"KDL-RNE", "mass matrix + LDL (ChainFdSolver_RNE), chains only", makeKdlRnePeer});
  peers.push_back({"KDL-Vereshchagin", "O(n) hybrid dynamics (ChainHdSolver_Vereshchagin), chains only",
                   makeKdlVereshchaginPeer});
#endif
#ifdef CATENA_PEER_BULLET
  peers.push_back({"Bullet", "O(n) articulated body (btMultiBody, double precision)", makeBulletPeer});
#endif
  return peers;
}

}  // namespace catena::bench::peers
