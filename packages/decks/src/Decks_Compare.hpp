#pragma once
/// \file Decks_Compare.hpp
/// The deck's "Compare" list: the solver configurations that `catena compare`
/// evaluates along one reference trajectory (docs/input-decks.md). Each
/// configuration has its own "Linear Solver", "Preconditioner" and "Cut
/// Joints", read exactly as the deck's top-level ones (a list left out is the
/// deck's own); "Sweep" spells the cartesian product of solver types,
/// preconditioners, hold orders and cut methods in a few lines.
#include <memory>
#include <string>
#include <vector>

#include "Decks_Deck.hpp"

namespace catena::decks {

struct SolverConfiguration {
  std::string name;
  std::string path;  ///< where the deck defines it, for messages: "Catena/Compare/Configurations/cg"
  CutOptions cuts;
  /// as Deck::linearSolver and Deck::preconditioner: Catena's keys checked, the rest for Belos / Ifpack2
  std::shared_ptr<const Teuchos::ParameterList> linearSolver, preconditioner;

  // what the table shows
  std::string solver;          ///< "Pseudo Block CG", "Direct (Sparse LDLT)", "Dense"
  std::string preconditionerName;  ///< "Jacobi", "ILUT", ...; "-" for direct solves
  int holdOrder = -1;          ///< warm-start hold order; -1 for direct solves, which have none
  std::string cutMethod;       ///< "None", "All", "List (3)", "Balanced", "Balanced (8)"

  bool iterative() const { return holdOrder >= 0; }
};

struct CompareOptions {
  std::vector<SolverConfiguration> configurations;  ///< "Configurations" in deck order, then the sweep's
  /// What the trajectory is integrated with and the errors are measured
  /// against: the hybrid method on the deck's Cut Joints with a sparse direct
  /// solve of Gamma ("Direct", the default), or the uncut O(n) recursion
  /// ("Recursive", and whenever the deck cuts nothing).
  bool recursiveReference = false;
  SolverConfiguration reference;  ///< "Direct": the deck's cuts, Solver Type Direct
  std::string file;         ///< CSV table; default: the results file with "-compare.csv" for ".h5"
  std::string plotFile;     ///< PNG; default: the CSV file with ".png" for ".csv"
  bool plot = true;         ///< write the PNG
  double finalTime = 0.0;   ///< end of the reference trajectory [s]; 0: the deck's Final Time
};

}  // namespace catena::decks
