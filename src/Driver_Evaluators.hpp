#pragma once
/// \file Driver_Evaluators.hpp
/// The formulation a run uses: the sequential O(n) recursion, the O(n^3)
/// reference, or the hybrid cut-joint method with its Gamma F_c = Psi solver.
#include <memory>
#include <string>

#include "CutJoint_Parallel.hpp"
#include "CutJoint_Solver.hpp"
#include "Decks_Deck.hpp"

namespace catena::driver {

struct Evaluator {
  std::unique_ptr<dynamics::DynamicsEvaluator> dynamics;
  std::unique_ptr<dynamics::CutSystemSolver> solver;
  cutjoint::TrilinosCutSolver* trilinos = nullptr;  ///< the solver, when it is Trilinos'
  dynamics::HybridDynamics* hybrid = nullptr;       ///< the dynamics, when hybrid
  std::unique_ptr<model::CutSet> cuts;
  std::string description;
};

/// `method`: "recursive", "mass-matrix", "hybrid", or "auto" (hybrid when the
/// deck cuts joints or runs on several ranks, else recursive).
Evaluator makeEvaluator(const decks::Deck& deck, const std::string& method,
                        const cutjoint::ParallelSession& session);

}  // namespace catena::driver
