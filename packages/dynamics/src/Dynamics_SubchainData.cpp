#include "Dynamics_SubchainData.hpp"

#include <sstream>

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

std::string SubchainData::check(const Model& m) const
{
  std::ostringstream why;
  auto need = [&](bool ok, const char* what) {
    if (!ok) why << (why.tellp() > 0 ? "; " : "") << what;
  };
  const std::size_t nb = static_cast<std::size_t>(nbody), n = static_cast<std::size_t>(nv);
  need(body.size() == nb && parent.size() == nb && vAdr.size() == nb && vNum.size() == nb && dAdr.size() == nb &&
           joint.size() == nb && specified.size() == nb,
       "per-body index arrays of nbody entries");
  need(S.size() == nb && At.size() == nb && Ihat.size() == nb && Fhat.size() == nb && etaBar.size() == nb &&
           angle.size() == nb && sinq.size() == nb && cosq.size() == nb,
       "per-body arrays of nbody entries");
  need(P.size() == n && U.size() == n && u.size() == n && eta.size() == n && drive.size() == n,
       "per-speed arrays of nv entries");
  if (why.tellp() > 0) return why.str();
  int adr = 0, dadr = 0;
  for (int j = 0; j < nbody; ++j) {
    need(body[j] >= 0 && body[j] < m.nbody(), "bodies in the model");
    if (why.tellp() > 0) return why.str();
    need(parent[j] < j, "parents before children");
    need(vAdr[j] == adr && dAdr[j] == dadr, "contiguous speed and M_kk^-1 slices");
    need(vNum[j] == ((j == 0 && floatingBase) ? 6 : m.vNum(body[j])), "each joint's speed count");
    need(joint[j] == m.joint(body[j]).type, "each joint's type");
    adr += vNum[j];
    dadr += vNum[j] * vNum[j];
  }
  need(adr == nv && static_cast<std::size_t>(dadr) == Dinv.size(), "nv speeds and their M_kk^-1 blocks");
  need(nuCut == (floatingBase ? m.vNum(body[0]) : 0), "the cut joint's speeds of a floating base");
  return why.str();
}

}  // namespace catena::dynamics
