#include "Driver_Evaluators.hpp"

#include <Teuchos_ParameterList.hpp>

#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::driver {

Evaluator makeEvaluator(const decks::Deck& deck, const std::string& method,
                        const cutjoint::ParallelSession& session)
{
  Evaluator e;
  const model::Model& m = deck.model;
  const bool cut = deck.cuts.method != decks::CutOptions::Method::None || !m.loopJoints().empty();
  const std::string how = method == "auto" ? (cut || session.size() > 1 ? "hybrid" : "recursive") : method;
  if (how != "hybrid" && !m.loopJoints().empty())
    throw std::invalid_argument("--method " + how + ": the model has loop-closing joints ('" +
                                m.loopJoints()[0].joint.name + "'" + (m.loopJoints().size() > 1 ? ", ..." : "") +
                                "), which only the hybrid method handles");
  if (how != "hybrid" && session.size() > 1)
    throw std::invalid_argument("--method " + how + " runs on one rank; use the hybrid method under mpirun");
  if (how == "recursive") {
    e.dynamics = std::make_unique<dynamics::RecursiveDynamics>(m);
    e.description = "sequential O(n) recursion";
  } else if (how == "mass-matrix") {
    e.dynamics = std::make_unique<dynamics::MassMatrixDynamics>(m);
    e.description = "O(n^3) mass matrix";
  } else if (how == "hybrid") {
    e.cuts = std::make_unique<model::CutSet>(deck.cuts.cutSet(m, session.size()));
    const cutjoint::Distribution dist = cutjoint::distribute(*e.cuts, session.size(), session.rank());
    const std::string type = deck.linearSolver->get<std::string>("Solver Type");
    if (type == "Dense") {
      if (session.size() > 1) throw std::invalid_argument("Linear Solver: 'Solver Type' = 'Dense' runs on one rank");
      e.solver = std::make_unique<dynamics::DenseCutSolver>();
      e.description = "hybrid, dense LDL^T";
    } else {
      auto t = std::make_unique<cutjoint::TrilinosCutSolver>(*e.cuts, dist.ownerOfCut, *deck.linearSolver,
                                                            *deck.preconditioner);
      e.trilinos = t.get();
      e.description = "hybrid, " + t->description();
      e.solver = std::move(t);
    }
    auto h = std::make_unique<dynamics::HybridDynamics>(m, *e.cuts, *e.solver, dist.owned, session.summer());
    h->setBaumgarte(deck.constraints.baumgarte);
    e.hybrid = h.get();
    e.dynamics = std::move(h);
    e.description += ", " + std::to_string(e.cuts->cuts().size()) + " cuts, " +
                     std::to_string(e.cuts->subchains().size()) + " subchains on " +
                     std::to_string(session.size()) + " ranks";
  } else {
    throw std::invalid_argument("--method '" + method + "' is not one of recursive, mass-matrix, hybrid, auto");
  }
  return e;
}

}  // namespace catena::driver
