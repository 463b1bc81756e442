#include "Dynamics_HybridPlan.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace catena::dynamics {

namespace {

/// Distributed: the bodies of loop joints and point-to-point elements that
/// join an owned subchain to another process's travel as states.
void planBodyStates(const Model& m, const CutSet& cuts, const std::vector<int>& owner, HybridPlan& p)
{
  std::vector<std::pair<int, int>> sent;  // (body, process)
  auto interact = [&](int a, int b) {
    if (a < 0 || b < 0) return;
    for (int pass = 0; pass < 2; ++pass, std::swap(a, b)) {
      const int sa = cuts.subchainOf(a), sb = cuts.subchainOf(b);
      if (!p.isOwned[sa] || p.isOwned[sb]) continue;
      const std::pair<int, int> to{a, owner[sb]};
      if (std::find(sent.begin(), sent.end(), to) == sent.end()) {
        sent.push_back(to);
        p.bodySends.push_back({a, sb});
      }
      if (std::find(p.bodyReceives.begin(), p.bodyReceives.end(), b) == p.bodyReceives.end())
        p.bodyReceives.push_back(b);
    }
  };
  for (const model::CutJoint& c : cuts.cuts())
    if (c.isLoop()) interact(c.child, c.parentBody);
  for (const model::PointToPointElement& e : m.pointToPoint()) interact(e.bodyA, e.bodyB);
}

/// With point-to-point messages, the owned subchains whose base's parent state comes from
/// another process (every one of them receives it, so that sender and
/// receiver agree from the ownership alone), and those of them swept in
/// their base's frame meanwhile where that costs less than the parent's path
/// state: not those that need world kinematics before the state arrives
/// (loop joints, body loads, point-to-point elements, an owned distal
/// neighbour).
void planRelativePoses(const Model& m, const CutSet& cuts, const HybridPlanOptions& o, HybridPlan& p)
{
  const int ns = static_cast<int>(cuts.subchains().size());
  p.relativePoses.assign(ns, 0);
  if (!o.pointToPoint) return;
  for (int s : p.owned) {
    const model::Subchain& sc = cuts.subchains()[s];
    if (sc.baseCut < 0) continue;
    const model::CutJoint& base = cuts.cuts()[sc.baseCut];
    if (base.isLoop() || base.proximal < 0 || p.isOwned[base.proximal]) continue;
    p.remoteProximal.push_back(s);
    long proximalBodies = 0;  // on the path from the ground to the cut's parent (Dynamics_PathState.hpp)
    for (int b = base.parentBody; b >= 0; b = m.parent(b)) ++proximalBodies;
    bool relative = sc.loopCuts.empty() &&
                    (o.alwaysRelativePoses ||
                     (!p.prefix &&
                      HybridPlan::kRelativePoseCost * static_cast<double>(sc.bodies.size()) < HybridPlan::kProximalPoseCost * proximalBodies));
    for (int c : sc.distalCuts) relative = relative && !p.isOwned[cuts.cuts()[c].distal];
    for (const model::BodyLoad& l : m.bodyLoads()) relative = relative && cuts.subchainOf(l.body) != s;
    for (const model::PointToPointElement& e : m.pointToPoint())
      for (int b : {e.bodyA, e.bodyB}) relative = relative && (b < 0 || cuts.subchainOf(b) != s);
    p.relativePoses[s] = relative;
  }
}

/// The kinematics this process needs: everything of its own subchains;
/// poses and twists of those proximal to them (their bases' motion comes
/// from there, unless they form their poses relative to their base) and of
/// loop and point-to-point partners; the base body of its distal neighbours
/// (their cut geometry). A subchain whose poses are needed that way stays in
/// world, which may need more poses: repeated until nothing changes.
/// With `ownOnly` (path states or a distributed state), a process forms the
/// kinematics of its own subchains alone (and its distal neighbours' bases).
void planNeeds(const Model& m, const CutSet& cuts, bool ownOnly, HybridPlan& p)
{
  const int ns = static_cast<int>(cuts.subchains().size());
  for (bool settled = false; !settled;) {
    p.need.assign(ns, 0);
    auto markProximal = [&](int s, char what) {
      for (; s >= 0;) {
        p.need[s] |= what;
        if (p.relativePoses[s]) return;
        const int base = cuts.subchains()[s].baseCut;
        s = base >= 0 ? cuts.cuts()[base].proximal : -1;
        what = HybridPlan::kNeedPoses;
      }
    };
    for (int s : p.owned) {
      if (ownOnly)
        p.need[s] |= HybridPlan::kNeedAll;
      else
        markProximal(s, HybridPlan::kNeedAll);
    }
    // (distributed: the partners' states come by message)
    for (const model::CutJoint& c : cuts.cuts())
      if (c.isLoop() && !p.distributed && (p.isOwned[c.distal] || (c.proximal >= 0 && p.isOwned[c.proximal]))) {
        markProximal(c.distal, HybridPlan::kNeedPoses);
        if (c.proximal >= 0) markProximal(c.proximal, HybridPlan::kNeedPoses);
      }
    for (const model::PointToPointElement& e : m.pointToPoint())
      for (int b : {e.bodyA, e.bodyB})
        if (b >= 0 && !p.distributed) markProximal(cuts.subchainOf(b), HybridPlan::kNeedPoses);
    for (int s : p.owned)
      for (int c : cuts.subchains()[s].distalCuts) p.need[cuts.cuts()[c].distal] |= HybridPlan::kNeedBase;
    settled = true;
    for (int s = 0; s < ns; ++s)
      if (p.relativePoses[s] && (p.need[s] & (HybridPlan::kNeedPoses | HybridPlan::kNeedBase))) {
        p.relativePoses[s] = 0;
        settled = false;
      }
  }
  p.anyRelative = std::any_of(p.relativePoses.begin(), p.relativePoses.end(), [](char r) { return r != 0; });
  p.needsAll = std::all_of(p.need.begin(), p.need.end(), [](char n) { return (n & HybridPlan::kNeedAll) != 0; });
}

/// The parallel prefix of the parents' states (HybridExchange::sendPrefix):
/// the cuts between two processes' subchains, each with the nearest one
/// below it; then pointer jumping: in each round every such cut's partial
/// state takes in that of the cut it points to, and points to where that one
/// pointed. A cut's partial state is held by the process of its proximal
/// subchain.
void planPrefix(const CutSet& cuts, const std::vector<int>& owner, HybridPlan& p)
{
  const int nc = static_cast<int>(cuts.cuts().size());
  p.crossingBelow.assign(nc, -1);
  if (!p.prefix) return;
  auto crosses = [&](int c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    return !cut.isLoop() && cut.proximal >= 0 && owner[cut.proximal] != owner[cut.distal];
  };
  for (int c = 0; c < nc; ++c) {
    if (!crosses(c)) continue;
    for (int s = cuts.cuts()[c].proximal;;) {
      const int b = cuts.subchains()[s].baseCut;
      if (b < 0 || cuts.cuts()[b].proximal < 0) break;
      if (crosses(b)) {
        p.crossingBelow[c] = b;
        break;
      }
      s = cuts.cuts()[b].proximal;
    }
  }
  for (std::vector<int> jump = p.crossingBelow;;) {
    std::vector<HybridPlan::PrefixStep> sends, steps;
    std::vector<int> next(nc, -1);
    for (int c = 0; c < nc; ++c) {
      if (!crosses(c) || jump[c] < 0) continue;
      next[c] = jump[jump[c]];
      const bool mine = p.isOwned[cuts.cuts()[c].proximal], fromMine = p.isOwned[cuts.cuts()[jump[c]].proximal];
      if (mine)
        steps.push_back({c, jump[c]});
      else if (fromMine)
        sends.push_back({c, jump[c]});
    }
    if (std::all_of(jump.begin(), jump.end(), [](int j) { return j < 0; })) break;
    p.prefixSends.push_back(std::move(sends));
    p.prefixSteps.push_back(std::move(steps));
    jump = std::move(next);
  }
}

/// The cuts this process touches and owns rows of, and (distributed) the
/// paths of the parents' states it forms for its distal neighbours on
/// other processes: from the proximal subchain's base's parent (the ground
/// for a world subchain), or with the prefix from the parent of the nearest
/// crossing cut below (or the ground).
void planCuts(const Model& m, const CutSet& cuts, HybridPlan& p)
{
  const int ns = static_cast<int>(cuts.subchains().size()), nc = static_cast<int>(cuts.cuts().size());
  p.remoteDistal.assign(ns, {});
  p.rowCuts.assign(ns, {});
  for (int c = 0; c < nc; ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    p.rowCuts[cut.distal].push_back(c);
    if (p.isOwned[cut.distal] || (cut.proximal >= 0 && p.isOwned[cut.proximal])) p.touchingCuts.push_back(c);
    if (p.isOwned[cut.distal]) p.ownedRowCuts.push_back(c);
    if (!p.distributed || cut.isLoop() || cut.proximal < 0 || !p.isOwned[cut.proximal] || p.isOwned[cut.distal] ||
        p.relativePoses[cut.proximal])
      continue;
    const int below = p.crossingBelow[c];
    const int from = p.prefix ? (below >= 0 ? cuts.cuts()[below].parentBody : -1)
                              : m.parent(cuts.subchains()[cut.proximal].bodies[0]);
    p.remoteDistal[cut.proximal].push_back({c, cut.parentBody, from});
  }
  if (p.distributed) {
    p.formedCuts = p.touchingCuts;
  } else {
    p.formedCuts.resize(nc);
    std::iota(p.formedCuts.begin(), p.formedCuts.end(), 0);
  }
}

/// The bodies whose applied loads this process reads: those of its own
/// subchains, the bodies of cut joints (their own springs and dampers act
/// on both sides), and every body of a body load or point-to-point element,
/// which the applied loads add to (their kinematics are formed: planNeeds()).
/// Distributed, the others' q and v are not here; a distal base's joint
/// loads come from its cut joint's state by message.
void planLoadBodies(const Model& m, const CutSet& cuts, HybridPlan& p)
{
  std::vector<char> wanted(m.nbody(), 0);
  for (int s : p.owned)
    for (int k : cuts.subchains()[s].bodies) wanted[k] = 1;
  if (!p.distributed)
    for (const model::CutJoint& c : cuts.cuts()) {
      if (c.child >= 0) wanted[c.child] = 1;
      if (c.parentBody >= 0) wanted[c.parentBody] = 1;
    }
  for (const model::BodyLoad& l : m.bodyLoads()) wanted[l.body] = 1;
  for (const model::PointToPointElement& e : m.pointToPoint())
    for (int b : {e.bodyA, e.bodyB})
      if (b >= 0) wanted[b] = 1;
  for (int k = 0; k < m.nbody(); ++k)
    if (wanted[k]) p.loadBodies.push_back(k);
}

}  // namespace

HybridPlan planHybrid(const Model& m, const CutSet& cuts, const std::vector<int>& owned,
                      const std::vector<int>& ownerOfSubchain, const HybridPlanOptions& o)
{
  const int ns = static_cast<int>(cuts.subchains().size());
  HybridPlan p;
  p.owned = owned;
  p.pointToPoint = o.pointToPoint;
  p.isOwned.assign(ns, 0);
  for (int s : owned) {
    if (s < 0 || s >= ns)
      throw std::invalid_argument("HybridDynamics: owned subchain " + std::to_string(s) + " is not one of the " +
                                  std::to_string(ns));
    p.isOwned[s] = 1;
  }
  if (o.pointToPoint && o.distributedState) {
    if (static_cast<int>(ownerOfSubchain.size()) != ns)
      throw std::invalid_argument("HybridDynamics: the exchange's ownerOfSubchain needs one process per subchain");
    p.distributed = true;
    planBodyStates(m, cuts, ownerOfSubchain, p);
  }
  p.prefix = p.distributed && o.prefix && !o.alwaysRelativePoses;
  planRelativePoses(m, cuts, o, p);
  // Path states round differently from the sweeps. The cut joints' geometry
  // is then made consistent from the states the exchange carries; a loop
  // joint's, formed by both of its processes from their world poses, is
  // not: with loops, the proximal poses.
  const bool pathStates = !p.distributed && o.pointToPoint && !cuts.hasLoops();
  planNeeds(m, cuts, pathStates || p.distributed, p);
  if (pathStates)
    for (int s : p.owned) {
      const int base = cuts.subchains()[s].baseCut;
      if (base < 0 || p.relativePoses[s]) continue;
      const model::CutJoint& cut = cuts.cuts()[base];
      if (cut.isLoop() || cut.proximal < 0 || p.isOwned[cut.proximal]) continue;
      p.pathStateParents.push_back(cut.parentBody);
    }
  planPrefix(cuts, ownerOfSubchain, p);
  planCuts(m, cuts, p);
  planLoadBodies(m, cuts, p);
  return p;
}

}  // namespace catena::dynamics
