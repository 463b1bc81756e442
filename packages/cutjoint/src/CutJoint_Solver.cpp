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
  ownedGlobal.resize(ownedMap->getNodeNumElements());
  for (LO i = 0; i < static_cast<LO>(ownedGlobal.size()); ++i) ownedGlobal[i] = ownedMap->getGlobalElement(i);
  overlapGlobal.resize(overlapMap->getNodeNumElements());
  for (LO i = 0; i < static_cast<LO>(overlapGlobal.size()); ++i) overlapGlobal[i] = overlapMap->getGlobalElement(i);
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
    diagonalSlot.assign(cuts.cuts().size(), -1);
    for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
      const auto it = slotOf.find({static_cast<int>(c), static_cast<int>(c)});
      if (it != slotOf.end()) diagonalSlot[c] = it->second;
    }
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
    std::vector<int> entryOfSummed(summedIds.size(), -1);
    for (std::size_t p = 0; p < ownedIds.size(); ++p) {
      const auto it = summedIndex.find(ownedIds[p]);
      sourceOfEntry[p] = it == summedIndex.end() ? -1 : it->second;
      if (it != summedIndex.end()) entryOfSummed[it->second] = static_cast<int>(p);
    }
    // each block entry's own place in Gamma's value array, where every one has one
    blockValuePlaces.clear();
    droppedEntries.clear();
    droppedEntriesOf.clear();
    bool everyOne = true;
    for (const std::vector<int>& places : blockEntries)
      for (int q : places) {
        blockValuePlaces.push_back(entryOfSummed[q]);
        everyOne = everyOne && entryOfSummed[q] >= 0;
      }
    if (!everyOne) blockValuePlaces.clear();
    localOfRow.resize(cuts.rowCount());
    for (GO r = 0; r < static_cast<GO>(localOfRow.size()); ++r) localOfRow[r] = ownedMap->getLocalElement(r);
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
  const bool oneRank = comm->getSize() == 1;
  if (oneRank && !blockValuePlaces.empty()) {
    // each block entry added straight into its place in Gamma's values
    const auto gv = gamma->getLocalMatrixHost().values;
    for (std::size_t p = 0; p < gv.extent(0); ++p) gv(p) = 0.0;
    const int* place = blockValuePlaces.data();
    for (const auto& b : values.gamma) {
      const int n = cuts.cuts()[b.rowCut].rows * cuts.cuts()[b.colCut].rows;
      const double* v = values.value(b);  // row-major, as the places
      for (int e = 0; e < n; ++e) gv(*place++) += v[e];
    }
    if (!selection.dropped.empty()) {
      // dropped rows and columns decoupled: zero, and decoupledDiagonal on
      // their diagonal; their entries listed again only when the rows change
      if (droppedEntriesOf != selection.dropped) {
        droppedEntries.clear();
        for (std::size_t p = 0; p < entryRow.size(); ++p)
          if (droppedIndex[entryRow[p]] >= 0 || droppedIndex[entryCol[p]] >= 0) droppedEntries.push_back(p);
        droppedEntriesOf = selection.dropped;
      }
      for (std::size_t p : droppedEntries) gv(p) = entryRow[p] == entryCol[p] ? decoupledDiagonal : 0.0;
    }
  } else {
    fillSummed(cuts, values);
  }
  if (oneRank) {
    psi->putScalar(0.0);
    auto pv = psi->getDataNonConst(0);
    for (const auto& p : values.psi) {
      const model::CutJoint& rc = cuts.cuts()[p.cut];
      for (int i = 0; i < rc.rows; ++i)
        if (droppedIndex[rc.rowAdr + i] < 0) pv[localOfRow[rc.rowAdr + i]] += p.value[i];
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

void TrilinosCutSolver::Impl::fillSummed(const model::CutSet& cuts, const dynamics::CutSystemValues& values)
{
  std::fill(summedValues.begin(), summedValues.end(), 0.0);
  for (std::size_t k = 0; k < values.gamma.size(); ++k) {
    const auto& b = values.gamma[k];
    const int n = cuts.cuts()[b.rowCut].rows * cuts.cuts()[b.colCut].rows;
    const int* place = blockEntries[k].data();
    const double* v = values.value(b);
    for (int e = 0; e < n; ++e) summedValues[*place++] += v[e];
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
  Eigen::VectorXd& x = d.sparseX;
  d.solveSparse(cuts, values, cond, x);
  reportConditioning(cuts, t, cond);
  // |Gamma x - Psi| / |Psi|, Gamma's columns into a kept vector (no temporaries)
  std::vector<double>& r = d.sparseResidual;
  r.assign(d.psiGlobal.data(), d.psiGlobal.data() + d.psiGlobal.size());
  if (d.straightSolve) {
    // (`sparse` was not filled: the blocks' entries themselves)
    const double* entry = values.entries.data();
    for (std::size_t e = 0; e < d.straightRow.size(); ++e) r[d.straightRow[e]] -= entry[e] * x[d.straightCol[e]];
  } else {
    for (int j = 0; j < d.sparse.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(d.sparse, j); it; ++it) r[it.row()] -= it.value() * x[j];
  }
  double rn = 0.0, bn = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    rn += r[i] * r[i];
    bn += d.psiGlobal[i] * d.psiGlobal[i];
  }
  d.stats.residual = std::sqrt(rn) / std::max(std::sqrt(bn), 1e-300);
  d.unturn(cuts, x);
  std::copy(x.data(), x.data() + x.size(), lambda.begin());
  d.stats.iterations = 0;
  ++d.stats.solves;
  d.stats.maxResidual = std::max(d.stats.maxResidual, d.stats.residual);
}

void TrilinosCutSolver::Impl::startFromHold(double t, bool discontinuity)
{
  // warm start: the hold of earlier solutions, on the owned rows
  if (discontinuity) hold.reset();
  hold.predict(t, guess);
  auto xv = x->getDataNonConst(0);
  for (std::size_t i = 0; i < ownedGlobal.size(); ++i) {
    const GO row = ownedGlobal[i];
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
  const std::vector<GO>& rows = oneRank ? ownedGlobal : overlapGlobal;
  auto xo = from.getData(0);
  for (std::size_t i = 0; i < rows.size(); ++i) lambda[rows[i]] = xo[i];
  if (lastSingular) {
    // loads at a singular position predict nothing (they are not unique, and
    // near it they are large): the next solve starts from zero
    hold.reset();
    std::fill(guess.begin(), guess.end(), 0.0);
    return;
  }
  auto xv = x->getData(0);
  for (std::size_t i = 0; i < ownedGlobal.size(); ++i) guess[ownedGlobal[i]] = xv[i];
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
