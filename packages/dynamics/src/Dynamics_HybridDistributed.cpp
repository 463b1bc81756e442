// HybridDynamics with the state distributed over the processes: each reads
// the coordinates and speeds of its own subchains alone, and only cut-joint
// quantities cross (Dynamics_Hybrid.hpp, the constructor).
#include <algorithm>

#include "Dynamics_Hybrid.hpp"
#include "Dynamics_PathState.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::dynamics {

std::vector<int> HybridDynamics::ownedBodies() const
{
  std::vector<int> bodies;
  for (int s : plan_.owned) bodies.insert(bodies.end(), cuts_.subchains()[s].bodies.begin(), cuts_.subchains()[s].bodies.end());
  std::sort(bodies.begin(), bodies.end());
  return bodies;
}

void HybridDynamics::distributedKinematics(const double* q, const double* v)
{
  // no sines formed ahead from an evaluation that did not finish (one that threw)
  for (int s : plan_.owned) data_[s].sinesFormed = false;
  // the owned bases' cut joints' state first, to the processes of their
  // parents, which form the cuts' geometry too (they need it only after
  // their own sweep)
  for (int s : plan_.remoteProximal) {
    const int c = cuts_.subchains()[s].baseCut, k = cuts_.cuts()[c].joint;
    double state[HybridExchange::kCutStateSize];
    std::copy(q + model_.qAdr(k), q + model_.qAdr(k) + model_.qNum(k), state);
    std::copy(v + model_.vAdr(k), v + model_.vAdr(k) + model_.vNum(k), state + model_.qNum(k));
    exchange_->sendCutState(c, state);
  }
  for (int s : plan_.owned)
    if (plan_.relativePoses[s]) startInBaseFrame(s, q, v);
  phaseEnds(phaseTimes_.kinematicsNs);
  if (plan_.prefix) prefixParentStates(q, v);
  // proximal first: a subchain's base's parent is in kin_ once its process
  // has it. The parents of the cuts to other processes go out before the
  // sweep, from their paths (a few ns per body), as the distal processes
  // wait for them.
  for (int s : plan_.owned) {
    if (plan_.relativePoses[s]) {
      receiveBaseStateInBaseFrame(s, q, v);
      phaseEnds(phaseTimes_.baseStateNs);
      continue;
    }
    const int base = cuts_.subchains()[s].baseCut;
    if (base >= 0 && cuts_.cuts()[base].proximal >= 0 && !plan_.isOwned[cuts_.cuts()[base].proximal]) {
      // what needs no parent first, as the proximal process forms the state
      if (!data_[s].sinesFormed) formJointSines(model_, q, data_[s]);
      double state[kBaseStateSize];
      exchange_->receiveParentState(s, state);
      kin_.setState(cuts_.cuts()[base].parentBody, state);
      phaseEnds(phaseTimes_.baseStateNs);
    }
    if (!plan_.prefix && !remoteDistal_[s].empty()) {
      // the joints' sines once, for the paths and the sweep
      if (!data_[s].sinesFormed) formJointSines(model_, q, data_[s]);
      for (RemoteDistal& r : remoteDistal_[s]) {
        r.path.compute(q, v, kin_, data_[s]);
        kin_.getState(r.path.body(), r.state);
        exchange_->sendParentState(cuts_.cuts()[r.cut].distal, r.state);
      }
    }
    computeKinematics(model_, q, v, data_[s], kin_, kAllKinematics);
  }
  // the distal bases from the parents' states sent, which round differently
  // from the sweep's: both processes form the cut's geometry from the same
  // bits (a complement chi of P is not continuous in P: eq. 32)
  for (int s : plan_.owned)
    for (RemoteDistal& r : remoteDistal_[s]) {
      const int parent = r.path.body();
      double swept[kBaseStateSize];
      kin_.getState(parent, swept);
      kin_.setState(parent, r.state);
      formDistalBase(r.cut, q, v);
      kin_.setState(parent, swept);
    }
  // the bodies of loop joints and point-to-point elements between processes:
  // each side's swept state to the other, so both form the loop joint's
  // geometry from the same bits
  for (const auto& [body, to] : plan_.bodySends) {
    double state[kBaseStateSize];
    kin_.getState(body, state);
    exchange_->sendBodyState(to, body, state);
  }
  for (int body : plan_.bodyReceives) {
    double state[kBaseStateSize];
    exchange_->receiveBodyState(body, state);
    kin_.setState(body, state);
  }
  // sines formed ahead are of this q only (each sweep above took its own)
  for (int s : plan_.owned) data_[s].sinesFormed = false;
  kinComplete_ = true;  // kinematics() is of the own bodies alone
  phaseEnds(phaseTimes_.kinematicsNs);
}

void HybridDynamics::prefixParentStates(const double* q, const double* v)
{
  // each cut's parent relative to the start of its path, from the own
  // coordinates alone (the start body at rest at the identity)
  static constexpr double kIdentity[kBaseStateSize] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int s : plan_.owned)
    for (RemoteDistal& r : remoteDistal_[s]) {
      if (r.path.from() >= 0) prefixKin_.setState(r.path.from(), kIdentity);
      // the joints' sines once, for the paths and the sweep (a subchain
      // swept in its base's frame has formed its poses already)
      if (!plan_.relativePoses[s] && !data_[s].sinesFormed) formJointSines(model_, q, data_[s]);
      r.path.compute(q, v, prefixKin_, data_[s]);
      prefixKin_.getState(r.path.body(), partial_.data() + r.cut * kBaseStateSize);
    }
  phaseEnds(phaseTimes_.kinematicsNs);
  // the rounds: this round's partial states out first, then each held
  // cut's composed with the one it points to (the partial states of the
  // round before on both sides)
  for (std::size_t round = 0; round < plan_.prefixSteps.size(); ++round) {
    const int r = static_cast<int>(round);
    for (const HybridPlan::PrefixStep& p : plan_.prefixSends[round]) exchange_->sendPrefix(r, p.cut, partial_.data() + p.from * kBaseStateSize);
    for (const HybridPlan::PrefixStep& p : plan_.prefixSteps[round]) {
      double received[kBaseStateSize];
      const double* outer = partial_.data() + p.from * kBaseStateSize;
      if (!plan_.isOwned[cuts_.cuts()[p.from].proximal]) {
        exchange_->receivePrefix(r, p.cut, p.from, received);
        outer = received;
      }
      composeBodyStates(outer, partial_.data() + p.cut * kBaseStateSize, nextPartial_.data() + p.cut * kBaseStateSize);
    }
    for (const HybridPlan::PrefixStep& p : plan_.prefixSteps[round])
      std::copy_n(nextPartial_.data() + p.cut * kBaseStateSize, kBaseStateSize, partial_.data() + p.cut * kBaseStateSize);
  }
  // the world states, to the distal processes (and kept for the cuts' geometry)
  for (int s : plan_.owned)
    for (RemoteDistal& r : remoteDistal_[s]) {
      std::copy_n(partial_.data() + r.cut * kBaseStateSize, kBaseStateSize, r.state);
      exchange_->sendParentState(cuts_.cuts()[r.cut].distal, r.state);
    }
  phaseEnds(phaseTimes_.baseStateNs);
}

void HybridDynamics::formDistalBase(int c, const double* q, const double* v)
{
  const model::CutJoint& cut = cuts_.cuts()[c];
  if (plan_.distributed) {
    const int k = cut.joint, nq = model_.qNum(k);
    double state[HybridExchange::kCutStateSize];
    exchange_->receiveCutState(c, state);
    std::copy(state, state + nq, ghostQ_.begin() + model_.qAdr(k));
    std::copy(state + nq, state + nq + model_.vNum(k), ghostV_.begin() + model_.vAdr(k));
    q = ghostQ_.data();
    v = ghostV_.data();
  }
  computeKinematics(model_, q, v, data_[cut.distal], kin_, kAllKinematics, 1);
}

void HybridDynamics::distributedResults(double* qdd)
{
  // the parent's share of each cut joint's qdd to the distal process first
  // (eq. 31), then the owned speeds, a cut joint's adding the two shares in
  // the order the gathered results do (the same bits)
  for (int s : plan_.owned)
    for (int c : cuts_.subchains()[s].distalCuts) {
      const model::CutJoint& cut = cuts_.cuts()[c];
      if (!plan_.isOwned[cut.distal] && model_.vNum(cut.joint) > 0) exchange_->sendShare(c, shares_[c].parent.data());
    }
  for (int s : plan_.owned) {
    const SubchainData& d = data_[s];
    const std::vector<int>& speeds = speedOf_[s];
    const int n = static_cast<int>(speeds.size()), first = d.nv - n;
    for (int i = 0; i < n; ++i) qdd[speeds[i]] = d.eta[first + i];
    if (hasPrescribed_)
      for (int i = 0; i < n; ++i) drive_[speeds[i]] = d.drive[first + i];
    const int c = cuts_.subchains()[s].baseCut;
    if (c < 0) continue;
    const model::CutJoint& cut = cuts_.cuts()[c];
    const int nu = model_.vNum(cut.joint), adr = model_.vAdr(cut.joint);
    if (nu == 0) continue;
    double parent[HybridExchange::kShareSize] = {0, 0, 0, 0, 0, 0};
    if (cut.proximal >= 0 && plan_.isOwned[cut.proximal])
      std::copy(shares_[c].parent.data(), shares_[c].parent.data() + nu, parent);
    else if (cut.proximal >= 0)
      exchange_->receiveShare(c, parent);
    for (int i = 0; i < nu; ++i) qdd[adr + i] = shares_[c].child[i] + parent[i];
  }
}

}  // namespace catena::dynamics
