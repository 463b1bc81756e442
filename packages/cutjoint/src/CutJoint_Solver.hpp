#pragma once
/// \file CutJoint_Solver.hpp
/// Gamma F_c = Psi (eq. 35) on Trilinos: Gamma and Psi in a Tpetra CrsMatrix
/// and Vector whose rows are distributed with the cut joints' owners, each
/// process summing in what its subchains contribute; solved by a Belos
/// iterative solver with an Ifpack2 preconditioner (warm-started by a hold
/// of earlier solutions), or directly by Amesos2.
///
/// Lifecycle (Ifpack2's): the constructor takes the parameters; the first
/// solve() builds the row maps, graphs and solver objects from the pattern of
/// the contributions (initialize); every solve refills the values (compute)
/// and solves. Trilinos types stay behind this header.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "Dynamics_Hybrid.hpp"

namespace Teuchos {
class ParameterList;
template <class T>
class RCP;
template <class Ordinal>
class Comm;
}  // namespace Teuchos

namespace catena::cutjoint {

/// How the last solve went, and totals since construction.
struct SolveStats {
  int iterations = 0;         ///< of the last solve (0 for direct solves)
  double residual = 0.0;      ///< relative residual |Psi - Gamma F_c| / |Psi| of the last solve
  double condition = -1.0;    ///< Belos' condition estimate of the last solve (CG with "Estimate Condition Number"), -1 if none
  long long solves = 0;
  long long totalIterations = 0;
  double maxResidual = 0.0;
};

class TrilinosCutSolver : public dynamics::CutSystemSolver {
public:
  /// \param cutOwner   rank that owns each cut's rows (the owner of its distal subchain)
  /// \param linearSolver the deck's "Linear Solver" list: "Solver Type" ("Direct",
  ///   "Dense", or a Belos solver name such as "Pseudo Block CG", "GMRES",
  ///   "MINRES", "TFQMR", "BiCGStab"), "Hold Order", "Direct Solver" ("Sparse
  ///   LDLT": exact on any number of ranks, Gamma eliminated over the ranks
  ///   where there are no loops and the cuts between ranks join neighbours
  ///   in rank order only (CutJoint_RankReduction.hpp; SolveStats' residual
  ///   is then not measured, 0), else summed on every rank and factored
  ///   there; "Summed LDLT": always summed; or an Amesos2 name such as
  ///   "KLU2", one rank only);
  ///   everything else goes to Belos unchanged.
  /// \param preconditioner the deck's "Preconditioner" list: "Type" (an Ifpack2
  ///   name: "RELAXATION", "BLOCK_RELAXATION", "ILUT", "RILUK", "CHEBYSHEV",
  ///   "SCHWARZ", or "NONE"); everything else goes to Ifpack2 unchanged.
  ///   BLOCK_RELAXATION gets one block per cut joint unless a partition is given.
  /// \param comm      the ranks of the simulation (ParallelSession::comm()); Gamma's
  ///   rows are distributed over them
  TrilinosCutSolver(const model::CutSet& cuts, std::vector<int> cutOwner,
                    const Teuchos::ParameterList& linearSolver,
                    const Teuchos::ParameterList& preconditioner,
                    const Teuchos::RCP<const Teuchos::Comm<int>>& comm);
  ~TrilinosCutSolver() override;

  void solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
             bool discontinuity, std::vector<double>& lambda) override;

  const SolveStats& stats() const;
  /// Rows of Gamma, and the rows dropped as repeating others (found at the
  /// first solve, CutJoint_Redundancy.hpp): "'joint' row r of R", and as
  /// (joint name, row from 1) pairs. Empty before the first solve.
  int gammaRows() const;
  std::vector<std::string> droppedRows() const;
  std::vector<std::pair<std::string, int>> droppedRowComponents() const;
  /// Times the redundant rows were detected (1 after the first solve; more
  /// where a rank change made the solver look again).
  long long detections() const;
  /// "Pseudo Block CG + RELAXATION", "Direct (KLU2)", ...
  std::string description() const;

  /// The defaults of Catena's own keys in "Linear Solver" (for decks and docs).
  static void setDefaults(Teuchos::ParameterList& linearSolver, Teuchos::ParameterList& preconditioner);

  /// Checks the two lists as the solver will read them: "Solver Type" names
  /// Direct, Dense or a Belos solver, every other key of "Linear Solver" is
  /// Catena's or that Belos solver's (with its type), "Type" names an Ifpack2
  /// preconditioner and every other key of "Preconditioner" is Ifpack2's.
  /// Throws std::invalid_argument "List: 'key' what" (one line) otherwise.
  static void validate(const Teuchos::ParameterList& linearSolver, const Teuchos::ParameterList& preconditioner);

  /// Catena's keys of "Linear Solver" with the Belos solver `belosSolver`'s
  /// valid parameters, and "Type" with every Ifpack2 parameter: for
  /// getValidParameters() and `catena info --valid-parameters`.
  static void validParameters(Teuchos::ParameterList& linearSolver, Teuchos::ParameterList& preconditioner,
                              const std::string& belosSolver = "Pseudo Block CG");

private:
  /// One solve with the current row selection.
  void solveOnce(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                 bool discontinuity, std::vector<double>& lambda);
  /// Its steps: the sparse LDL^T on the kept rows (`Direct`); the Belos
  /// solve, handing a singular position of a loop to the sparse solve; that
  /// sparse solve into the Belos system's solution; whether the
  /// preconditioner fails to compute on any rank (thrown without loops).
  void solveSparseDirect(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                         std::vector<double>& lambda);
  void solveKrylov(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t);
  void sparseSolveIntoSolution(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t);
  bool preconditionerFails(const model::CutSet& cuts, double t);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace catena::cutjoint
