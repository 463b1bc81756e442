#pragma once
/// \file Dynamics_HybridPlan.hpp
/// What one process forms and sends in a hybrid evaluation
/// (Dynamics_Hybrid.hpp), decided once from the model, the cut set and who
/// sweeps each subchain: a pure function, so that every process can derive
/// its partners' plans as well as its own, and the decisions are tested on
/// their own (Dynamics_HybridPlan_test.cpp: chains, trees, loops, 1-8
/// processes, each send matched by a receive).
#include <utility>
#include <vector>

#include "Model_CutSet.hpp"

namespace catena::dynamics {

using model::CutSet;
using model::Model;

/// What the caller offers the evaluation (its HybridExchange and HybridOptions).
struct HybridPlanOptions {
  bool pointToPoint = false;         ///< point-to-point messages between processes (HybridExchange::pointToPoint())
  bool distributedState = false;     ///< each process integrates its own subchains' share of the state
  bool prefix = false;               ///< the exchange offers the parallel prefix of the parents' states
  bool alwaysRelativePoses = false;  ///< sweep every subchain that can in its base's frame (tests, benchmarks)
};

struct HybridPlan {
  /// per-subchain masks of the kinematics formed in every call: everything,
  /// the poses and twists of all bodies, everything of the base body alone
  /// (a distal neighbour's cut geometry, eqs. 31-33)
  static constexpr char kNeedAll = 1, kNeedPoses = 2, kNeedBase = 4;
  /// The costs that choose between the two ways of forming the motion of a
  /// subchain whose proximal neighbour another process sweeps, per body, in
  /// units of a body's plain sweep (bench/results/recursion-passes.csv):
  /// swept in its base's frame (Dynamics_RelativePoses.hpp), per body of its
  /// own; or its base's parent's state straight from the coordinates
  /// (Dynamics_PathState.hpp), per body on that parent's path from the
  /// ground. With one subchain per process on a chain the first wins for the
  /// last process from about seven on; with the parallel prefix no path
  /// runs from the ground and the base frame is not chosen.
  static constexpr double kRelativePoseCost = 0.35, kProximalPoseCost = 0.06;

  std::vector<int> owned;      ///< the subchains this process sweeps, as given
  std::vector<char> isOwned;   ///< per subchain
  bool pointToPoint = false;   ///< the exchange carries point-to-point messages
  bool distributed = false;    ///< the state is distributed (granted where asked for with point-to-point messages)
  std::vector<char> need;      ///< per subchain: kNeed* mask
  bool needsAll = true;        ///< every subchain's kinematics formed in every call
  /// per subchain: swept in its base's frame (Dynamics_RelativePoses.hpp),
  /// the inertia half before its base's parent's state arrives
  std::vector<char> relativePoses;
  bool anyRelative = false;
  std::vector<int> remoteProximal;  ///< owned subchains whose proximal neighbour another process sweeps
  /// the parents of owned subchains' bases that another process sweeps whose
  /// state this process forms from their paths (Dynamics_PathState.hpp)
  std::vector<int> pathStateParents;
  /// distributed: owned bodies whose state other processes need, each with
  /// a subchain of the process it goes to; the bodies whose states come here
  std::vector<std::pair<int, int>> bodySends;
  std::vector<int> bodyReceives;
  /// distributed: per owned subchain, the cuts from it to another process's
  /// subchain, with the path whose end state (the cut's parent's) this
  /// process forms and sends: from `from`'s state (-1: the ground)
  struct RemoteDistal {
    int cut, parentBody, from;
  };
  std::vector<std::vector<RemoteDistal>> remoteDistal;
  /// the parallel prefix (HybridExchange::sendPrefix): per round, the steps
  /// that compose `cut`'s partial state with `from`'s, held here, and the
  /// partial states sent from here to `cut`'s holder
  struct PrefixStep {
    int cut, from;
    bool operator==(const PrefixStep& o) const { return cut == o.cut && from == o.from; }
  };
  bool prefix = false;
  std::vector<std::vector<PrefixStep>> prefixSends, prefixSteps;
  /// per cut crossing processes, the nearest such cut below it (-1: none)
  std::vector<int> crossingBelow;
  std::vector<int> touchingCuts;  ///< the cuts one of whose subchains is owned
  std::vector<int> ownedRowCuts;  ///< the cuts whose distal subchain is owned: their F_c rows are current here
  std::vector<int> formedCuts;    ///< the cuts whose geometry this process forms (all, or those it touches)
  std::vector<int> loadBodies;    ///< the bodies whose applied loads this process forms
  std::vector<std::vector<int>> rowCuts;  ///< per subchain: the cuts whose rows its process sends (distal == s)
};

/// The plan of the process that sweeps `owned`. `ownerOfSubchain` (one
/// process per subchain) is read only with point-to-point messages: it says where each
/// message goes. Throws std::invalid_argument for a subchain out of range
/// or a distributed state without one owner per subchain.
HybridPlan planHybrid(const Model& m, const CutSet& cuts, const std::vector<int>& owned,
                      const std::vector<int>& ownerOfSubchain, const HybridPlanOptions& options);

}  // namespace catena::dynamics
