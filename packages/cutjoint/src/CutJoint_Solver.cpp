#include "CutJoint_Solver.hpp"

#include <sstream>
#include <stdexcept>

#include "CutJoint_SolverImpl.hpp"

namespace catena::cutjoint {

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
