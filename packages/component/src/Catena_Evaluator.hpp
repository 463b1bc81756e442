#pragma once
/// \file Catena_Evaluator.hpp
/// The formulation a run uses: the sequential O(n) recursion, the O(n^3)
/// reference, or the hybrid cut-joint method with its Gamma F_c = Psi solver.
#include <memory>
#include <string>
#include <vector>

#include "CutJoint_Parallel.hpp"
#include "CutJoint_Solver.hpp"
#include "Decks_Deck.hpp"

namespace catena::component {

/// Forwards to another cut solver and adds up the wall time of its solves
/// (assembly, preconditioner compute and solve), which SolveStats leaves out.
class TimedCutSolver : public dynamics::CutSystemSolver {
public:
  explicit TimedCutSolver(std::unique_ptr<dynamics::CutSystemSolver> inner) : inner_(std::move(inner)) {}
  void solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t, bool discontinuity,
             std::vector<double>& lambda) override;
  double seconds() const { return seconds_; }  ///< in solve() since construction, failed solves included
  double lastSeconds() const { return last_; }

private:
  std::unique_ptr<dynamics::CutSystemSolver> inner_;
  double seconds_ = 0.0, last_ = 0.0;
};

struct Evaluator {
  std::unique_ptr<dynamics::DynamicsEvaluator> dynamics;
  std::unique_ptr<TimedCutSolver> solver;
  dynamics::CutSystemSolver* cutSolver = nullptr;   ///< the solver inside `solver`
  cutjoint::TrilinosCutSolver* trilinos = nullptr;  ///< the solver, when it is Trilinos'
  dynamics::HybridDynamics* hybrid = nullptr;       ///< the dynamics, when hybrid
  std::unique_ptr<model::CutSet> cuts;
  std::string description;
  /// each rank evaluates with, and integrates, only its share of the state
  /// (HybridDynamics::distributedState())
  bool distributed = false;
};

/// `method`: "recursive", "mass-matrix", "hybrid", or "auto" (hybrid when the
/// deck cuts joints or runs on several ranks, else recursive). With
/// `distributeState`, a hybrid evaluator on several ranks distributes the
/// state where the model allows (Evaluator::distributed).
Evaluator makeEvaluator(const decks::Deck& deck, const std::string& method,
                        const cutjoint::ParallelSession& session, bool distributeState = false);

/// The hybrid method on the cut set `cuts` makes of `m`, with the solver of a
/// "Linear Solver" and "Preconditioner" list pair (the deck's, or one of its
/// Compare configurations').
Evaluator makeHybridEvaluator(const model::Model& m, const decks::CutOptions& cuts,
                              const Teuchos::ParameterList& linearSolver,
                              const Teuchos::ParameterList& preconditioner,
                              const decks::ConstraintOptions& constraints,
                              const cutjoint::ParallelSession& session, bool distributeState = false);

}  // namespace catena::component
