#pragma once
/// \file Dynamics_CutSystem.hpp
/// The cut-joint system Gamma F_c = Psi (eq. 35) as the subchains hand it to
/// a solver, the solver interface, and the dense solves used for small
/// systems, tests, and as the rank-revealing fallback when Gamma is singular.
///
/// Gamma = C M^-1 C^T is positive definite when the cut constraints are
/// independent (always, for cuts of a tree). Loop-closing joints can make
/// them dependent (a planar four-bar closed by a spatial revolute joint has
/// three redundant rows) or locked; Gamma is then singular, the loads are not
/// unique but the accelerations are, and the minimum-norm solution gives them.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "Model_CutSet.hpp"
#include "Spatial_Types.hpp"

namespace catena::dynamics {

using model::CutSet;
using spatial::Mat6;
using spatial::Vec6;

/// The values of Gamma and Psi that the subchains of one process contribute;
/// blocks with the same (row, column) cut add up.
struct CutSystemValues {
  /// A block of cuts (rowCut, colCut): its rows(rowCut) x rows(colCut)
  /// entries, row-major, at `entries[offset]` (packed: a planar loop's 2 x 2
  /// block is four doubles, not a 6 x 6 slot).
  struct Block {
    int rowCut = 0, colCut = 0, offset = 0;
  };
  std::vector<Block> gamma;
  /// The blocks' entries: the first `entryCount` are in use (the storage is
  /// kept from evaluation to evaluation, not zeroed).
  std::vector<double> entries;
  std::size_t entryCount = 0;
  struct Rhs {
    int cut = 0;
    Vec6 value;  ///< rows(cut) used
  };
  std::vector<Rhs> psi;

  /// Empties the lists (keeps the storage).
  void clear()
  {
    gamma.clear();
    psi.clear();
    entryCount = 0;
  }
  /// Room for n more entries at `entryCount`; returns where they start.
  double* appendEntries(std::size_t n)
  {
    if (entries.size() < entryCount + n) entries.resize(std::max(entryCount + n, 2 * entries.size()));
    double* at = entries.data() + entryCount;
    entryCount += n;
    return at;
  }
  /// Block b's entries (row-major).
  const double* value(const Block& b) const { return entries.data() + b.offset; }
};

/// How well Gamma determines F_c, as a solver found it.
struct GammaConditioning {
  int rows = 0;
  int rank = 0;                     ///< numerical rank (rows when regular)
  double pivotRatio = 1.0;          ///< smallest / largest pivot (or eigenvalue)
  std::vector<int> dependentCuts;   ///< cuts whose rows span Gamma's null space
};

/// Solves Gamma F_c = Psi. The Trilinos (Tpetra, Belos, Ifpack2, Amesos2)
/// implementation lives in the cutjoint package; DenseCutSolver here.
class CutSystemSolver {
public:
  using WarningSink = std::function<void(const std::string&)>;
  virtual ~CutSystemSolver() = default;
  /// \param[in] t time of the evaluation, for warm starts
  /// \param[in] discontinuity the applied loads jumped since the last solve
  ///   (earlier solutions predict nothing)
  /// \param[in,out] lambda the rowCount() load measure numbers: on return,
  ///   every row of a cut that touches this process's subchains
  virtual void solve(const CutSet& cuts, const CutSystemValues& values, double t, bool discontinuity,
                     std::vector<double>& lambda) = 0;

  /// Where warnings about a singular or badly conditioned Gamma go (default:
  /// standard error; an empty sink silences them).
  void setWarningSink(WarningSink sink) { warn_ = std::move(sink); }
  /// Solves since construction that found Gamma singular and used the
  /// minimum-norm solution.
  long long singularSolves() const { return singularSolves_; }

protected:
  /// Warns when Gamma turns singular or badly conditioned, or its rank
  /// changes, naming the cut joints involved and the time; counts singular solves.
  void reportConditioning(const CutSet& cuts, double t, const GammaConditioning& c);
  /// Sends one line to the warning sink (if any).
  void warn(const std::string& line) const
  {
    if (warn_) warn_(line);
  }

private:
  WarningSink warn_ = defaultWarningSink();
  static WarningSink defaultWarningSink();
  long long singularSolves_ = 0;
  int reportedRank_ = -1;
  bool reportedIllConditioned_ = false;
};

/// Pivot ratio below which Gamma counts as singular, and below which it is
/// reported as badly conditioned.
constexpr double kSingularPivotRatio = 1e-11;
constexpr double kIllConditionedPivotRatio = 1e-8;

/// Assembles Gamma and Psi densely on one process.
void assembleDense(const CutSet& cuts, const CutSystemValues& values, Eigen::MatrixXd& gamma,
                   Eigen::VectorXd& psi);

/// Minimum-norm solution of the symmetric positive semidefinite Gamma x = Psi
/// by its eigendecomposition, with the rank and the cuts that span its null
/// space (the redundant or locked constraints).
Eigen::VectorXd solveMinimumNorm(const CutSet& cuts, const Eigen::MatrixXd& gamma,
                                 const Eigen::VectorXd& psi, GammaConditioning& conditioning);

/// Dense LDL^T of the whole Gamma: exact, for small systems and tests; falls
/// back to the minimum-norm solve when Gamma is singular.
class DenseCutSolver : public CutSystemSolver {
public:
  void solve(const CutSet& cuts, const CutSystemValues& values, double t, bool discontinuity,
             std::vector<double>& lambda) override;
};

}  // namespace catena::dynamics
