// HybridPlan on its own: for chains, trees and mechanisms with loops cut
// into up to 12 subchains over 1-8 processes, every process's plan is
// derived, and what one plans to send is checked against what the others
// plan to receive: body states, the parallel prefix's partial states round
// by round, the parents' states of distal neighbours; every cut's rows are
// owned by exactly one process; the kinematics each process forms cover
// what it sweeps. The evaluations that follow the plans are tested against
// the uncut recursion in Dynamics_Hybrid_test.cpp and cutjoint's tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "Dynamics_HybridPlan.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using namespace catena::dynamics;
using model::CutSet;
using model::JointType;

namespace {

struct Scenario {
  std::string name;
  Model model;
};

std::vector<Scenario> scenarios()
{
  std::vector<Scenario> out;
  test::RandomTreeOptions chain;
  chain.nbody = 40;
  chain.seed = 3;
  chain.branching = 0.0;
  chain.newRoot = 0.0;
  chain.loads = false;
  chain.types = {JointType::Revolute, JointType::Universal, JointType::Spherical};
  out.push_back({"chain", test::randomTree(chain)});
  test::RandomTreeOptions tree;
  tree.nbody = 36;
  tree.seed = 7;
  out.push_back({"tree with loads", test::randomTree(tree)});
  test::RandomTreeOptions loops = tree;
  loops.nbody = 30;
  loops.seed = 11;
  std::vector<double> q;
  out.push_back({"loops", test::randomClosedLoops(loops, {JointType::Revolute, JointType::Spherical}, 11, q)});
  return out;
}

HybridPlanOptions optionsFor(int mode)
{
  HybridPlanOptions o;  // 0: replicated, no link
  o.pointToPoint = mode >= 1;   // 1: link, path states
  o.distributedState = mode >= 2;  // 2: distributed
  o.prefix = mode == 3;            // 3: distributed with the prefix
  o.alwaysRelativePoses = mode == 4;  // 4: distributed, every subchain that can in its base's frame
  return o;
}

std::vector<int> ownedBy(const std::vector<int>& owner, int p)
{
  std::vector<int> s;
  for (int i = 0; i < static_cast<int>(owner.size()); ++i)
    if (owner[i] == p) s.push_back(i);
  return s;
}

bool samePlan(const HybridPlan& a, const HybridPlan& b)
{
  auto rd = [](const HybridPlan& p) {
    std::vector<int> v;
    for (const auto& l : p.remoteDistal)
      for (const HybridPlan::RemoteDistal& r : l) v.insert(v.end(), {r.cut, r.parentBody, r.from, -1});
    return v;
  };
  return a.owned == b.owned && a.need == b.need && a.relativePoses == b.relativePoses &&
         a.distributed == b.distributed && a.pathStateParents == b.pathStateParents && a.bodySends == b.bodySends &&
         a.bodyReceives == b.bodyReceives && rd(a) == rd(b) && a.prefixSends == b.prefixSends &&
         a.prefixSteps == b.prefixSteps && a.touchingCuts == b.touchingCuts && a.ownedRowCuts == b.ownedRowCuts &&
         a.formedCuts == b.formedCuts && a.loadBodies == b.loadBodies && a.rowCuts == b.rowCuts;
}

bool isAncestor(const Model& m, int ancestor, int body)
{
  for (int b = body; b >= 0; b = m.parent(b))
    if (b == ancestor) return true;
  return ancestor < 0;
}

// What the partitions exercised, so that the checks are not vacuous.
struct Seen {
  int pathStates = 0, relative = 0, bodySends = 0, remoteDistal = 0, maxRounds = 0, prefixMessages = 0;
} seen;

// The checks of one partition: `plans[p]` is process p's.
void checkPartition(const Model& m, const CutSet& cuts, const std::vector<int>& owner, const HybridPlanOptions& o,
                    const std::vector<HybridPlan>& plans, const std::string& where)
{
  SCOPED_TRACE(where);
  const int np = static_cast<int>(plans.size()), nc = static_cast<int>(cuts.cuts().size());
  const int ns = static_cast<int>(cuts.subchains().size());
  auto holder = [&](int c) { return owner[cuts.cuts()[c].proximal]; };  // of a crossing cut's partial state
  std::vector<int> rowOwners(nc, 0);
  for (int p = 0; p < np; ++p) {
    const HybridPlan& plan = plans[p];
    SCOPED_TRACE("process " + std::to_string(p));
    ASSERT_EQ(plan.distributed, o.pointToPoint && o.distributedState);
    // what it sweeps, it forms in full, and nothing else
    for (int s = 0; s < ns; ++s) {
      EXPECT_EQ((plan.need[s] & HybridPlan::kNeedAll) != 0, owner[s] == p) << s;
      if (plan.relativePoses[s]) {
        EXPECT_EQ(owner[s], p);
        EXPECT_TRUE(cuts.subchains()[s].loopCuts.empty());
        EXPECT_FALSE(plan.need[s] & (HybridPlan::kNeedPoses | HybridPlan::kNeedBase));
        EXPECT_NE(std::find(plan.remoteProximal.begin(), plan.remoteProximal.end(), s), plan.remoteProximal.end());
      }
    }
    // a distal neighbour's base is formed here for the cut's geometry
    for (int s : plan.owned)
      for (int c : cuts.subchains()[s].distalCuts) EXPECT_TRUE(plan.need[cuts.cuts()[c].distal] != 0);
    for (int c : plan.ownedRowCuts) {
      EXPECT_EQ(owner[cuts.cuts()[c].distal], p);
      ++rowOwners[c];
      EXPECT_NE(std::find(plan.touchingCuts.begin(), plan.touchingCuts.end(), c), plan.touchingCuts.end());
    }
    EXPECT_EQ(plan.formedCuts.size(), plan.distributed ? plan.touchingCuts.size() : cuts.cuts().size());
    // loads: ascending, and every body it sweeps
    EXPECT_TRUE(std::is_sorted(plan.loadBodies.begin(), plan.loadBodies.end()));
    for (int s : plan.owned)
      for (int k : cuts.subchains()[s].bodies)
        EXPECT_TRUE(std::binary_search(plan.loadBodies.begin(), plan.loadBodies.end(), k)) << "body " << k;
    // path states only with a link and a replicated state, never with loops
    if (!o.pointToPoint || plan.distributed || cuts.hasLoops()) {
      EXPECT_TRUE(plan.pathStateParents.empty());
    }
    seen.pathStates += static_cast<int>(plan.pathStateParents.size());
    seen.relative += static_cast<int>(std::count(plan.relativePoses.begin(), plan.relativePoses.end(), 1));
    for (int s : plan.remoteProximal) {
      const model::CutJoint& base = cuts.cuts()[cuts.subchains()[s].baseCut];
      EXPECT_NE(owner[base.proximal], p);
      if (!plan.distributed && !cuts.hasLoops() && !plan.relativePoses[s]) {
        EXPECT_NE(std::find(plan.pathStateParents.begin(), plan.pathStateParents.end(), base.parentBody),
                  plan.pathStateParents.end());
      }
    }
    if (!plan.distributed) {
      EXPECT_TRUE(plan.bodySends.empty() && plan.bodyReceives.empty());
      continue;
    }
    // each body state sent is expected there, and each expected one sent by its holder
    seen.bodySends += static_cast<int>(plan.bodySends.size());
    for (const auto& [body, to] : plan.bodySends) {
      EXPECT_EQ(owner[cuts.subchainOf(body)], p);
      const HybridPlan& there = plans[owner[to]];
      EXPECT_NE(owner[to], p);
      EXPECT_NE(std::find(there.bodyReceives.begin(), there.bodyReceives.end(), body), there.bodyReceives.end());
    }
    for (int body : plan.bodyReceives) {
      const int from = owner[cuts.subchainOf(body)];
      ASSERT_NE(from, p);
      const auto& sends = plans[from].bodySends;
      EXPECT_EQ(std::count_if(sends.begin(), sends.end(),
                              [&](const std::pair<int, int>& x) { return x.first == body && owner[x.second] == p; }),
                1);
    }
    // the parents' states of distal neighbours elsewhere: each such cut once,
    // from an ancestor of the parent (or the ground), and awaited there
    std::set<int> listed;
    for (int s = 0; s < ns; ++s)
      for (const HybridPlan::RemoteDistal& r : plan.remoteDistal[s]) {
        const model::CutJoint& cut = cuts.cuts()[r.cut];
        EXPECT_EQ(cut.proximal, s);
        EXPECT_EQ(owner[s], p);
        EXPECT_NE(owner[cut.distal], p);
        EXPECT_EQ(r.parentBody, cut.parentBody);
        EXPECT_TRUE(r.from != r.parentBody && isAncestor(m, r.from, r.parentBody));
        EXPECT_TRUE(listed.insert(r.cut).second);
        ++seen.remoteDistal;
        const auto& rp = plans[owner[cut.distal]].remoteProximal;
        EXPECT_NE(std::find(rp.begin(), rp.end(), cut.distal), rp.end());
      }
    for (int c = 0; c < nc; ++c) {
      const model::CutJoint& cut = cuts.cuts()[c];
      const bool expected = !cut.isLoop() && cut.proximal >= 0 && owner[cut.proximal] == p &&
                            owner[cut.distal] != p && !plan.relativePoses[cut.proximal];
      EXPECT_EQ(listed.count(c) == 1, expected) << c;
    }
  }
  for (int c = 0; c < nc; ++c) EXPECT_EQ(rowOwners[c], 1) << "cut " << c;
  if (!plans[0].prefix) {
    for (const HybridPlan& plan : plans) EXPECT_TRUE(plan.prefixSends.empty() && plan.prefixSteps.empty());
    return;
  }
  // the prefix: the same rounds everywhere; every partial state sent is
  // composed at its holder in that round, every composition from another
  // process's partial is sent by it; ceil(log2 D) rounds for a depth of D
  // crossing cuts, each pointing to a crossing cut below it
  const std::vector<int>& below = plans[0].crossingBelow;
  int depth = 0;
  for (int c = 0; c < nc; ++c) {
    int d = 0;
    for (int x = c; x >= 0; x = below[x]) {
      if (below[x] >= 0) {
        EXPECT_TRUE(isAncestor(m, cuts.cuts()[below[x]].child, cuts.cuts()[x].parentBody));
      }
      ++d;
    }
    const model::CutJoint& cut = cuts.cuts()[c];
    if (!cut.isLoop() && cut.proximal >= 0 && owner[cut.proximal] != owner[cut.distal]) depth = std::max(depth, d);
  }
  const int rounds = depth <= 1 ? 0 : static_cast<int>(std::ceil(std::log2(depth)));
  seen.maxRounds = std::max(seen.maxRounds, rounds);
  for (const HybridPlan& plan : plans) {
    ASSERT_EQ(static_cast<int>(plan.prefixSteps.size()), rounds);
    ASSERT_EQ(static_cast<int>(plan.prefixSends.size()), rounds);
    EXPECT_EQ(plan.crossingBelow, below);
  }
  for (int r = 0; r < rounds; ++r)
    for (int p = 0; p < np; ++p) {
      for (const HybridPlan::PrefixStep& x : plans[p].prefixSends[r]) {
        EXPECT_EQ(holder(x.from), p);
        const auto& steps = plans[holder(x.cut)].prefixSteps[r];
        EXPECT_NE(holder(x.cut), p);
        EXPECT_NE(std::find(steps.begin(), steps.end(), x), steps.end());
      }
      for (const HybridPlan::PrefixStep& x : plans[p].prefixSteps[r]) {
        EXPECT_EQ(holder(x.cut), p);
        if (holder(x.from) == p) continue;
        const auto& sends = plans[holder(x.from)].prefixSends[r];
        EXPECT_EQ(std::count(sends.begin(), sends.end(), x), 1);
        ++seen.prefixMessages;
      }
    }
}

}  // namespace

TEST(HybridPlan, SendsMatchReceivesOnChainsTreesAndLoopsOverOneToEightProcesses)
{
  std::mt19937 rng(5);
  int partitions = 0;
  for (const Scenario& sc : scenarios())
    for (int ns : {1, 2, 3, 5, 8, 12}) {
      const CutSet cuts = CutSet::balanced(sc.model, ns);
      const int nsub = static_cast<int>(cuts.subchains().size());
      for (int np = 1; np <= 8; ++np)
        for (int assignment = 0; assignment < 2; ++assignment) {
          // contiguous blocks (as the driver deals them) or at random
          std::vector<int> owner(nsub);
          for (int s = 0; s < nsub; ++s)
            owner[s] = assignment == 0 ? s * np / nsub : std::uniform_int_distribution<int>(0, np - 1)(rng);
          for (int mode = 0; mode <= 4; ++mode) {
            const HybridPlanOptions o = optionsFor(mode);
            std::vector<HybridPlan> plans;
            for (int p = 0; p < np; ++p) plans.push_back(planHybrid(sc.model, cuts, ownedBy(owner, p), owner, o));
            checkPartition(sc.model, cuts, owner, o, plans,
                           sc.name + ", " + std::to_string(nsub) + " subchains, " + std::to_string(np) +
                               " processes, assignment " + std::to_string(assignment) + ", mode " +
                               std::to_string(mode));
            // a pure function: the same plan again
            EXPECT_TRUE(samePlan(plans[0], planHybrid(sc.model, cuts, ownedBy(owner, 0), owner, o)));
            ++partitions;
            if (HasFatalFailure()) return;
          }
        }
    }
  EXPECT_EQ(partitions, 3 * 6 * 8 * 2 * 5);
  // every kind of message and decision arose somewhere
  EXPECT_GT(seen.pathStates, 0);
  EXPECT_GT(seen.relative, 0);
  EXPECT_GT(seen.bodySends, 0);
  EXPECT_GT(seen.remoteDistal, 0);
  EXPECT_GE(seen.maxRounds, 2);
  EXPECT_GT(seen.prefixMessages, 0);
  std::printf("path states %d, base frames %d, body sends %d, distal parents %d, prefix messages %d, up to %d rounds\n",
              seen.pathStates, seen.relative, seen.bodySends, seen.remoteDistal, seen.prefixMessages, seen.maxRounds);
}

TEST(HybridPlan, OneProcessFormsEverythingAndSendsNothing)
{
  for (const Scenario& sc : scenarios()) {
    const CutSet cuts = CutSet::balanced(sc.model, 6);
    std::vector<int> all(cuts.subchains().size());
    for (std::size_t s = 0; s < all.size(); ++s) all[s] = static_cast<int>(s);
    const HybridPlan p = planHybrid(sc.model, cuts, all, {}, HybridPlanOptions{});
    EXPECT_TRUE(p.needsAll);
    EXPECT_FALSE(p.anyRelative || p.distributed || p.prefix);
    EXPECT_TRUE(p.remoteProximal.empty() && p.pathStateParents.empty() && p.bodySends.empty());
    EXPECT_EQ(p.formedCuts.size(), cuts.cuts().size());
    EXPECT_EQ(p.touchingCuts, p.formedCuts);
    EXPECT_EQ(p.ownedRowCuts, p.formedCuts);
    EXPECT_EQ(static_cast<int>(p.loadBodies.size()), sc.model.nbody());
  }
}

// The base-frame sweep is chosen where its cost (kRelativePoseCost per own
// body) is below the parent's path state's (kProximalPoseCost per body on
// the path from the ground): on a 64-body chain in eight subchains of 8
// bodies with one process each, 0.35 x 8 = 2.8 against 0.06 x 8s for the
// subchain starting at body 8s: only s = 6 (2.88) and s = 7 (3.36).
TEST(HybridPlan, BaseFrameWhereItCostsLessThanThePathState)
{
  test::RandomTreeOptions chain;
  chain.nbody = 64;
  chain.branching = 0.0;
  chain.newRoot = 0.0;
  chain.loads = false;
  const Model m = test::randomTree(chain);
  std::vector<int> cutAt;
  for (int k = 8; k < 64; k += 8) cutAt.push_back(k);
  const CutSet cuts = CutSet::joints(m, cutAt);
  ASSERT_EQ(cuts.subchains().size(), 8u);
  std::vector<int> owner(8);
  for (int s = 0; s < 8; ++s) owner[s] = s;
  HybridPlanOptions o;
  o.pointToPoint = true;
  for (int p = 0; p < 8; ++p) {
    const HybridPlan plan = planHybrid(m, cuts, {p}, owner, o);
    EXPECT_EQ(plan.relativePoses[p] != 0, p >= 6) << p;
    EXPECT_EQ(plan.pathStateParents.size(), p == 0 || p >= 6 ? 0u : 1u) << p;
  }
  // with the prefix (distributed) no path runs from the ground: never
  o.distributedState = o.prefix = true;
  for (int p = 0; p < 8; ++p) EXPECT_EQ(planHybrid(m, cuts, {p}, owner, o).relativePoses[p], 0) << p;
}

TEST(HybridPlan, RefusesASubchainOutOfRangeAndAnIncompleteOwnership)
{
  test::RandomTreeOptions tree;
  tree.nbody = 12;
  const Model m = test::randomTree(tree);
  const CutSet cuts = CutSet::balanced(m, 3);
  EXPECT_THROW(planHybrid(m, cuts, {0, 7}, {}, HybridPlanOptions{}), std::invalid_argument);
  HybridPlanOptions o;
  o.pointToPoint = o.distributedState = true;
  EXPECT_THROW(planHybrid(m, cuts, {0}, {0, 1}, o), std::invalid_argument);
}
