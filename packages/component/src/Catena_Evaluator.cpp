#include "Catena_Evaluator.hpp"

#include <chrono>

#include <Teuchos_ParameterList.hpp>

#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::component {

void TimedCutSolver::solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                           bool discontinuity, std::vector<double>& lambda)
{
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto addTime = [&] {
    last_ = std::chrono::duration<double>(clock::now() - start).count();
    seconds_ += last_;
  };
  try {
    inner_->solve(cuts, values, t, discontinuity, lambda);
  } catch (...) {
    addTime();
    throw;
  }
  addTime();
}

Evaluator makeHybridEvaluator(const model::Model& m, const decks::CutOptions& cutOptions,
                              const Teuchos::ParameterList& linearSolver,
                              const Teuchos::ParameterList& preconditioner,
                              const decks::ConstraintOptions& constraints,
                              const cutjoint::ParallelSession& session, bool distributeState)
{
  Evaluator e;
  e.cuts = std::make_unique<model::CutSet>(cutOptions.cutSet(m, session.size()));
  const cutjoint::Distribution dist = cutjoint::distribute(*e.cuts, session.size(), session.rank());
  const std::string type = linearSolver.get<std::string>("Solver Type");
  std::unique_ptr<dynamics::CutSystemSolver> solver;
  if (type == "Dense") {
    if (session.size() > 1) throw std::invalid_argument("Linear Solver: 'Solver Type' = 'Dense' runs on one rank");
    solver = std::make_unique<dynamics::DenseCutSolver>();
    e.description = "hybrid, dense LDL^T";
  } else {
    auto t = std::make_unique<cutjoint::TrilinosCutSolver>(*e.cuts, dist.ownerOfCut, linearSolver, preconditioner,
                                                    session.comm());
    e.trilinos = t.get();
    e.description = "hybrid, " + t->description();
    solver = std::move(t);
  }
  e.cutSolver = solver.get();
  e.solver = std::make_unique<TimedCutSolver>(std::move(solver));
  dynamics::HybridOptions options;
  options.distributedState = distributeState;
  auto h = std::make_unique<dynamics::HybridDynamics>(m, *e.cuts, *e.solver, dist.owned, session.exchange(*e.cuts, dist),
                                                      options);
  h->setBaumgarte(constraints.baumgarte);
  e.hybrid = h.get();
  e.distributed = h->distributedState();
  e.dynamics = std::move(h);
  e.description += ", " + std::to_string(e.cuts->cuts().size()) + " cuts, " +
                   std::to_string(e.cuts->subchains().size()) + " subchains on " +
                   std::to_string(session.size()) + " ranks" +
                   (session.size() > 1 ? (e.distributed ? ", state distributed" : ", state on every rank") : "");
  return e;
}

Evaluator makeEvaluator(const decks::Deck& deck, const std::string& method,
                        const cutjoint::ParallelSession& session, bool distributeState)
{
  const model::Model& m = deck.model;
  const bool cut = deck.cuts.method != decks::CutOptions::Method::None || !m.loopJoints().empty();
  const std::string how = method == "auto" ? (cut || session.size() > 1 ? "hybrid" : "recursive") : method;
  if (how != "hybrid" && !m.loopJoints().empty())
    throw std::invalid_argument("--method " + how + ": the model has loop-closing joints ('" +
                                m.loopJoints()[0].joint.name + "'" + (m.loopJoints().size() > 1 ? ", ..." : "") +
                                "), which only the hybrid method handles");
  if (how != "hybrid" && session.size() > 1)
    throw std::invalid_argument("--method " + how + " runs on one rank; use the hybrid method under mpirun");
  if (how == "hybrid")
    return makeHybridEvaluator(m, deck.cuts, *deck.linearSolver, *deck.preconditioner, deck.constraints, session,
                               distributeState);
  Evaluator e;
  if (how == "recursive") {
    e.dynamics = std::make_unique<dynamics::RecursiveDynamics>(m);
    e.description = "sequential O(n) recursion";
  } else if (how == "mass-matrix") {
    e.dynamics = std::make_unique<dynamics::MassMatrixDynamics>(m);
    e.description = "O(n^3) mass matrix";
  } else {
    throw std::invalid_argument("--method '" + method + "' is not one of recursive, mass-matrix, hybrid, auto");
  }
  return e;
}

}  // namespace catena::component
