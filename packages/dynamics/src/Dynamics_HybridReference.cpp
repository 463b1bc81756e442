#include "Dynamics_HybridReference.hpp"

#include <algorithm>

#include "Dynamics_HybridHandles.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::dynamics {

void hybridAccelerations(const Model& m, const model::CutSet& cuts, CutSystemSolver& solver, double t,
                         const double* q, const double* v, double* qdd, std::vector<double>* cutLoads,
                         const BaumgarteGains& gains)
{
  const int ns = static_cast<int>(cuts.subchains().size()), nc = static_cast<int>(cuts.cuts().size());
  std::vector<SubchainData> data;
  for (const model::Subchain& sc : cuts.subchains()) data.emplace_back(m, sc);
  // base to tip, proximal subchains first: poses, twists, P, A_t (eqs. 4-9); applied loads (eq. 10)
  BodyKinematics kin(m.nbody());
  for (SubchainData& d : data) computeKinematics(m, q, v, d, kin, kAllKinematics);
  AppliedLoads loads(m.nbody(), m.nv());
  evaluateAppliedLoads(m, t, q, v, kin, loads);
  // the cut joints' geometry (eqs. 31-32) and their own springs and dampers
  std::vector<CutKinematics> cutKin(nc);
  for (int c = 0; c < nc; ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    if (cut.isLoop()) cutKin[c] = evaluateLoopJoint(m, cut.loop, kin);
    else treeCutKinematics(cut, data[cut.distal], kin, cutKin[c]);
    if (!cut.isLoop() && cutKin[c].nu > 0 && m.jointLoads()[cut.joint].active()) addCutJointLoad(m, cut, cutKin[c], loads);
  }
  // tip to base: triangularization with the handles' pass (eqs. 14-22, 27-30), the blocks of Gamma and Psi (eq. 33)
  std::vector<SubchainHandles> handles;
  CutSystemValues values;
  for (int s = 0; s < ns; ++s) {
    // every handle's full six columns: the hybrid's projection onto its cuts' checked against them
    handles.push_back(layOutHandles(m, cuts, s, data[s], /*project=*/false));
    formHandleLoads(cutKin, handles[s]);
    sweepWithHandles(m, t, loads, data[s], handles[s]);
    addSubchainBlocks(cuts, cutKin, gains, handles[s], values);
  }
  // Gamma F_c = Psi (eq. 35)
  std::vector<double> F(cuts.rowCount(), 0.0);
  if (nc > 0) solver.solve(cuts, values, t, /*discontinuity=*/true, F);
  // base to tip: qdd with the cut loads (eqs. 23-30), then each cut joint's from both sides (eq. 31)
  std::fill(qdd, qdd + m.nv(), 0.0);
  for (int s = 0; s < ns; ++s) {
    SubchainData& d = data[s];
    backSubstituteWithHandles(m, t, cuts, cutKin, F, nullptr, d, handles[s]);
    for (int j = d.floatingBase ? 1 : 0; j < d.nbody; ++j)
      std::copy_n(d.eta.begin() + d.vAdr[j], d.vNum[j], qdd + m.vAdr(d.body[j]));
  }
  for (int c = 0; c < nc; ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    if (cut.isLoop() || cutKin[c].nu == 0) continue;
    const Vec6 childA = data[cut.distal].etaBar[0];
    Vec6 parentA = Vec6::Zero();
    if (cut.proximal >= 0) {
      const SubchainData& dp = data[cut.proximal];
      const int jp = static_cast<int>(std::find(dp.body.begin(), dp.body.end(), cut.parentBody) - dp.body.begin());
      parentA = dp.At[jp] + dp.etaBar[jp];
    }
    Eigen::Matrix<double, 6, 1> child, parent;
    cutJointShares(cutKin[c], &childA, &parentA, child, parent);
    for (int i = 0; i < cutKin[c].nu; ++i) qdd[m.vAdr(cut.joint) + i] = child[i] + parent[i];
  }
  if (cutLoads) *cutLoads = F;
}

}  // namespace catena::dynamics
