// The engines compiled into this build: CMake defines CATENA_PEER_<ENGINE>
// for each one it found (bench/peers/CMakeLists.txt). The size limits keep
// the run within a few minutes; the growth behind each is in the setup_s and
// ns_per_call columns of bench/results/peers.csv at the two largest sizes run.
#include "Peer_Engine.hpp"

namespace catena::bench::peers {

std::vector<PeerEntry> availablePeers()
{
  std::vector<PeerEntry> peers;
#ifdef CATENA_PEER_MUJOCO
  peers.push_back({"MuJoCo", "joint-space mass matrix, sparse LDL (mj_forward)", makeMuJoCoPeer, 1024, 0,
                   "on a chain mj_loadXML and the dense factorization grow about as N^3"});
#endif
#ifdef CATENA_PEER_SIMBODY
  peers.push_back({"Simbody", "O(n) articulated body (realize Acceleration)", makeSimbodyPeer, 0, 0, ""});
#endif
#ifdef CATENA_PEER_DART
  peers.push_back({"DART", "O(n) articulated body (computeForwardDynamics)", makeDartPeer, 1024, 1024,
                   "building the skeleton grows about as N^3"});
#endif
#ifdef CATENA_PEER_KDL
  peers.push_back({"KDL-RNE", "mass matrix + LDL (ChainFdSolver_RNE), chains only", makeKdlRnePeer, 512, 0,
                   "the O(N^3) call"});
  peers.push_back({"KDL-Vereshchagin", "O(n) hybrid dynamics (ChainHdSolver_Vereshchagin), chains only",
                   makeKdlVereshchaginPeer, 0, 0, ""});
#endif
#ifdef CATENA_PEER_BULLET
  peers.push_back({"Bullet", "O(n) articulated body (btMultiBody, double precision)", makeBulletPeer, 0, 0, ""});
#endif
  return peers;
}

}  // namespace catena::bench::peers
