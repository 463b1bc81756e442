#pragma once
/// \file Bench_Solvers.hpp
/// The cut-system solvers the benchmarks compare: parameter lists for
/// TrilinosCutSolver by short names, solvers that time each solve (Catena's
/// Trilinos one, and a lean Eigen CG for reference), and a solver that does
/// nothing (to time the rest of an evaluation).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <Teuchos_ParameterList.hpp>
#include <Tpetra_Core.hpp>

#include "CutJoint_Solver.hpp"
#include "CutJoint_WarmStart.hpp"
#include "Dynamics_Hybrid.hpp"

namespace catena::bench {

/// "Linear Solver" and "Preconditioner" lists of a deck.
struct SolverLists {
  Teuchos::ParameterList linear, prec;
};

/// \param type "Direct" (sparse LDL^T) or a Belos name ("Pseudo Block CG")
/// \param preconditioner jacobi, sgs (symmetric Gauss-Seidel), block (block
///   Jacobi, one block per cut joint), chebyshev (degree 3), riluk (ILU(0)),
///   ilut (threshold ILU, fill 2), cut-blocks (Catena's block Jacobi), rank-ldlt
///   (Catena's sparse LDL^T of each rank's rows), none
inline SolverLists solverLists(const std::string& type, int hold = 0, double tol = 1e-8,
                               const std::string& preconditioner = "jacobi")
{
  SolverLists s;
  s.linear.set("Solver Type", type);
  s.linear.set("Hold Order", hold);
  if (type != "Direct") {
    s.linear.set("Convergence Tolerance", tol);
    s.linear.set("Maximum Iterations", 20000);
  }
  Teuchos::ParameterList& p = s.prec;
  if (preconditioner == "jacobi" || preconditioner == "sgs") {
    p.set("Type", std::string("RELAXATION"));
    p.set("relaxation: type", std::string(preconditioner == "jacobi" ? "Jacobi" : "Symmetric Gauss-Seidel"));
  } else if (preconditioner == "block") {
    p.set("Type", std::string("BLOCK_RELAXATION"));  // Catena gives it one block per cut joint
    p.set("relaxation: type", std::string("Jacobi"));
  } else if (preconditioner == "chebyshev") {
    p.set("Type", std::string("CHEBYSHEV"));
    p.set("chebyshev: degree", 3);
  } else if (preconditioner == "riluk") {
    p.set("Type", std::string("RILUK"));
    p.set("fact: iluk level-of-fill", 0);
  } else if (preconditioner == "ilut") {
    p.set("Type", std::string("ILUT"));
    p.set("fact: ilut level-of-fill", 2.0);
    p.set("fact: drop tolerance", 0.0);
  } else if (preconditioner == "cut-blocks") {
    p.set("Type", std::string("CUT BLOCKS"));  // Catena's block Jacobi, a block per cut joint
  } else if (preconditioner == "rank-ldlt") {
    p.set("Type", std::string("RANK LDLT"));  // each rank's rows by sparse LDL^T
  } else if (preconditioner == "none") {
    p.set("Type", std::string("NONE"));
  } else {
    std::fprintf(stderr, "unknown preconditioner '%s' (jacobi, sgs, block, chebyshev, riluk, ilut, cut-blocks, rank-ldlt, none)\n",
                 preconditioner.c_str());
    std::exit(2);
  }
  return s;
}

/// A cut-system solver that records the wall time and iterations of every solve.
class RecordingSolver : public dynamics::CutSystemSolver {
public:
  void solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t, bool discontinuity,
             std::vector<double>& lambda) final
  {
    const auto t0 = std::chrono::steady_clock::now();
    const int it = solveCounting(cuts, values, t, discontinuity, lambda);
    ns_.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    iterations_.push_back(it);
  }
  /// Forgets the recorded solves.
  void clearRecord()
  {
    ns_.clear();
    iterations_.clear();
  }
  const std::vector<double>& solveNs() const { return ns_; }
  const std::vector<int>& iterations() const { return iterations_; }
  double meanIterations() const { return mean(iterations_); }
  int maxIterations() const { return iterations_.empty() ? 0 : *std::max_element(iterations_.begin(), iterations_.end()); }
  double meanSolveNs() const { return mean(ns_); }

protected:
  /// Solves and returns the iterations it took (0 for a direct solve).
  virtual int solveCounting(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                            bool discontinuity, std::vector<double>& lambda) = 0;

private:
  template <class V>
  static double mean(const V& v)
  {
    double s = 0.0;
    for (auto x : v) s += x;
    return v.empty() ? 0.0 : s / v.size();
  }
  std::vector<double> ns_;
  std::vector<int> iterations_;
};

/// Catena's TrilinosCutSolver, recorded (on the benchmark process's ranks).
class TimedCutSolver : public RecordingSolver {
public:
  TimedCutSolver(const model::CutSet& cuts, std::vector<int> owner, const SolverLists& lists)
      : solver_(cuts, std::move(owner), lists.linear, lists.prec, Tpetra::getDefaultComm())
  {
  }
  const cutjoint::SolveStats& stats() const { return solver_.stats(); }

private:
  int solveCounting(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t, bool discontinuity,
                    std::vector<double>& lambda) override
  {
    solver_.solve(cuts, values, t, discontinuity, lambda);
    return solver_.stats().iterations;
  }
  cutjoint::TrilinosCutSolver solver_;
};

/// A lean Jacobi-preconditioned CG (Eigen's, one process) on the same Gamma,
/// warm-started by the same hold and converged to the same |r| / |Psi|: what
/// the paper's PCG costs without Tpetra's, Ifpack2's and Belos' overheads.
class EigenCgSolver : public RecordingSolver {
public:
  explicit EigenCgSolver(int holdOrder = 0, double tol = 1e-8) : hold_(holdOrder)
  {
    cg_.setTolerance(tol);
    cg_.setMaxIterations(20000);
  }

private:
  int solveCounting(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t, bool discontinuity,
                    std::vector<double>& lambda) override
  {
    const int n = cuts.rowCount();
    triplets_.clear();
    for (const auto& b : values.gamma) {
      const model::CutJoint& r = cuts.cuts()[b.rowCut];
      const model::CutJoint& c = cuts.cuts()[b.colCut];
      const double* v = values.value(b);
      for (int i = 0; i < r.rows; ++i)
        for (int j = 0; j < c.rows; ++j) triplets_.emplace_back(r.rowAdr + i, c.rowAdr + j, *v++);
    }
    gamma_.resize(n, n);
    gamma_.setFromTriplets(triplets_.begin(), triplets_.end());
    psi_.setZero(n);
    for (const auto& p : values.psi) {
      const model::CutJoint& r = cuts.cuts()[p.cut];
      psi_.segment(r.rowAdr, r.rows) += p.value.head(r.rows);
    }
    if (guess_.size() != static_cast<std::size_t>(n)) guess_.assign(n, 0.0);
    if (discontinuity) hold_.reset();
    hold_.predict(t, guess_);
    cg_.compute(gamma_);
    const Eigen::VectorXd x = cg_.solveWithGuess(psi_, Eigen::Map<const Eigen::VectorXd>(guess_.data(), n));
    std::copy(x.data(), x.data() + n, guess_.begin());
    std::copy(x.data(), x.data() + n, lambda.begin());
    hold_.record(t, guess_);
    return static_cast<int>(cg_.iterations());
  }
  cutjoint::HoldExtrapolator hold_;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> gamma_;
  Eigen::VectorXd psi_;
  std::vector<double> guess_;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::DiagonalPreconditioner<double>> cg_;
};

/// Leaves F_c as it is: times everything of an evaluation but the solve.
class NoCutSolve : public dynamics::CutSystemSolver {
public:
  void solve(const model::CutSet&, const dynamics::CutSystemValues&, double, bool, std::vector<double>&) override {}
};

}  // namespace catena::bench
