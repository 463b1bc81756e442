#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

SubchainData::SubchainData(const Model& m, const Subchain& sc)
{
  nbody = static_cast<int>(sc.bodies.size());
  body = sc.bodies;
  floatingBase = sc.baseCut >= 0;
  parent.assign(nbody, -1);
  vAdr.resize(nbody);
  vNum.resize(nbody);
  dAdr.resize(nbody);
  joint.resize(nbody);
  specified.resize(nbody);
  std::vector<int> local(m.nbody(), -1);
  int nd = 0;
  for (int j = 0; j < nbody; ++j) {
    const int k = body[j];
    local[k] = j;
    const int p = m.parent(k);
    parent[j] = p >= 0 ? local[p] : -1;
    vAdr[j] = nv;
    vNum[j] = (j == 0 && floatingBase) ? 6 : m.vNum(k);
    joint[j] = m.joint(k).type;
    specified[j] = m.isPrescribed(k);
    dAdr[j] = nd;
    nv += vNum[j];
    nd += vNum[j] * vNum[j];
  }
  S.resize(nbody);
  At.resize(nbody);
  Ihat.resize(nbody);
  Fhat.resize(nbody);
  etaBar.resize(nbody);
  P.resize(nv);
  U.resize(nv);
  u.resize(nv);
  eta.resize(nv);
  drive.resize(nv);
  Dinv.resize(nd);
  angle.resize(nbody);
  sinq.resize(nbody);
  cosq.resize(nbody);
  nuCut = floatingBase ? m.vNum(body[0]) : 0;
  Pcut.setZero();
  kappa.setZero();
}

}  // namespace catena::dynamics
