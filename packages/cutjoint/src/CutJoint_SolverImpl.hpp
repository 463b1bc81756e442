#pragma once
/// \file CutJoint_SolverImpl.hpp
/// TrilinosCutSolver's state (private to the cutjoint package): the Tpetra
/// system and its values (CutJoint_Solver.cpp), the Belos/Ifpack2/Amesos2
/// solvers (CutJoint_SolverKrylov.cpp), and the sparse path on the kept rows
/// of Gamma: redundancy detection, turned rows, the sparse LDL^T and the
/// singular-position solve (CutJoint_SolverSparse.cpp).

#include "CutJoint_Solver.hpp"

#include "CutJoint_Band.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Amesos2.hpp>
#include <BelosCGIter.hpp>
#include <BelosPseudoBlockCGSolMgr.hpp>
#include <BelosStatusTestCombo.hpp>
#include <BelosStatusTestGenResNorm.hpp>
#include <BelosStatusTestMaxIters.hpp>
#include <BelosSolverFactory.hpp>
#include <BelosTpetraAdapter.hpp>
#include <Ifpack2_Factory.hpp>
#include <Ifpack2_Parameters.hpp>
#include <Ifpack2_Relaxation.hpp>
#include <Teuchos_DefaultSerialComm.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Tpetra_Core.hpp>
#include <mpi.h>
#include <Tpetra_CrsMatrix.hpp>
#include <Tpetra_Export.hpp>
#include <Tpetra_Import.hpp>
#include <Tpetra_Vector.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "CutJoint_Operators.hpp"
#include "CutJoint_RankReduction.hpp"
#include "CutJoint_Redundancy.hpp"
#include "CutJoint_SolverTypes.hpp"
#include "CutJoint_WarmStart.hpp"
#include "Model_Text.hpp"

namespace catena::cutjoint {

using namespace detail;

struct TrilinosCutSolver::Impl {
  std::vector<int> owner;
  Teuchos::ParameterList linear, precond;
  std::string solverType, precType, directName, note;
  HoldExtrapolator hold;
  SolveStats stats;
  bool initialized = false;

  Teuchos::RCP<const Teuchos::Comm<int>> comm;
  Teuchos::RCP<const map_type> ownedMap, overlapMap;
  Teuchos::RCP<Tpetra::Export<>> exporter;
  Teuchos::RCP<Tpetra::Import<>> importer;
  Teuchos::RCP<crs_type> gamma;
  Teuchos::RCP<mv_type> psiOverlap, psi, x, xOverlap;
  Teuchos::RCP<prec_type> prec;            ///< an Ifpack2 preconditioner, or
  Teuchos::RCP<CutPreconditioner> ownPrec;  ///< one of Catena's (kOwnPreconditioners)
  Teuchos::RCP<GammaOperator> gammaOp;      ///< Gamma as Belos applies it
  Teuchos::RCP<problem_type> problem;
  Teuchos::RCP<belos_type> belos;
  // CG ("Pseudo Block CG", "Block CG" or "CG" on the one right-hand side,
  // with no keys but those cgKeys() names): Belos' CG iteration and status
  // tests made once and reset at each solve. A solver manager makes them,
  // and their work vectors, at every solve: most of a small solve's cost.
  Teuchos::RCP<Belos::CGIter<SC, mv_type, op_type>> cg;
  Teuchos::RCP<Belos::StatusTestGenResNorm<SC, mv_type, op_type>> cgConverged;
  Teuchos::RCP<Belos::StatusTestCombo<SC, mv_type, op_type>> cgStop;
  bool cgProblemSet = false;
  double cgTolerance = 1e-10;  ///< the kept CG's Convergence Tolerance (relative to |Psi|)
  double krylovTolerance = 1e-10;  ///< Convergence Tolerance, for the explicit residual's check
  /// Makes `cg` where the solver and its keys allow; false where they do not.
  bool makeKeptCg(const Teuchos::ParameterList& params);
  /// One solve by `cg` from x; true when it converged (else `breakdown` may say why).
  bool solveKeptCg(std::string& breakdown);
  Teuchos::RCP<mv_type> residual;  ///< Psi - Gamma x, kept for residualNorms()
  std::vector<GO> ownedGlobal, overlapGlobal;  ///< the global row of each local one, owned and overlap maps
  Teuchos::RCP<amesos_type> direct;
  std::vector<double> guess;

  // "Sparse LDLT": every rank sums the blocks into one fixed pattern and
  // factors the whole (block-banded) Gamma itself, exact on any rank count
  struct BlockSlot {
    int rowCut, colCut, offset;
  };
  std::vector<BlockSlot> slots;
  std::map<std::pair<int, int>, int> slotOf;
  std::vector<double> flat;  ///< block values then Psi
  std::vector<int> blockOffset;                 ///< (values.gamma) its block's place in `flat`
  std::vector<std::pair<int, int>> blockKey;    ///< (values.gamma) its cuts, to check blockOffset
  std::vector<int> diagonalSlot;                ///< (cuts) its diagonal block's slot
  Eigen::SparseMatrix<double> sparse;
  std::vector<int> flatOfValue;  ///< (sparse's stored entries) place in `flat`
  /// the kept rows' LDL^T: of P Gamma P^T (P: AMD's order of the pattern),
  /// its upper triangle `permuted`, written from `sparse` at every solve
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm, permInv;
  Eigen::SparseMatrix<double> permuted;
  std::vector<int> permutedFrom;  ///< (permuted's stored entries) place in sparse's values
  bool ldltAnalyzed = false;
  /// Gamma of a narrow band (a chain, a tree after RCM, a ladder of loops):
  /// factored as it stands by the banded L D L^T instead (`ldlt` unused)
  bool bandedDirect = false;
  BandLdlt bandDirect;
  /// One rank, a banded Gamma, no row dropped or turned: the blocks' entries
  /// added straight into the band (each entry's slot, -1 above the
  /// diagonal) and Psi into psiGlobal, without `flat` and `sparse`; each
  /// entry's row and column give the residual. Laid out by
  /// straightLayout() for the blocks of blockKey.
  std::vector<int> straightSlot, straightRow, straightCol;
  std::vector<dynamics::CutSystemValues::Block> straightBlocks;  ///< the blocks straightSlot was laid out for
  bool straightSolve = false;  ///< the last solveSparse() went this way (`sparse` not filled)
  /// Whether the straight path can take `values`; lays it out the first time.
  bool straightLayout(const model::CutSet& cuts, const dynamics::CutSystemValues& values);
  /// The banded factor's pivot test (factorSparse()'s): every pivot
  /// positive, their ratio at least kSparseRegularPivotRatio.
  bool factorBand(bool stored, double& pivotRatio);
  bool singular = false;  ///< the last iterative solve found Gamma singular

  // the rows of Gamma that repeat others (CutJoint_Redundancy.hpp): found at
  // the first solve and again only when the dropped rows' residual says a
  // rank changed; they are decoupled from the solve (zero rows and columns,
  // a diagonal of `decoupledDiagonal`, zero Psi, so zero loads) and the
  // maps, graphs and preconditioner partition stay as built
  RowSelection selection;
  std::vector<int> droppedIndex;  ///< (rows) position in selection.dropped, -1 if kept
  double decoupledDiagonal = 1.0; ///< the kept rows' mean diagonal at the detection
  long long detections = 0;
  std::vector<model::CutJoint> cutsSeen;
  /// Assembles Gamma on every rank and finds its redundant rows; true when
  /// the selection changed. With `onlyMore`, a selection that keeps fewer
  /// rows than the current one is not taken.
  bool detect(const model::CutSet& cuts, const dynamics::CutSystemValues& values, bool onlyMore);
  bool lastSingular = false;  ///< the last solve was solveSingular()'s
  /// Zeroes the dropped rows and columns of `sparse` (their diagonal: decoupledDiagonal) and of psiGlobal.
  void decouple();
  // cuts whose dropped rows repeat their own kept rows (a planar loop's):
  // their kept rows are turned, at every solve, onto an orthonormal basis
  // of the range of their diagonal block Gamma_cc (rangeBasis()), so that
  // the kept rows are a well conditioned basis of the cut's constraints
  // there (the rows kept at the detection can turn nearly parallel near a
  // singular position, though the cut's constraints are as well posed as
  // before: its rows are then a poor basis, not a dependent one)
  std::vector<char> turned;            ///< (cuts) 1: the cut's rows are turned
  std::vector<CutBlock> basis;  ///< (cuts) Q_c: rows x rows, orthonormal columns on the kept places (column i is row rowAdr+i's), zero on the dropped ones
  std::vector<int> keptPlaces;    ///< per cut in turn, its kept rows' places (0 .. rows-1)
  std::vector<int> keptPlaceAdr;  ///< (cuts + 1) where a cut's places start in keptPlaces
  /// Sets `turned` (and the kept places) after a detection, from the unturned `sparse`.
  void chooseTurned(const model::CutSet& cuts);
  /// x in the turned rows to x in the cut joints' own: x_c = Q_c x'_c.
  void unturn(const model::CutSet& cuts, Eigen::VectorXd& x) const;
  /// The sparse path's solve: Gamma assembled, decoupled and turned, the
  /// kept rows factored, the suspects' Schur complement where they are
  /// singular (lastSingular); x in the turned basis, cond filled.
  void solveSparse(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                   dynamics::GammaConditioning& cond, Eigen::VectorXd& x);
  Eigen::VectorXd sparseX;              ///< the sparse path's loads, kept (no allocation a solve)
  std::vector<double> sparseResidual;  ///< the direct solve's residual, kept likewise
  /// The Belos system's start (the hold's prediction on the owned rows) and
  /// its end: residual, statistics, the rows every rank needs, the hold.
  void startFromHold(double t, bool discontinuity);
  void finishSolve(double t, std::vector<double>& lambda);
  std::vector<char> watchedCuts;  ///< (cuts) 1: the cut has dropped rows (set at the detection)
  int watchedRowCount = 0;        ///< the rows of the watched cuts
  mutable std::vector<double> droppedAcc, droppedSum;  ///< droppedRowsMoved()'s sums, kept to spare allocations
  /// Psi_D - Gamma_D x over every rank against the mean size of the terms of the
  /// rows of the cuts with dropped rows: true when above kDroppedResidualTolerance.
  bool droppedRowsMoved(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                        const std::vector<double>& x) const;
  /// The decoupled Gamma is singular or nearly (a singular position of the
  /// mechanism): the suspects S, rows nearly in the span of the rows before
  /// them (sin^2 < kSuspectTolerance), are solved through their Schur
  /// complement Sc = Gamma_SS - Gamma_SK Gamma_KK^-1 Gamma_KS (|S| x |S|,
  /// dense; sparse LDL^T of Gamma_KK for the rest); Sc's eigenvalues under
  /// kSingularCutoff of Gamma's largest diagonal are the null directions:
  /// Psi's part along them is dropped and the result is taken off the null
  /// vectors they give, the minimum-norm solution to that cutoff.
  Eigen::VectorXd solveSingular(dynamics::GammaConditioning& cond);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> localLdlt;
  bool localAnalyzed = false;
  bool sparseDirect() const { return solverType == "Direct" && (directName == "Sparse LDLT" || directName == "Summed LDLT"); }
  /// "Sparse LDLT" on several ranks whose cuts between ranks join neighbours
  /// only, without loops: the elimination over the ranks instead of the sum
  std::unique_ptr<RankReduction> reduction;
  /// |Psi - Gamma x| and |Psi| of the Trilinos system (collective).
  std::pair<double, double> residualNorms() const
  {
    double sums[2], global[2];
    localResidual(sums);
    if (comm->getSize() > 1) Teuchos::reduceAll(*comm, Teuchos::REDUCE_SUM, 2, sums, global);
    else std::copy(sums, sums + 2, global);
    return {std::sqrt(global[0]), std::sqrt(global[1])};
  }
  /// `residual` = Psi - Gamma x, and |Psi - Gamma x|^2, |Psi|^2 on the local
  /// rows (local): the difference and both sums in one pass over the rows
  /// (Tpetra's update and two norm2 cost more in views and checks than the
  /// arithmetic of a few hundred rows).
  void localResidual(double sums[2]) const
  {
    mv_type& r = *residual;
    gammaOp->apply(*x, r);
    sums[0] = sums[1] = 0.0;
    const auto rv = r.getLocalViewHost(Tpetra::Access::ReadWrite);
    const auto pv = psi->getLocalViewHost(Tpetra::Access::ReadOnly);
    for (std::size_t i = 0; i < rv.extent(0); ++i) {
      const double b = pv(i, 0), e = b - rv(i, 0);
      rv(i, 0) = e;
      sums[0] += e * e;
      sums[1] += b * b;
    }
  }
  /// residualNorms() of this solve where solveKrylov() measured them already.
  std::optional<std::pair<double, double>> measuredResidual;
  /// Sums every rank's blocks into `sparse` and Psi into `psiGlobal`, on every rank.
  /// With `turn`, the turned cuts' rows (below) are turned (none before the first detection).
  void assembleGlobal(const model::CutSet& cuts, const dynamics::CutSystemValues& values, bool turn = true);
  Eigen::VectorXd psiGlobal;
  /// Factors the assembled Gamma; false where its pivots say it is (nearly) singular.
  bool factorSparse(double& pivotRatio);
  /// Minimum-norm solve of the assembled Gamma (dense: Gamma must not be huge).
  Eigen::VectorXd solveMinimumNorm(const model::CutSet& cuts, dynamics::GammaConditioning& cond) const;

  Impl(std::vector<int> own, const Teuchos::ParameterList& ls, const Teuchos::ParameterList& pc,
       const Teuchos::RCP<const Teuchos::Comm<int>>& c)
      : owner(std::move(own)), linear(ls), precond(pc),
        solverType(valueOr<std::string>(ls, "Solver Type", "Pseudo Block CG")),
        precType(preconditionerType(pc)),
        directName(valueOr<std::string>(ls, "Direct Solver", "Sparse LDLT")),
        hold(valueOr<int>(ls, "Hold Order", 1))
  {
    for (const char* k : kOwnKeys) linear.remove(k, false);
    precond.remove("Type", false);
    if (c.is_null()) throw std::invalid_argument("TrilinosCutSolver: the communicator is null");
    comm = c;
  }

  void initialize(const model::CutSet& cuts, const dynamics::CutSystemValues& values);
  /// After the first fill: preconditioners and solvers need a fill-complete Gamma.
  void setupSolvers(const model::CutSet& cuts);
  /// (first owned local row, rows) of each cut joint this rank owns.
  std::vector<std::pair<LO, int>> cutBlocks(const model::CutSet& cuts) const;
  /// Gamma's values and Psi from the blocks, in place (Gamma stays fill-complete).
  void fill(const model::CutSet& cuts, const dynamics::CutSystemValues& values);
  // where fill() puts the blocks' values: each block entry's place among the
  // entries this rank sums (`summedValues`), and for each of Gamma's entries
  // (its value array's order) its row, column and, on one rank, its place
  // in summedValues (-1: none); on several, the summed entries go to the
  // owners of their rows by `entryExporter`
  std::vector<std::vector<int>> blockEntries;  ///< (values.gamma) rows x cols places, row-major
  std::vector<double> summedValues;
  std::vector<GO> entryRow, entryCol;
  std::vector<int> sourceOfEntry;
  /// one rank: every block entry's place in Gamma's value array, in the
  /// blocks' order (empty: through summedValues), and each row's local index
  std::vector<int> blockValuePlaces;
  std::vector<LO> localOfRow;
  /// one rank: the entries of Gamma in dropped rows or columns, for the rows `droppedEntriesOf`
  std::vector<std::size_t> droppedEntries;
  std::vector<int> droppedEntriesOf;
  /// the blocks summed into summedValues, then onto Gamma's values (several
  /// ranks, or dropped rows)
  void fillSummed(const model::CutSet& cuts, const dynamics::CutSystemValues& values);
  Teuchos::RCP<Tpetra::Export<>> entryExporter;
  Teuchos::RCP<mv_type> summed, ownedEntries;
  void layoutEntries(const model::CutSet& cuts, const dynamics::CutSystemValues& values);
};

}  // namespace catena::cutjoint
