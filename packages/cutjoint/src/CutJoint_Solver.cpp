#include "CutJoint_Solver.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Amesos2.hpp>
#include <BelosPseudoBlockCGSolMgr.hpp>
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
  Teuchos::RCP<crs_type> gammaOverlap, gamma;
  Teuchos::RCP<mv_type> psiOverlap, psi, x, xOverlap;
  Teuchos::RCP<prec_type> prec;
  Teuchos::RCP<problem_type> problem;
  Teuchos::RCP<belos_type> belos;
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
  Eigen::SparseMatrix<double> sparse;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool ldltAnalyzed = false;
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
  // their rows are turned, at every solve, onto the eigenvectors of their
  // diagonal block Gamma_cc, the largest on the kept rows' places, so that
  // the kept rows are the best conditioned basis of the cut's constraints
  // there (the rows kept at the detection can turn nearly parallel near a
  // singular position, though the cut's constraints are as well posed as
  // before: its rows are then a poor basis, not a dependent one)
  std::vector<char> turned;            ///< (cuts) 1: the cut's rows are turned
  std::vector<Eigen::MatrixXd> basis;  ///< (cuts) Q_c: rows x rows, orthogonal; column i is row rowAdr+i's
  /// Sets `turned` after a detection, from the unturned `sparse`.
  void chooseTurned(const model::CutSet& cuts);
  /// x in the turned rows to x in the cut joints' own: x_c = Q_c x'_c.
  void unturn(const model::CutSet& cuts, Eigen::VectorXd& x) const;
  /// The sparse path's solve: Gamma assembled, decoupled and turned, the
  /// kept rows factored, the suspects' Schur complement where they are
  /// singular (lastSingular); x in the turned basis, cond filled.
  Eigen::VectorXd solveSparse(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                              dynamics::GammaConditioning& cond);
  /// The Belos system's start (the hold's prediction on the owned rows) and
  /// its end: residual, statistics, the rows every rank needs, the hold.
  void startFromHold(double t, bool discontinuity);
  void finishSolve(double t, std::vector<double>& lambda);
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
    mv_type r(ownedMap, 1);
    gamma->apply(*x, r);
    r.update(1.0, *psi, -1.0);
    Teuchos::Array<SC> rn(1), bn(1);
    r.norm2(rn());
    psi->norm2(bn());
    return {rn[0], bn[0]};
  }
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
        precType(valueOr<std::string>(pc, "Type", "RELAXATION")),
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
  void fill(const model::CutSet& cuts, const dynamics::CutSystemValues& values);
};

TrilinosCutSolver::TrilinosCutSolver(const model::CutSet& cuts, std::vector<int> cutOwner,
                                     const Teuchos::ParameterList& linearSolver,
                                     const Teuchos::ParameterList& preconditioner,
                                     const Teuchos::RCP<const Teuchos::Comm<int>>& comm)
    : impl_(std::make_unique<Impl>(std::move(cutOwner), linearSolver, preconditioner, comm))
{
  if (impl_->owner.size() != cuts.cuts().size())
    throw std::invalid_argument("TrilinosCutSolver: one owner rank per cut joint is needed");
  if (impl_->comm->getRank() != 0) setWarningSink({});  // one warning per run, not per rank
}

TrilinosCutSolver::~TrilinosCutSolver()
{
  // Trilinos objects freed after Kokkos::finalize abort the process, and
  // after MPI_Finalize print pages of warnings: a solver that outlives
  // either leaks its Trilinos objects instead (docs/library.md, the rules)
  int mpiFinalized = 0;
  MPI_Finalized(&mpiFinalized);
  if (impl_ && impl_->initialized && (!Kokkos::is_initialized() || mpiFinalized)) (void)impl_.release();
}

const SolveStats& TrilinosCutSolver::stats() const { return impl_->stats; }

std::string TrilinosCutSolver::description() const
{
  if (impl_->sparseDirect()) return impl_->reduction ? "Direct (sparse LDL^T, eliminated over the ranks)" : "Direct (sparse LDL^T)";
  if (impl_->solverType == "Direct") return "Direct (Amesos2 " + impl_->directName + ")";
  return impl_->solverType + " + " + impl_->precType + impl_->note + ", hold order " +
         std::to_string(impl_->hold.order());
}

void TrilinosCutSolver::setDefaults(Teuchos::ParameterList& ls, Teuchos::ParameterList& pc)
{
  ls.get<std::string>("Solver Type", "Pseudo Block CG");
  ls.get<int>("Hold Order", 1);
  ls.get<std::string>("Direct Solver", "Sparse LDLT");
  ls.get<double>("Convergence Tolerance", 1e-10);
  ls.get<int>("Maximum Iterations", 1000);
  pc.get<std::string>("Type", "RELAXATION");
}

void TrilinosCutSolver::Impl::initialize(const model::CutSet& cuts, const dynamics::CutSystemValues& values)
{
  const int rank = comm->getRank();
  cutsSeen = cuts.cuts();
  const GO invalid = Teuchos::OrdinalTraits<Tpetra::global_size_t>::invalid();
  // owned rows: the cuts this rank owns; overlap rows: the cuts its subchains touch
  std::vector<GO> ownedRows, overlapRows;
  std::set<int> touched;
  for (const auto& b : values.gamma) touched.insert(b.rowCut);
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    if (owner[c] == rank)
      for (int r = 0; r < cut.rows; ++r) ownedRows.push_back(cut.rowAdr + r);
  }
  for (int c : touched)
    for (int r = 0; r < cuts.cuts()[c].rows; ++r) overlapRows.push_back(cuts.cuts()[c].rowAdr + r);
  ownedMap = Teuchos::rcp(new map_type(invalid, Teuchos::ArrayView<const GO>(ownedRows), 0, comm));
  overlapMap = Teuchos::rcp(new map_type(invalid, Teuchos::ArrayView<const GO>(overlapRows), 0, comm));
  if (static_cast<int>(ownedMap->getGlobalNumElements()) != cuts.rowCount())
    throw std::logic_error("TrilinosCutSolver: the owners do not cover every cut row once");
  {
    // the global block pattern, known to every rank from the cut set
    const auto adj = cuts.couplings();
    int offset = 0;
    for (int c = 0; c < static_cast<int>(adj.size()); ++c)
      for (int d2 : adj[c]) {
        slotOf[{c, d2}] = static_cast<int>(slots.size());
        slots.push_back({c, d2, offset});
        offset += cuts.cuts()[c].rows * cuts.cuts()[d2].rows;
      }
    flat.assign(offset + cuts.rowCount(), 0.0);
  }

  // the graph of Gamma from the pattern of the blocks (eq. 34: a cut couples
  // with the cuts that share a subchain with it)
  std::map<GO, std::set<GO>> pattern;
  for (const auto& b : values.gamma) {
    const model::CutJoint& rc = cuts.cuts()[b.rowCut];
    const model::CutJoint& cc = cuts.cuts()[b.colCut];
    for (int i = 0; i < rc.rows; ++i)
      for (int j = 0; j < cc.rows; ++j) pattern[rc.rowAdr + i].insert(cc.rowAdr + j);
  }
  size_t maxPerRow = 1;
  for (const auto& [row, cols] : pattern) maxPerRow = std::max(maxPerRow, cols.size());
  auto overlapGraph = Teuchos::rcp(new graph_type(overlapMap, maxPerRow));
  for (const auto& [row, cols] : pattern) {
    const std::vector<GO> c(cols.begin(), cols.end());
    overlapGraph->insertGlobalIndices(row, Teuchos::ArrayView<const GO>(c));
  }
  overlapGraph->fillComplete(ownedMap, ownedMap);
  exporter = Teuchos::rcp(new Tpetra::Export<>(overlapMap, ownedMap));
  importer = Teuchos::rcp(new Tpetra::Import<>(ownedMap, overlapMap));
  auto ownedGraph = Teuchos::rcp(new graph_type(ownedMap, 0));
  ownedGraph->doExport(*overlapGraph, *exporter, Tpetra::INSERT);
  ownedGraph->fillComplete(ownedMap, ownedMap);
  gammaOverlap = Teuchos::rcp(new crs_type(overlapGraph));
  gamma = Teuchos::rcp(new crs_type(ownedGraph));
  psiOverlap = Teuchos::rcp(new mv_type(overlapMap, 1));
  psi = Teuchos::rcp(new mv_type(ownedMap, 1));
  x = Teuchos::rcp(new mv_type(ownedMap, 1));
  xOverlap = Teuchos::rcp(new mv_type(overlapMap, 1));
  guess.assign(cuts.rowCount(), 0.0);

  initialized = true;
}

void TrilinosCutSolver::Impl::setupSolvers(const model::CutSet& cuts)
{
  if (sparseDirect()) {
    // nothing to build: the pattern was laid out in initialize()
  } else if (solverType == "Direct") {
    if (comm->getSize() > 1)
      throw std::invalid_argument("Linear Solver: 'Direct Solver' = '" + directName +
                                  "' returned wrong solutions on several ranks in Catena's tests with Debian's Trilinos 13.2; use 'Sparse LDLT'");
    if (!Amesos2::query(directName))
      throw std::invalid_argument("Linear Solver: 'Direct Solver' = '" + directName +
                                  "' is not an Amesos2 solver in this Trilinos (try KLU2)");
    direct = Amesos2::create<crs_type, mv_type>(directName, gamma, x, psi);
  } else {
    if (precType == "BLOCK_RELAXATION") {
      // Ifpack2's block relaxation hangs the run when a rank holds no cut rows
      // (its collectives then differ): such runs get point Jacobi instead
      const int mine = ownedMap->getNodeNumElements() > 0 ? 1 : 0;
      int all = 0;
      Teuchos::reduceAll(*comm, Teuchos::REDUCE_MIN, mine, Teuchos::outArg(all));
      if (all == 0) {
        precType = "RELAXATION";
        precond = Teuchos::ParameterList();
        precond.set("relaxation: type", std::string("Jacobi"));
        note = " (BLOCK_RELAXATION replaced: a rank holds no cut rows)";
      }
    }
    if (precType != "NONE") {
      Ifpack2::Factory factory;
      try {
        prec = factory.create<row_matrix_type>(precType, gamma);
      } catch (const std::exception&) {
        prec = Teuchos::null;
      }
      if (prec.is_null())
        throw std::invalid_argument("Preconditioner: 'Type' = '" + precType +
                                    "' is not an Ifpack2 preconditioner (e.g. RELAXATION, BLOCK_RELAXATION, "
                                    "ILUT, RILUK, CHEBYSHEV, SCHWARZ, NONE)");
      Teuchos::ParameterList p = precond;
      if (precType == "BLOCK_RELAXATION" && !p.isParameter("partitioner: type")) {
        // one block per cut joint: its 6 - nu rows
        const LO nlocal = static_cast<LO>(ownedMap->getNodeNumElements());
        Teuchos::ArrayRCP<LO> part(nlocal);
        LO block = -1, lastCut = -1;
        for (LO i = 0; i < nlocal; ++i) {
          const GO row = ownedMap->getGlobalElement(i);
          LO c = 0;
          while (!(row >= cuts.cuts()[c].rowAdr && row < cuts.cuts()[c].rowAdr + cuts.cuts()[c].rows)) ++c;
          if (c != lastCut) {
            ++block;
            lastCut = c;
          }
          part[i] = block;
        }
        p.set("partitioner: type", std::string("user"));
        // a rank without cut rows still names one (empty) part, as every rank must
        p.set("partitioner: local parts", static_cast<LO>(std::max<LO>(1, block + 1)));
        p.set("partitioner: map", part);
      }
      try {
        prec->setParameters(p);
        prec->initialize();
      } catch (const std::exception& e) {
        throw std::invalid_argument("Preconditioner: Ifpack2's " + precType + ": " + model::trilinosReason(e.what()));
      }
    }
    problem = Teuchos::rcp(new problem_type(gamma, x, psi));
    if (!prec.is_null()) {
      // CG and MINRES keep a symmetric operator with a left preconditioner;
      // BiCGStab takes only a right one, which GMRES and TFQMR also accept
      const bool symmetric = (solverType.find("CG") != std::string::npos && solverType.find("BiCG") == std::string::npos) ||
                             solverType.find("MINRES") != std::string::npos;
      if (symmetric) problem->setLeftPrec(prec);
      else problem->setRightPrec(prec);
    }
    belos_factory_type factory = belosFactory();
    try {
      belos = factory.create(solverType, Teuchos::parameterList());
    } catch (const std::exception& e) {
      throw std::invalid_argument("Linear Solver: 'Solver Type' = '" + solverType +
                                  "' is not a Belos solver (e.g. 'Pseudo Block CG', 'GMRES', 'MINRES', 'TFQMR', 'BiCGStab')");
    }
    // the deck's keys must be ones this Belos solver knows
    const Teuchos::RCP<const Teuchos::ParameterList> valid = belos->getValidParameters();
    auto params = Teuchos::rcp(new Teuchos::ParameterList(linear));
    for (auto it = params->begin(); it != params->end(); ++it)
      if (!valid->isParameter(params->name(it)))
        throw std::invalid_argument("Linear Solver: Belos '" + solverType + "' has no parameter '" +
                                    params->name(it) + "'");
    if (!params->isParameter("Convergence Tolerance")) params->set("Convergence Tolerance", 1e-10);
    // converge relative to |Psi|, not to the first residual: a warm start then saves iterations
    for (const char* scaling : {"Implicit Residual Scaling", "Explicit Residual Scaling"})
      if (valid->isParameter(scaling) && !params->isParameter(scaling))
        params->set(scaling, std::string("Norm of RHS"));
    try {
      belos->setParameters(params);
    } catch (const std::exception& e) {
      throw std::invalid_argument("Linear Solver: Belos' " + solverType + ": " + model::trilinosReason(e.what()));
    }
  }
}

void TrilinosCutSolver::Impl::fill(const model::CutSet& cuts, const dynamics::CutSystemValues& values)
{
  gammaOverlap->resumeFill();
  gammaOverlap->setAllToScalar(0.0);
  std::vector<GO> cols(6);
  std::vector<SC> vals(6);
  for (const auto& b : values.gamma) {
    const model::CutJoint& rc = cuts.cuts()[b.rowCut];
    const model::CutJoint& cc = cuts.cuts()[b.colCut];
    cols.resize(cc.rows);
    vals.resize(cc.rows);
    for (int j = 0; j < cc.rows; ++j) cols[j] = cc.rowAdr + j;
    for (int i = 0; i < rc.rows; ++i) {
      // dropped rows and columns decoupled (their diagonal set after the export)
      const bool rowDropped = droppedIndex[rc.rowAdr + i] >= 0;
      for (int j = 0; j < cc.rows; ++j)
        vals[j] = rowDropped || droppedIndex[cc.rowAdr + j] >= 0 ? 0.0 : b.value(i, j);
      gammaOverlap->sumIntoGlobalValues(rc.rowAdr + i, Teuchos::ArrayView<const GO>(cols),
                                        Teuchos::ArrayView<const SC>(vals));
    }
  }
  gammaOverlap->fillComplete(ownedMap, ownedMap);
  gamma->resumeFill();
  gamma->setAllToScalar(0.0);
  gamma->doExport(*gammaOverlap, *exporter, Tpetra::ADD);
  for (int r : selection.dropped)
    if (ownedMap->isNodeGlobalElement(r)) {
      const GO row = r;
      const SC one = decoupledDiagonal;
      gamma->replaceGlobalValues(row, Teuchos::ArrayView<const GO>(&row, 1), Teuchos::ArrayView<const SC>(&one, 1));
    }
  gamma->fillComplete(ownedMap, ownedMap);

  psiOverlap->putScalar(0.0);
  for (const auto& p : values.psi) {
    const model::CutJoint& rc = cuts.cuts()[p.cut];
    for (int i = 0; i < rc.rows; ++i)
      if (droppedIndex[rc.rowAdr + i] < 0) psiOverlap->sumIntoGlobalValue(rc.rowAdr + i, 0, p.value[i]);
  }
  psi->putScalar(0.0);
  psi->doExport(*psiOverlap, *exporter, Tpetra::ADD);
}

void TrilinosCutSolver::Impl::assembleGlobal(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                             bool turn)
{
  std::fill(flat.begin(), flat.end(), 0.0);
  for (const auto& b : values.gamma) {
    const BlockSlot& sl = slots[slotOf.at({b.rowCut, b.colCut})];
    const int rr = cuts.cuts()[b.rowCut].rows, rc = cuts.cuts()[b.colCut].rows;
    for (int i = 0; i < rr; ++i)
      for (int j = 0; j < rc; ++j) flat[sl.offset + i * rc + j] += b.value(i, j);
  }
  double* psiFlat = flat.data() + flat.size() - cuts.rowCount();
  for (const auto& p : values.psi)
    for (int i = 0; i < cuts.cuts()[p.cut].rows; ++i) psiFlat[cuts.cuts()[p.cut].rowAdr + i] += p.value[i];
  if (comm->getSize() > 1) {
    const std::vector<double> mine = flat;
    Teuchos::reduceAll(*comm, Teuchos::REDUCE_SUM, static_cast<int>(flat.size()), mine.data(), flat.data());
  }
  if (turn && turned.size() == cuts.cuts().size()) {
    // Q_c from the eigenvectors of Gamma_cc: the largest on the kept rows'
    // places (in increasing order), the others on the dropped rows' places;
    // then Gamma_ab -> Q_a^T Gamma_ab Q_b and Psi_c -> Q_c^T Psi_c
    for (std::size_t c = 0; c < turned.size(); ++c) {
      if (!turned[c]) continue;
      const model::CutJoint& cut = cuts.cuts()[c];
      const BlockSlot& sl = slots[slotOf.at({static_cast<int>(c), static_cast<int>(c)})];
      const Eigen::MatrixXd g = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          flat.data() + sl.offset, cut.rows, cut.rows);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g);
      Eigen::MatrixXd& Q = basis[c];
      Q.resize(cut.rows, cut.rows);
      int small = 0, large = cut.rows - 1;
      std::vector<int> keptPlaces, droppedPlaces;
      for (int i = 0; i < cut.rows; ++i) (droppedIndex[cut.rowAdr + i] < 0 ? keptPlaces : droppedPlaces).push_back(i);
      for (int k = static_cast<int>(keptPlaces.size()) - 1; k >= 0; --k) Q.col(keptPlaces[k]) = eig.eigenvectors().col(large--);
      for (int place : droppedPlaces) Q.col(place) = eig.eigenvectors().col(small++);
    }
    for (const BlockSlot& sl : slots) {
      const bool ta = turned[sl.rowCut], tb = turned[sl.colCut];
      if (!ta && !tb) continue;
      const int rr = cuts.cuts()[sl.rowCut].rows, rc = cuts.cuts()[sl.colCut].rows;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> B(flat.data() + sl.offset, rr, rc);
      Eigen::MatrixXd turnedB = B;
      if (ta) turnedB = basis[sl.rowCut].transpose() * turnedB;
      if (tb) turnedB = turnedB * basis[sl.colCut];
      B = turnedB;
    }
    for (std::size_t c = 0; c < turned.size(); ++c) {
      if (!turned[c]) continue;
      const model::CutJoint& cut = cuts.cuts()[c];
      Eigen::Map<Eigen::VectorXd> p(psiFlat + cut.rowAdr, cut.rows);
      p = (basis[c].transpose() * p).eval();
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (const BlockSlot& sl : slots) {
    const model::CutJoint& rc = cuts.cuts()[sl.rowCut];
    const model::CutJoint& cc = cuts.cuts()[sl.colCut];
    for (int i = 0; i < rc.rows; ++i)
      for (int j = 0; j < cc.rows; ++j)
        entries.emplace_back(rc.rowAdr + i, cc.rowAdr + j, flat[sl.offset + i * cc.rows + j]);
  }
  sparse.resize(cuts.rowCount(), cuts.rowCount());
  sparse.setFromTriplets(entries.begin(), entries.end());
  psiGlobal = Eigen::Map<const Eigen::VectorXd>(psiFlat, cuts.rowCount());
}

bool TrilinosCutSolver::Impl::factorSparse(double& pivotRatio)
{
  if (!ldltAnalyzed) ldlt.analyzePattern(sparse);
  ldltAnalyzed = true;
  ldlt.factorize(sparse);
  // a failed factorization stops at its first zero pivot and leaves the rest
  // of D unwritten: read the pivots only after a success
  if (ldlt.info() != Eigen::Success) {
    pivotRatio = 0.0;
    return false;
  }
  // below kIllConditionedPivotRatio (or with a pivot not positive) the
  // rank-revealing solve decides
  const Eigen::VectorXd raw = ldlt.vectorD(), d = raw.cwiseAbs();
  pivotRatio = d.size() > 0 && d.maxCoeff() > 0.0 ? d.minCoeff() / d.maxCoeff() : 1.0;
  return (raw.size() == 0 || raw.minCoeff() > 0.0) && pivotRatio >= dynamics::kIllConditionedPivotRatio;
}

Eigen::VectorXd TrilinosCutSolver::Impl::solveMinimumNorm(const model::CutSet& cuts,
                                                          dynamics::GammaConditioning& cond) const
{
  constexpr int kLargestDense = 4000;
  if (cuts.rowCount() > kLargestDense)
    throw std::runtime_error("Linear Solver: Gamma (" + std::to_string(cuts.rowCount()) +
                             " rows) is singular or badly conditioned and too large for the dense minimum-norm "
                             "solve; check the loop-closing joints for redundant constraints");
  return dynamics::solveMinimumNorm(cuts, Eigen::MatrixXd(sparse), psiGlobal, cond);
}

bool TrilinosCutSolver::Impl::detect(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                     bool onlyMore)
{
  assembleGlobal(cuts, values, false);
  RowSelection found = findRedundantRows(sparse);
  ++detections;
  // looking again (a dropped row's residual): fewer independent rows are a
  // singular position, which solveSingular() handles; as many or more are
  // taken (chi's rows turn with the joint, so the rows that repeat others
  // can change while their number does not)
  if (onlyMore && found.kept() < selection.kept()) return false;
  const bool changed = found != selection;
  selection = std::move(found);
  droppedIndex.assign(cuts.rowCount(), -1);
  for (std::size_t k = 0; k < selection.dropped.size(); ++k) droppedIndex[selection.dropped[k]] = static_cast<int>(k);
  double sum = 0.0;
  for (int i = 0; i < selection.rows(); ++i)
    if (selection.keep[i]) sum += sparse.coeff(i, i);
  decoupledDiagonal = selection.kept() > 0 && sum > 0.0 ? sum / selection.kept() : 1.0;
  chooseTurned(cuts);
  return changed;
}

void TrilinosCutSolver::Impl::decouple()
{
  if (selection.dropped.empty()) return;
  for (int j = 0; j < sparse.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(sparse, j); it; ++it)
      if (!selection.keep[it.row()] || !selection.keep[it.col()])
        it.valueRef() = it.row() == it.col() ? decoupledDiagonal : 0.0;
  for (int r : selection.dropped) psiGlobal[r] = 0.0;
}

bool TrilinosCutSolver::Impl::droppedRowsMoved(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                               const std::vector<double>& x) const
{
  if (selection.dropped.empty()) return false;
  const int nd = static_cast<int>(selection.dropped.size());
  // the cuts with dropped rows, whose rows give the scale
  std::vector<char> watched(cuts.cuts().size(), 0);
  int watchedRows = 0;
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    for (int i = 0; i < cut.rows; ++i)
      if (droppedIndex[cut.rowAdr + i] >= 0) watched[c] = 1;
    if (watched[c]) watchedRows += cut.rows;
  }
  // residuals of the dropped rows, then the sum of |terms| of the watched rows
  std::vector<double> acc(nd + 1, 0.0), sum(nd + 1, 0.0);
  for (const auto& b : values.gamma) {
    if (!watched[b.rowCut]) continue;
    const model::CutJoint& rc = cuts.cuts()[b.rowCut];
    const model::CutJoint& cc = cuts.cuts()[b.colCut];
    for (int i = 0; i < rc.rows; ++i) {
      const int k = droppedIndex[rc.rowAdr + i];
      for (int j = 0; j < cc.rows; ++j) {
        const double term = b.value(i, j) * x[cc.rowAdr + j];
        acc[nd] += std::abs(term);
        if (k >= 0) acc[k] -= term;
      }
    }
  }
  for (const auto& p : values.psi) {
    if (!watched[p.cut]) continue;
    const model::CutJoint& rc = cuts.cuts()[p.cut];
    for (int i = 0; i < rc.rows; ++i) {
      acc[nd] += std::abs(p.value[i]);
      const int k = droppedIndex[rc.rowAdr + i];
      if (k >= 0) acc[k] += p.value[i];
    }
  }
  if (comm->getSize() > 1) Teuchos::reduceAll(*comm, Teuchos::REDUCE_SUM, nd + 1, acc.data(), sum.data());
  else sum = acc;
  double worst = 0.0;
  for (int k = 0; k < nd; ++k) worst = std::max(worst, std::abs(sum[k]));
  const double mean = sum[nd] / std::max(watchedRows, 1);
  return worst > kDroppedResidualTolerance * mean && worst > 0.0;
}

void TrilinosCutSolver::Impl::chooseTurned(const model::CutSet& cuts)
{
  // a cut is turned where its diagonal block's rank (eigenvalues above
  // kRedundancyTolerance of its largest) is the number of its kept rows:
  // its dropped rows depend on its own kept rows only
  turned.assign(cuts.cuts().size(), 0);
  basis.assign(cuts.cuts().size(), Eigen::MatrixXd());
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    int kept = 0;
    for (int i = 0; i < cut.rows; ++i) kept += droppedIndex[cut.rowAdr + i] < 0;
    if (kept == cut.rows || kept == 0) continue;
    const Eigen::MatrixXd g = Eigen::MatrixXd(sparse.block(cut.rowAdr, cut.rowAdr, cut.rows, cut.rows));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g, Eigen::EigenvaluesOnly);
    const double top = eig.eigenvalues()[cut.rows - 1];
    int rank = 0;
    for (int i = 0; i < cut.rows; ++i) rank += eig.eigenvalues()[i] > kRedundancyTolerance * top;
    turned[c] = top > 0.0 && rank == kept;
  }
}

void TrilinosCutSolver::Impl::unturn(const model::CutSet& cuts, Eigen::VectorXd& x) const
{
  for (std::size_t c = 0; c < turned.size(); ++c) {
    if (!turned[c]) continue;
    const model::CutJoint& cut = cuts.cuts()[c];
    x.segment(cut.rowAdr, cut.rows) = basis[c] * x.segment(cut.rowAdr, cut.rows);
  }
}

Eigen::VectorXd TrilinosCutSolver::Impl::solveSingular(dynamics::GammaConditioning& cond)
{
  const int m = static_cast<int>(sparse.rows());
  // the suspects S: rows nearly in the span of the rows before them (rows
  // dropped for good are decoupled already, a pivot of their own, and are
  // no suspects); K: the others, whose Gamma_KK is well conditioned
  const RowSelection local = findRedundantRows(sparse, kSuspectTolerance);
  const std::vector<int>& S = local.dropped;
  const int ns = static_cast<int>(S.size());
  Eigen::SparseMatrix<double> g = sparse;
  for (int j = 0; j < g.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(g, j); it; ++it)
      if (!local.keep[it.row()] || !local.keep[it.col()])
        it.valueRef() = it.row() == it.col() ? decoupledDiagonal : 0.0;
  if (!localAnalyzed) localLdlt.analyzePattern(g);
  localAnalyzed = true;
  localLdlt.factorize(g);
  if (localLdlt.info() != Eigen::Success)
    throw std::runtime_error("Linear Solver: Gamma's independent rows could not be factored at a singular position");
  // Y = Gamma_KK^-1 Gamma_KS, and the suspects' Schur complement
  // Sc = Gamma_SS - Gamma_SK Y (ns x ns, dense: ns is the number of rows
  // the singular position makes dependent, small)
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(m, ns);
  Eigen::MatrixXd GSK = Eigen::MatrixXd::Zero(ns, m);  // Gamma_SK (K columns only)
  Eigen::MatrixXd Sc(ns, ns);
  for (int k = 0; k < ns; ++k) {
    Eigen::VectorXd col = Eigen::VectorXd::Zero(m);
    for (Eigen::SparseMatrix<double>::InnerIterator it(sparse, S[k]); it; ++it)
      if (local.keep[it.row()]) col[it.row()] = it.value();
    GSK.row(k) = col.transpose();
    Y.col(k) = localLdlt.solve(col);
  }
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b) Sc(a, b) = sparse.coeff(S[a], S[b]) - GSK.row(a).dot(Y.col(b));
  Sc = 0.5 * (Sc + Sc.transpose()).eval();
  // Gamma x = Psi by blocks: Sc x_S = Psi_S - Y^T Psi_K, x_K = Gamma_KK^-1 Psi_K - Y x_S;
  // Sc's eigenvalues below the dense solve's cutoff (kSingularPivotRatio
  // times Gamma's largest diagonal) are the singular position's null
  // directions: Psi's part along them is dropped (no loads can meet it)
  double top = 0.0;
  for (int i = 0; i < m; ++i) top = std::max(top, sparse.coeff(i, i));
  const double cutoff = kSingularCutoff * top;
  Eigen::VectorXd psiK = psiGlobal;
  for (int i : S) psiK[i] = 0.0;
  const Eigen::VectorXd z = localLdlt.solve(psiK);
  Eigen::VectorXd rS(ns);
  for (int k = 0; k < ns; ++k) rS[k] = psiGlobal[S[k]] - GSK.row(k).dot(z);
  Eigen::VectorXd xS = Eigen::VectorXd::Zero(ns);
  std::vector<int> nullDirs;
  Eigen::MatrixXd W;
  if (ns > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Sc);
    W = eig.eigenvectors();
    for (int j = 0; j < ns; ++j) {
      if (eig.eigenvalues()[j] > cutoff) xS += W.col(j) * (W.col(j).dot(rS) / eig.eigenvalues()[j]);
      else nullDirs.push_back(j);
    }
  }
  Eigen::VectorXd x = z - Y * xS;
  for (int k = 0; k < ns; ++k) x[S[k]] = xS[k];
  // the null vectors n_j = [-Y w_j; w_j] (Gamma n_j = Sc's small eigenvalue
  // times w_j): the minimum-norm solution has no part along them
  if (!nullDirs.empty()) {
    Eigen::MatrixXd N(m, nullDirs.size());
    for (std::size_t j = 0; j < nullDirs.size(); ++j) {
      const Eigen::VectorXd w = W.col(nullDirs[j]);
      N.col(j) = -Y * w;
      for (int k = 0; k < ns; ++k) N(S[k], j) = w[k];
    }
    const Eigen::LDLT<Eigen::MatrixXd> gram(N.transpose() * N);
    x -= N * gram.solve(N.transpose() * x);
  }
  cond.rows = selection.kept() > 0 ? selection.kept() : m;
  cond.rank = cond.rows - static_cast<int>(nullDirs.size());
  cond.dependentCuts.clear();
  return x;
}

void TrilinosCutSolver::solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                              bool discontinuity, std::vector<double>& lambda)
{
  Impl& d = *impl_;
  if (!d.initialized) {
    d.initialize(cuts, values);
    if (d.sparseDirect() && d.directName == "Sparse LDLT") d.reduction = RankReduction::plan(cuts, values, d.comm);
    if (!d.reduction) d.detect(cuts, values, false);
    if (!d.selection.dropped.empty()) {
      std::ostringstream os;
      os << "Gamma: " << d.selection.dropped.size() << " of " << d.selection.rows()
         << " rows repeat the constraints of others and are dropped (" << d.selection.kept() << " kept): ";
      const auto names = droppedRows();
      for (std::size_t i = 0; i < names.size() && i < 6; ++i) os << (i ? ", " : "") << names[i];
      if (names.size() > 6) os << ", ... (catena info lists them)";
      warn(os.str());
    }
  }
  if (d.reduction) {
    // exact, and not checked: the residual is not measured here (0)
    d.reduction->solve(cuts, values, lambda);
    d.stats.residual = 0.0;
    d.stats.iterations = 0;
    ++d.stats.solves;
    return;
  }
  solveOnce(cuts, values, t, discontinuity, lambda);
  if (!d.lastSingular && d.droppedRowsMoved(cuts, values, lambda)) {
    // a dropped row is no longer a combination of the kept ones: look again
    if (d.detect(cuts, values, true)) {
      std::ostringstream os;
      os.precision(6);
      os << "t = " << t << " s: the rank of Gamma changed; " << d.selection.dropped.size() << " of "
         << d.selection.rows() << " rows are dropped now";
      warn(os.str());
      d.hold.reset();
      solveOnce(cuts, values, t, true, lambda);
    }
  }
}

void TrilinosCutSolver::solveOnce(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                                  bool discontinuity, std::vector<double>& lambda)
{
  Impl& d = *impl_;
  if (d.sparseDirect()) {
    solveSparseDirect(cuts, values, t, lambda);
    return;
  }
  const bool first = d.problem.is_null() && d.direct.is_null();
  d.lastSingular = false;
  d.fill(cuts, values);
  if (first) d.setupSolvers(cuts);
  d.startFromHold(t, discontinuity);
  if (!d.direct.is_null()) {
    if (d.stats.solves == 0) d.direct->symbolicFactorization();
    d.direct->numericFactorization();
    d.direct->solve(d.x.ptr(), d.psi.ptr());
    d.stats.iterations = 0;
  } else {
    solveKrylov(cuts, values, t);
  }
  d.finishSolve(t, lambda);
}

void TrilinosCutSolver::solveSparseDirect(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t,
                                          std::vector<double>& lambda)
{
  Impl& d = *impl_;
  dynamics::GammaConditioning cond;
  Eigen::VectorXd x = d.solveSparse(cuts, values, cond);
  reportConditioning(cuts, t, cond);
  d.stats.residual = (d.sparse * x - d.psiGlobal).norm() / std::max(d.psiGlobal.norm(), 1e-300);
  d.unturn(cuts, x);
  std::copy(x.data(), x.data() + x.size(), lambda.begin());
  d.stats.iterations = 0;
  ++d.stats.solves;
  d.stats.maxResidual = std::max(d.stats.maxResidual, d.stats.residual);
}

void TrilinosCutSolver::sparseSolveIntoSolution(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                                double t)
{
  // a singular position: the sparse regularized solve until the kept rows'
  // Gamma is regular again (a Krylov solver would only stall again)
  Impl& d = *impl_;
  dynamics::GammaConditioning cond;
  Eigen::VectorXd x = d.solveSparse(cuts, values, cond);
  d.singular = d.lastSingular;
  reportConditioning(cuts, t, cond);
  d.unturn(cuts, x);
  auto xv = d.x->getDataNonConst(0);
  for (LO i = 0; i < static_cast<LO>(d.ownedMap->getNodeNumElements()); ++i) xv[i] = x[d.ownedMap->getGlobalElement(i)];
  d.stats.iterations = 0;
}

bool TrilinosCutSolver::preconditionerFails(const model::CutSet& cuts, double t)
{
  // the preconditioner's own factorizations can fail at a singular
  // position (a block LU of BLOCK_RELAXATION finding its block singular):
  // with loops that is handed to the sparse solve too, on every rank alike
  Impl& d = *impl_;
  std::string precFailure;
  try {
    d.prec->compute();
  } catch (const std::exception& e) {
    precFailure = e.what();
  }
  int failedHere = precFailure.empty() ? 0 : 1, failedAny = failedHere;
  if (d.comm->getSize() > 1) Teuchos::reduceAll(*d.comm, Teuchos::REDUCE_MAX, 1, &failedHere, &failedAny);
  if (failedAny && !cuts.hasLoops())
    throw std::runtime_error("Linear Solver: the preconditioner could not be computed at t = " + std::to_string(t) +
                             (precFailure.empty() ? std::string(" (on another rank)") : ": " + precFailure));
  return failedAny != 0;
}

void TrilinosCutSolver::solveKrylov(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t)
{
  Impl& d = *impl_;
  SolveStats& st = d.stats;
  if (!d.singular && !d.prec.is_null() && preconditionerFails(cuts, t)) d.singular = true;
  if (d.singular) {
    sparseSolveIntoSolution(cuts, values, t);
    return;
  }
  d.problem->setProblem(d.x, d.psi);
  d.belos->setProblem(d.problem);
  // Belos throws on a breakdown (NaN in the residual, as CG on a singular Gamma can give)
  Belos::ReturnType ret = Belos::Unconverged;
  std::string breakdown;
  try {
    ret = d.belos->solve();
  } catch (const std::exception& e) {
    breakdown = e.what();
  }
  st.iterations = d.belos->getNumIters();
  auto cg = Teuchos::rcp_dynamic_cast<Belos::PseudoBlockCGSolMgr<SC, mv_type, op_type>>(d.belos);
  st.condition = (!cg.is_null() && valueOr<bool>(d.linear, "Estimate Condition Number", false))
                     ? cg->getConditionEstimate() : -1.0;
  // a singular position can leave CG's recurrence "converged" while the
  // true residual is not: the explicit residual decides
  if (ret == Belos::Converged && cuts.hasLoops()) {
    const auto [rn, bn] = d.residualNorms();
    const double tol = valueOr<double>(d.linear, "Convergence Tolerance", 1e-10);
    if (rn > 1e3 * tol * std::max(bn, 1e-300)) ret = Belos::Unconverged;
  }
  if (ret == Belos::Converged) return;
  // a singular position of a loop (or a badly conditioned Gamma) stalls
  // Krylov solvers: the sparse direct solve takes over (until Gamma is
  // regular again)
  if (cuts.hasLoops()) {
    sparseSolveIntoSolution(cuts, values, t);
    return;
  }
  std::ostringstream os;
  os << "Linear Solver: " << d.solverType << " did not converge at t = " << t << " after " << st.iterations
     << " iterations (relative residual " << d.belos->achievedTol() << ")";
  if (!breakdown.empty()) os << ": it broke down (" << model::trilinosReason(breakdown) << ")";
  os << "; raise 'Maximum Iterations', loosen 'Convergence Tolerance' or use a better 'Preconditioner'";
  throw std::runtime_error(os.str());
}

Eigen::VectorXd TrilinosCutSolver::Impl::solveSparse(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                                     dynamics::GammaConditioning& cond)
{
  assembleGlobal(cuts, values);
  decouple();
  cond.rows = cond.rank = selection.kept();
  const bool regular = factorSparse(cond.pivotRatio);
  Eigen::VectorXd x = regular ? Eigen::VectorXd(ldlt.solve(psiGlobal)) : solveSingular(cond);
  lastSingular = !regular;
  return x;
}

void TrilinosCutSolver::Impl::startFromHold(double t, bool discontinuity)
{
  // warm start: the hold of earlier solutions, on the owned rows
  if (discontinuity) hold.reset();
  hold.predict(t, guess);
  auto xv = x->getDataNonConst(0);
  for (LO i = 0; i < static_cast<LO>(ownedMap->getNodeNumElements()); ++i) {
    const GO row = ownedMap->getGlobalElement(i);
    xv[i] = droppedIndex[row] >= 0 ? 0.0 : guess[row];
  }
}

void TrilinosCutSolver::Impl::finishSolve(double t, std::vector<double>& lambda)
{
  // relative residual |Psi - Gamma x| / |Psi|
  {
    const auto [rn, bn] = residualNorms();
    stats.residual = bn > 0.0 ? rn / bn : rn;
  }
  ++stats.solves;
  stats.totalIterations += stats.iterations;
  stats.maxResidual = std::max(stats.maxResidual, stats.residual);
  // every rank gets the rows its subchains need
  xOverlap->doImport(*x, *importer, Tpetra::INSERT);
  auto xo = xOverlap->getData(0);
  for (LO i = 0; i < static_cast<LO>(overlapMap->getNodeNumElements()); ++i)
    lambda[overlapMap->getGlobalElement(i)] = xo[i];
  if (lastSingular) {
    // loads at a singular position predict nothing (they are not unique, and
    // near it they are large): the next solve starts from zero
    hold.reset();
    std::fill(guess.begin(), guess.end(), 0.0);
    return;
  }
  auto xv = x->getData(0);
  for (LO i = 0; i < static_cast<LO>(ownedMap->getNodeNumElements()); ++i) guess[ownedMap->getGlobalElement(i)] = xv[i];
  hold.record(t, guess);
}

int TrilinosCutSolver::gammaRows() const { return impl_->selection.rows(); }

std::vector<std::string> TrilinosCutSolver::droppedRows() const
{
  std::vector<std::string> out;
  for (const auto& [name, row] : droppedRowComponents()) {
    int rows = 0;
    for (const model::CutJoint& c : impl_->cutsSeen) if (c.name == name) rows = c.rows;
    out.push_back("'" + name + "' row " + std::to_string(row) + " of " + std::to_string(rows));
  }
  return out;
}

std::vector<std::pair<std::string, int>> TrilinosCutSolver::droppedRowComponents() const
{
  std::vector<std::pair<std::string, int>> out;
  for (int row : impl_->selection.dropped)
    for (const model::CutJoint& c : impl_->cutsSeen)
      if (row >= c.rowAdr && row < c.rowAdr + c.rows) out.emplace_back(c.name, row - c.rowAdr + 1);
  return out;
}

long long TrilinosCutSolver::detections() const { return impl_->detections; }

}  // namespace catena::cutjoint
