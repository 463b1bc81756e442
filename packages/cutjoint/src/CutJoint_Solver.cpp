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
  if (!pc.isParameter("Type")) pc.set<std::string>("Type", preconditionerType(pc));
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
  gamma = Teuchos::rcp(new crs_type(ownedGraph));
  gamma->fillComplete(ownedMap, ownedMap);  // once: its values are replaced in place (fill())
  layoutEntries(cuts, values);
  gammaOp = Teuchos::rcp(new GammaOperator(gamma));
  psiOverlap = Teuchos::rcp(new mv_type(overlapMap, 1));
  psi = Teuchos::rcp(new mv_type(ownedMap, 1));
  x = Teuchos::rcp(new mv_type(ownedMap, 1));
  residual = Teuchos::rcp(new mv_type(ownedMap, 1));
  xOverlap = Teuchos::rcp(new mv_type(overlapMap, 1));
  guess.assign(cuts.rowCount(), 0.0);

  initialized = true;
}

std::vector<std::pair<LO, int>> TrilinosCutSolver::Impl::cutBlocks(const model::CutSet& cuts) const
{
  // the owned rows are the owned cuts' rows, cut by cut (initialize())
  std::vector<std::pair<LO, int>> blocks;
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c)
    if (owner[c] == comm->getRank() && cuts.cuts()[c].rows > 0)
      blocks.emplace_back(ownedMap->getLocalElement(cuts.cuts()[c].rowAdr), cuts.cuts()[c].rows);
  return blocks;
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
    if (precType == "CUT BLOCKS") {
      ownPrec = Teuchos::rcp(new CutBlocks(gamma, cutBlocks(cuts)));
    } else if (precType == "RANK LDLT") {
      ownPrec = Teuchos::rcp(new RankLdlt(gamma));
    } else if (precType != "NONE") {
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
        const auto blocks = cutBlocks(cuts);
        Teuchos::ArrayRCP<LO> part(ownedMap->getNodeNumElements());
        for (std::size_t b = 0; b < blocks.size(); ++b)
          for (int i = 0; i < blocks[b].second; ++i) part[blocks[b].first + i] = static_cast<LO>(b);
        p.set("partitioner: type", std::string("user"));
        // a rank without cut rows still names one (empty) part, as every rank must
        p.set("partitioner: local parts", static_cast<LO>(std::max<std::size_t>(1, blocks.size())));
        p.set("partitioner: map", part);
      }
      try {
        prec->setParameters(p);
        prec->initialize();
      } catch (const std::exception& e) {
        throw std::invalid_argument("Preconditioner: Ifpack2's " + precType + ": " + model::trilinosReason(e.what()));
      }
    }
    problem = Teuchos::rcp(new problem_type(gammaOp, x, psi));
    const Teuchos::RCP<const op_type> precOp =
        !ownPrec.is_null() ? Teuchos::rcp_implicit_cast<const op_type>(ownPrec) : Teuchos::rcp_implicit_cast<const op_type>(prec);
    if (!precOp.is_null()) {
      // CG and MINRES keep a symmetric operator with a left preconditioner;
      // BiCGStab takes only a right one, which GMRES and TFQMR also accept
      const bool symmetric = (solverType.find("CG") != std::string::npos && solverType.find("BiCG") == std::string::npos) ||
                             solverType.find("MINRES") != std::string::npos;
      if (symmetric) problem->setLeftPrec(precOp);
      else problem->setRightPrec(precOp);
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
    makeKeptCg(*params);
  }
}

bool TrilinosCutSolver::Impl::makeKeptCg(const Teuchos::ParameterList& params)
{
  if (solverType != "Pseudo Block CG" && solverType != "Block CG" && solverType != "CG") return false;
  // the keys the kept iteration honours (anything else: the solver manager)
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string& key = params.name(it);
    if (key == "Convergence Tolerance" || key == "Maximum Iterations" || key == "Assert Positive Definiteness") continue;
    if ((key == "Implicit Residual Scaling" || key == "Explicit Residual Scaling") &&
        params.get<std::string>(key) == "Norm of RHS")
      continue;
    if (key == "Block Size" && params.get<int>(key) == 1) continue;
    if (key == "Estimate Condition Number" && !params.get<bool>(key)) continue;
    return false;
  }
  using test_type = Belos::StatusTest<SC, mv_type, op_type>;
  cgConverged = Teuchos::rcp(new Belos::StatusTestGenResNorm<SC, mv_type, op_type>(
      valueOr<double>(params, "Convergence Tolerance", 1e-10)));
  cgConverged->defineResForm(Belos::StatusTestGenResNorm<SC, mv_type, op_type>::Implicit, Belos::TwoNorm);
  cgConverged->defineScaleForm(Belos::NormOfRHS, Belos::TwoNorm);
  const Teuchos::RCP<test_type> maxIters =
      Teuchos::rcp(new Belos::StatusTestMaxIters<SC, mv_type, op_type>(valueOr<int>(params, "Maximum Iterations", 1000)));
  cgStop = Teuchos::rcp(new Belos::StatusTestCombo<SC, mv_type, op_type>(
      Belos::StatusTestCombo<SC, mv_type, op_type>::OR, maxIters, Teuchos::rcp_implicit_cast<test_type>(cgConverged)));
  Teuchos::ParameterList iterParams;
  iterParams.set("Assert Positive Definiteness", valueOr<bool>(params, "Assert Positive Definiteness", true));
  const auto printer = Teuchos::rcp(new Belos::OutputManager<SC>(Belos::Errors));
  cg = Teuchos::rcp(new Belos::CGIter<SC, mv_type, op_type>(problem, printer, cgStop, cgConverged, iterParams));
  return true;
}

bool TrilinosCutSolver::Impl::solveKeptCg(std::string& breakdown)
{
  // what Belos::BlockCGSolMgr::solve() does for one right-hand side, less
  // making the iteration and its tests, and less LinearProblem::setProblem()
  // (x and Psi are the same vectors at every solve; it would precondition
  // the start's residual, which the iteration's start does again)
  if (!cgProblemSet) {
    problem->setProblem(x, psi);
    problem->setLSIndex(std::vector<int>{0});  // the current system is x itself, for good
    cgProblemSet = true;
  }
  gammaOp->apply(*x, *residual);
  residual->update(1.0, *psi, -1.0);
  cgStop->reset();
  cg->resetNumIters();
  Belos::CGIterationState<SC, mv_type> start;
  start.R = residual;
  try {
    cg->initializeCG(start);
    cg->iterate();
  } catch (const std::exception& e) {
    breakdown = e.what();
  }
  stats.iterations = cg->getNumIters();
  return breakdown.empty() && cgConverged->getStatus() == Belos::Passed;
}

void TrilinosCutSolver::Impl::layoutEntries(const model::CutSet& cuts, const dynamics::CutSystemValues& values)
{
  // an entry of Gamma is named by its place in the global block pattern
  // (`slots`), which every rank knows
  std::vector<int> cutOfRow(cuts.rowCount());
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c)
    for (int r = 0; r < cuts.cuts()[c].rows; ++r) cutOfRow[cuts.cuts()[c].rowAdr + r] = static_cast<int>(c);
  auto entryId = [&](GO row, GO col) -> GO {
    const int rc = cutOfRow[row], cc = cutOfRow[col];
    const model::CutJoint& colCut = cuts.cuts()[cc];
    return slots[slotOf.at({rc, cc})].offset + (row - cuts.cuts()[rc].rowAdr) * colCut.rows + (col - colCut.rowAdr);
  };
  // the entries this rank's blocks add to
  std::vector<GO> summedIds;
  std::map<GO, int> summedIndex;
  blockEntries.assign(values.gamma.size(), {});
  for (std::size_t k = 0; k < values.gamma.size(); ++k) {
    const model::CutJoint& rc = cuts.cuts()[values.gamma[k].rowCut];
    const model::CutJoint& cc = cuts.cuts()[values.gamma[k].colCut];
    for (int i = 0; i < rc.rows; ++i)
      for (int j = 0; j < cc.rows; ++j) {
        const GO id = entryId(rc.rowAdr + i, cc.rowAdr + j);
        const auto [it, added] = summedIndex.emplace(id, static_cast<int>(summedIds.size()));
        if (added) summedIds.push_back(id);
        blockEntries[k].push_back(it->second);
      }
  }
  summedValues.assign(summedIds.size(), 0.0);
  // Gamma's own entries (its owned rows), in the order of its value array
  const auto local = gamma->getLocalMatrixHost();
  const Teuchos::RCP<const map_type> colMap = gamma->getColMap();
  const LO nlocal = static_cast<LO>(ownedMap->getNodeNumElements());
  std::vector<GO> ownedIds;
  entryRow.clear();
  entryCol.clear();
  for (LO lr = 0; lr < nlocal; ++lr)
    for (auto p = local.graph.row_map(lr); p < local.graph.row_map(lr + 1); ++p) {
      entryRow.push_back(ownedMap->getGlobalElement(lr));
      entryCol.push_back(colMap->getGlobalElement(local.graph.entries(p)));
      ownedIds.push_back(entryId(entryRow.back(), entryCol.back()));
    }
  if (comm->getSize() == 1) {
    // one rank adds every entry itself: straight into Gamma
    sourceOfEntry.resize(ownedIds.size());
    for (std::size_t p = 0; p < ownedIds.size(); ++p) {
      const auto it = summedIndex.find(ownedIds[p]);
      sourceOfEntry[p] = it == summedIndex.end() ? -1 : it->second;
    }
    return;
  }
  const GO invalid = Teuchos::OrdinalTraits<Tpetra::global_size_t>::invalid();
  const auto summedMap = Teuchos::rcp(new map_type(invalid, Teuchos::ArrayView<const GO>(summedIds), 0, comm));
  const auto ownedEntryMap = Teuchos::rcp(new map_type(invalid, Teuchos::ArrayView<const GO>(ownedIds), 0, comm));
  entryExporter = Teuchos::rcp(new Tpetra::Export<>(summedMap, ownedEntryMap));
  summed = Teuchos::rcp(new mv_type(summedMap, 1));
  ownedEntries = Teuchos::rcp(new mv_type(ownedEntryMap, 1));
}

void TrilinosCutSolver::Impl::fill(const model::CutSet& cuts, const dynamics::CutSystemValues& values)
{
  // the blocks summed on this rank, then (several ranks) summed over the
  // owners of their rows, and written over Gamma's values: the graph, the
  // maps and the fill-complete state stay as they are
  // the subchains give the same blocks in the same order at every evaluation
  if (values.gamma.size() != blockEntries.size())
    throw std::logic_error("TrilinosCutSolver: Gamma's blocks changed between solves");
  std::fill(summedValues.begin(), summedValues.end(), 0.0);
  for (std::size_t k = 0; k < values.gamma.size(); ++k) {
    const auto& b = values.gamma[k];
    const int rows = cuts.cuts()[b.rowCut].rows, cols = cuts.cuts()[b.colCut].rows;
    const int* place = blockEntries[k].data();
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) summedValues[*place++] += b.value(i, j);
  }
  const auto gv = gamma->getLocalMatrixHost().values;
  const std::size_t entries = entryRow.size();
  // dropped rows and columns decoupled: zero, and decoupledDiagonal on their diagonal
  auto entryValue = [&](std::size_t p, double v) {
    if (droppedIndex[entryRow[p]] < 0 && droppedIndex[entryCol[p]] < 0) return v;
    return entryRow[p] == entryCol[p] ? decoupledDiagonal : 0.0;
  };
  if (comm->getSize() == 1) {
    if (selection.dropped.empty()) {
      for (std::size_t p = 0; p < entries; ++p) gv(p) = sourceOfEntry[p] < 0 ? 0.0 : summedValues[sourceOfEntry[p]];
    } else {
      for (std::size_t p = 0; p < entries; ++p)
        gv(p) = entryValue(p, sourceOfEntry[p] < 0 ? 0.0 : summedValues[sourceOfEntry[p]]);
    }
  } else {
    {
      auto sv = summed->getDataNonConst(0);
      std::copy(summedValues.begin(), summedValues.end(), sv.begin());
    }
    ownedEntries->putScalar(0.0);
    ownedEntries->doExport(*summed, *entryExporter, Tpetra::ADD);
    const auto ov = ownedEntries->getData(0);
    for (std::size_t p = 0; p < entries; ++p) gv(p) = entryValue(p, ov[p]);
  }

  if (comm->getSize() == 1) {
    psi->putScalar(0.0);
    auto pv = psi->getDataNonConst(0);
    for (const auto& p : values.psi) {
      const model::CutJoint& rc = cuts.cuts()[p.cut];
      for (int i = 0; i < rc.rows; ++i)
        if (droppedIndex[rc.rowAdr + i] < 0) pv[ownedMap->getLocalElement(rc.rowAdr + i)] += p.value[i];
    }
    return;
  }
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
    if (!d.ownPrec.is_null()) d.ownPrec->compute();
    else d.prec->compute();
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
  if (!d.singular && (!d.prec.is_null() || !d.ownPrec.is_null()) && preconditionerFails(cuts, t)) d.singular = true;
  if (d.singular) {
    sparseSolveIntoSolution(cuts, values, t);
    return;
  }
  // Belos throws on a breakdown (NaN in the residual, as CG on a singular Gamma can give)
  Belos::ReturnType ret = Belos::Unconverged;
  std::string breakdown;
  if (!d.cg.is_null()) {
    ret = d.solveKeptCg(breakdown) ? Belos::Converged : Belos::Unconverged;
    st.condition = -1.0;
  } else {
    d.problem->setProblem(d.x, d.psi);
    d.belos->setProblem(d.problem);
    try {
      ret = d.belos->solve();
    } catch (const std::exception& e) {
      breakdown = e.what();
    }
    st.iterations = d.belos->getNumIters();
    auto cg = Teuchos::rcp_dynamic_cast<Belos::PseudoBlockCGSolMgr<SC, mv_type, op_type>>(d.belos);
    st.condition = (!cg.is_null() && valueOr<bool>(d.linear, "Estimate Condition Number", false))
                       ? cg->getConditionEstimate() : -1.0;
  }
  // a singular position can leave CG's recurrence "converged" while the
  // true residual is not: the explicit residual decides
  if (ret == Belos::Converged && cuts.hasLoops()) {
    d.measuredResidual = d.residualNorms();
    const auto [rn, bn] = *d.measuredResidual;
    const double tol = valueOr<double>(d.linear, "Convergence Tolerance", 1e-10);
    if (rn > 1e3 * tol * std::max(bn, 1e-300)) ret = Belos::Unconverged;
  }
  if (ret == Belos::Converged) return;
  d.measuredResidual.reset();
  // a singular position of a loop (or a badly conditioned Gamma) stalls
  // Krylov solvers: the sparse direct solve takes over (until Gamma is
  // regular again)
  if (cuts.hasLoops()) {
    sparseSolveIntoSolution(cuts, values, t);
    return;
  }
  std::ostringstream os;
  const auto [rn, bn] = d.residualNorms();
  os << "Linear Solver: " << d.solverType << " did not converge at t = " << t << " after " << st.iterations
     << " iterations (relative residual " << (bn > 0.0 ? rn / bn : rn) << ")";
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
    const auto [rn, bn] = measuredResidual ? *measuredResidual : residualNorms();
    measuredResidual.reset();
    stats.residual = bn > 0.0 ? rn / bn : rn;
  }
  ++stats.solves;
  stats.totalIterations += stats.iterations;
  stats.maxResidual = std::max(stats.maxResidual, stats.residual);
  // every rank gets the rows its subchains need
  const bool oneRank = comm->getSize() == 1;
  if (!oneRank) xOverlap->doImport(*x, *importer, Tpetra::INSERT);
  const mv_type& from = oneRank ? *x : *xOverlap;
  const map_type& rows = oneRank ? *ownedMap : *overlapMap;
  auto xo = from.getData(0);
  for (LO i = 0; i < static_cast<LO>(rows.getNodeNumElements()); ++i) lambda[rows.getGlobalElement(i)] = xo[i];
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
