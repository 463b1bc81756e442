/// \file CutJoint_SolverSparse.cpp
/// TrilinosCutSolver's sparse path on Gamma's kept rows: Gamma assembled
/// whole, the redundant rows detected and decoupled, the turned rows of
/// planar loops, the sparse LDL^T (or, within a band of BandLdlt::kBandLimit,
/// the banded one), the minimum-norm and singular-position
/// solves (CutJoint_Redundancy.hpp has the tolerances).
#include "CutJoint_SolverImpl.hpp"

#include <cstring>

namespace catena::cutjoint {

void TrilinosCutSolver::Impl::assembleGlobal(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                             bool turn)
{
  // the subchains give the same blocks in the same order at every
  // evaluation: each block's place in `flat` is looked up once
  bool sameBlocks = blockOffset.size() == values.gamma.size();
  for (std::size_t k = 0; sameBlocks && k < values.gamma.size(); ++k)
    sameBlocks = blockKey[k].first == values.gamma[k].rowCut && blockKey[k].second == values.gamma[k].colCut;
  if (!sameBlocks) {
    blockOffset.clear();
    blockKey.clear();
    for (const auto& b : values.gamma) {
      blockOffset.push_back(slots[slotOf.at({b.rowCut, b.colCut})].offset);
      blockKey.emplace_back(b.rowCut, b.colCut);
    }
  }
  std::fill(flat.begin(), flat.end(), 0.0);
  for (std::size_t k = 0; k < values.gamma.size(); ++k) {
    const auto& b = values.gamma[k];
    const int n = cuts.cuts()[b.rowCut].rows * cuts.cuts()[b.colCut].rows;
    double* to = flat.data() + blockOffset[k];
    const double* from = values.value(b);  // row-major, as the slot
    for (int e = 0; e < n; ++e) to[e] += from[e];
  }
  double* psiFlat = flat.data() + flat.size() - cuts.rowCount();
  for (const auto& p : values.psi)
    for (int i = 0; i < cuts.cuts()[p.cut].rows; ++i) psiFlat[cuts.cuts()[p.cut].rowAdr + i] += p.value[i];
  if (comm->getSize() > 1) {
    const std::vector<double> mine = flat;
    Teuchos::reduceAll(*comm, Teuchos::REDUCE_SUM, static_cast<int>(flat.size()), mine.data(), flat.data());
  }
  if (turn && turned.size() == cuts.cuts().size()) {
    // Q_c: on the kept rows' places an orthonormal basis of the range of
    // Gamma_cc (whose rank is their number: chooseTurned()), zero on the
    // dropped rows' places (decouple() zeroes their loads); then
    // Gamma_ab -> Q_a^T Gamma_ab Q_b and Psi_c -> Q_c^T Psi_c. The loads
    // depend on the range only, not on the basis chosen in it. A cut has
    // at most 6 rows: every matrix here is on the stack.
    using RowBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, 6, 6>;
    for (std::size_t c = 0; c < turned.size(); ++c) {
      if (!turned[c]) continue;
      const model::CutJoint& cut = cuts.cuts()[c];
      const CutBlock g = Eigen::Map<const RowBlock>(flat.data() + slots[diagonalSlot[c]].offset, cut.rows, cut.rows);
      const int* places = keptPlaces.data() + keptPlaceAdr[c];
      const int kept = keptPlaceAdr[c + 1] - keptPlaceAdr[c];
      CutBlock& Q = basis[c];
      Q.setZero(cut.rows, cut.rows);
      rangeBasis(g, kept, places, Q);
    }
    // only the kept rows' places are turned: decouple() zeroes a dropped
    // row's and column's entries (and Psi's) after this
    for (const BlockSlot& sl : slots) {
      const bool ta = turned[sl.rowCut], tb = turned[sl.colCut];
      if (!ta && !tb) continue;
      const model::CutJoint &a = cuts.cuts()[sl.rowCut], &b = cuts.cuts()[sl.colCut];
      Eigen::Map<RowBlock> B(flat.data() + sl.offset, a.rows, b.rows);
      const int* ka = keptPlaces.data() + keptPlaceAdr[sl.rowCut];
      const int* kb = keptPlaces.data() + keptPlaceAdr[sl.colCut];
      const int na = ta ? keptPlaceAdr[sl.rowCut + 1] - keptPlaceAdr[sl.rowCut] : a.rows;
      const int nb = tb ? keptPlaceAdr[sl.colCut + 1] - keptPlaceAdr[sl.colCut] : b.rows;
      // Q_a^T B on the kept places of a, then times Q_b on the kept places
      // of b (plain loops: at most 6 x 6, and mostly 2 of 5 places kept)
      double left[6][6], both[6][6];
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < b.rows; ++j) {
          if (!ta) {
            left[i][j] = B(i, j);
            continue;
          }
          double sum = 0.0;
          for (int r = 0; r < a.rows; ++r) sum += basis[sl.rowCut](r, ka[i]) * B(r, j);
          left[i][j] = sum;
        }
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j) {
          if (!tb) {
            both[i][j] = left[i][j];
            continue;
          }
          double sum = 0.0;
          for (int r = 0; r < b.rows; ++r) sum += left[i][r] * basis[sl.colCut](r, kb[j]);
          both[i][j] = sum;
        }
      B.setZero();
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j) B(ta ? ka[i] : i, tb ? kb[j] : j) = both[i][j];
    }
    for (std::size_t c = 0; c < turned.size(); ++c) {
      if (!turned[c]) continue;
      const model::CutJoint& cut = cuts.cuts()[c];
      Eigen::Map<Eigen::VectorXd> p(psiFlat + cut.rowAdr, cut.rows);
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> turnedP = basis[c].transpose() * p;
      p = turnedP;
    }
  }
  if (flatOfValue.empty()) {
    // the pattern once (each entry of Gamma is in one block slot); its
    // values are written in place from then on
    std::vector<Eigen::Triplet<double>> entries;
    for (const BlockSlot& sl : slots) {
      const model::CutJoint& rc = cuts.cuts()[sl.rowCut];
      const model::CutJoint& cc = cuts.cuts()[sl.colCut];
      for (int i = 0; i < rc.rows; ++i)
        for (int j = 0; j < cc.rows; ++j) {
          const int k = sl.offset + i * cc.rows + j;
          entries.emplace_back(rc.rowAdr + i, cc.rowAdr + j, static_cast<double>(k) + 1.0);  // its place, + 1
        }
    }
    sparse.resize(cuts.rowCount(), cuts.rowCount());
    sparse.setFromTriplets(entries.begin(), entries.end());
    flatOfValue.resize(sparse.nonZeros());
    for (Eigen::Index p = 0; p < sparse.nonZeros(); ++p) flatOfValue[p] = static_cast<int>(sparse.valuePtr()[p]) - 1;
  }
  double* value = sparse.valuePtr();
  for (std::size_t p = 0; p < flatOfValue.size(); ++p) value[p] = flat[flatOfValue[p]];
  psiGlobal = Eigen::Map<const Eigen::VectorXd>(psiFlat, cuts.rowCount());
}

bool TrilinosCutSolver::Impl::factorBand(bool stored, double& pivotRatio)
{
  // as the sparse LDL^T's test below: every pivot positive and their
  // ratio at least kSparseRegularPivotRatio; a zero pivot ends it
  double smallest = 0.0, largest = 0.0;
  bool positive = true, first = true;
  auto accept = [&](double pivot, double) {
    if (pivot == 0.0 || !std::isfinite(pivot)) return false;
    const double d = std::abs(pivot);
    smallest = first ? d : std::min(smallest, d);
    largest = first ? d : std::max(largest, d);
    first = false;
    positive = positive && pivot > 0.0;
    return true;
  };
  const double* v = sparse.valuePtr();
  const bool done = stored ? bandDirect.factorStored(accept) : bandDirect.factor([v](long long p) { return v[p]; }, accept);
  if (!done) {
    pivotRatio = 0.0;
    return false;
  }
  pivotRatio = largest > 0.0 ? smallest / largest : 1.0;
  return positive && pivotRatio >= kSparseRegularPivotRatio;
}

bool TrilinosCutSolver::Impl::straightLayout(const model::CutSet& cuts, const dynamics::CutSystemValues& values)
{
  if (comm->getSize() != 1 || !ldltAnalyzed || !bandedDirect || !selection.dropped.empty() ||
      std::find(turned.begin(), turned.end(), 1) != turned.end())
    return false;
  // the blocks (cuts and offsets) the slots were found for
  using Block = dynamics::CutSystemValues::Block;
  static_assert(sizeof(Block) == 3 * sizeof(int), "a block is three ints, compared as bytes");
  const std::size_t nb = values.gamma.size();
  if (straightSlot.size() == values.entryCount && straightBlocks.size() == nb &&
      std::memcmp(straightBlocks.data(), values.gamma.data(), nb * sizeof(Block)) == 0)
    return true;
  // else the blocks assembleGlobal() laid out (their places in `flat`), in the same order
  if (blockKey.size() != nb) return false;
  for (std::size_t k = 0; k < nb; ++k)
    if (blockKey[k].first != values.gamma[k].rowCut || blockKey[k].second != values.gamma[k].colCut) return false;
  // an entry's place in `flat`, then in sparse's values, then in the band
  std::vector<int> valueOfFlat(flat.size(), -1);
  for (std::size_t p = 0; p < flatOfValue.size(); ++p) valueOfFlat[flatOfValue[p]] = static_cast<int>(p);
  const std::vector<int> slotOfValue = bandDirect.slotsOfPlaces(static_cast<long long>(flatOfValue.size()));
  straightSlot.assign(values.entryCount, -1);
  straightBlocks = values.gamma;
  straightRow.assign(values.entryCount, 0);
  straightCol.assign(values.entryCount, 0);
  std::vector<char> covered(values.entryCount, 0);
  for (std::size_t k = 0; k < values.gamma.size(); ++k) {
    const auto& b = values.gamma[k];
    const model::CutJoint &rc = cuts.cuts()[b.rowCut], &cc = cuts.cuts()[b.colCut];
    for (int i = 0; i < rc.rows; ++i)
      for (int j = 0; j < cc.rows; ++j) {
        const std::size_t e = static_cast<std::size_t>(b.offset) + i * cc.rows + j;
        const int value = valueOfFlat[blockOffset[k] + i * cc.rows + j];
        if (value < 0 || e >= straightSlot.size() || covered[e]) {  // not laid out as assembleGlobal() did
          straightSlot.clear();
          straightBlocks.clear();
          return false;
        }
        covered[e] = 1;
        straightSlot[e] = slotOfValue[value];
        straightRow[e] = rc.rowAdr + i;
        straightCol[e] = cc.rowAdr + j;
      }
  }
  // every entry a block's (none left over for the residual to read)
  if (std::find(covered.begin(), covered.end(), 0) != covered.end()) {
    straightSlot.clear();
    straightBlocks.clear();
    return false;
  }
  return true;
}

bool TrilinosCutSolver::Impl::factorSparse(double& pivotRatio)
{
  if (!ldltAnalyzed) {
    // a narrow band (a chain, a tree after RCM, a ladder of loops, its
    // dropped rows decoupled): the banded L D L^T in Gamma's own order,
    // without the sparse one's indexing (a chain's descriptor: a third of
    // the cost); the same pivot test decides a singular position
    std::vector<BandLdlt::Entry> lower;
    for (int j = 0; j < sparse.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(sparse, j); it; ++it)
        if (it.row() >= it.col())
          lower.push_back({static_cast<int>(it.row()), static_cast<int>(it.col()), &it.valueRef() - sparse.valuePtr()});
    bandedDirect = BandLdlt::bandOf(lower) <= BandLdlt::kBandLimit;
    if (bandedDirect) bandDirect.analyze(static_cast<int>(sparse.rows()), lower);
  }
  if (bandedDirect) {
    ldltAnalyzed = true;
    return factorBand(/*stored=*/false, pivotRatio);
  }
  if (!ldltAnalyzed) {
    // the fill-reducing (AMD) order of Gamma's fixed pattern, once; then
    // P Gamma P^T's upper triangle is written in place from Gamma's lower
    // one at every solve and factored as it stands (Eigen would permute a
    // copy of the matrix at every factorization)
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> amd;
    amd.analyzePattern(sparse);
    perm = amd.permutationP();
    permInv = amd.permutationPinv();
    std::vector<Eigen::Triplet<double>> entries;
    for (int j = 0; j < sparse.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(sparse, j); it; ++it)
        if (it.row() >= it.col()) {
          const int pi = perm.indices()[it.row()], pj = perm.indices()[it.col()];
          const auto from = &it.valueRef() - sparse.valuePtr();
          entries.emplace_back(std::min(pi, pj), std::max(pi, pj), static_cast<double>(from) + 1.0);
        }
    permuted.resize(sparse.rows(), sparse.cols());
    permuted.setFromTriplets(entries.begin(), entries.end());
    permutedFrom.resize(permuted.nonZeros());
    for (Eigen::Index q = 0; q < permuted.nonZeros(); ++q) permutedFrom[q] = static_cast<int>(permuted.valuePtr()[q]) - 1;
    ldlt.analyzePattern(permuted);
    ldltAnalyzed = true;
  }
  for (std::size_t q = 0; q < permutedFrom.size(); ++q) permuted.valuePtr()[q] = sparse.valuePtr()[permutedFrom[q]];
  ldlt.factorize(permuted);
  // a failed factorization stops at its first zero pivot and leaves the rest
  // of D unwritten: read the pivots only after a success
  if (ldlt.info() != Eigen::Success) {
    pivotRatio = 0.0;
    return false;
  }
  // below kSparseRegularPivotRatio (or with a pivot not positive) the
  // rank-revealing solve decides
  const Eigen::VectorXd raw = ldlt.vectorD(), d = raw.cwiseAbs();
  pivotRatio = d.size() > 0 && d.maxCoeff() > 0.0 ? d.minCoeff() / d.maxCoeff() : 1.0;
  return (raw.size() == 0 || raw.minCoeff() > 0.0) && pivotRatio >= kSparseRegularPivotRatio;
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
  watchedCuts.assign(cuts.cuts().size(), 0);
  watchedRowCount = 0;
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    for (int i = 0; i < cut.rows; ++i)
      if (droppedIndex[cut.rowAdr + i] >= 0) watchedCuts[c] = 1;
    if (watchedCuts[c]) watchedRowCount += cut.rows;
  }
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
  // the cuts with dropped rows (`watched`, set at the detection), whose rows give the scale
  const std::vector<char>& watched = watchedCuts;
  // residuals of the dropped rows, then the sum of |terms| of the watched rows
  std::vector<double>& acc = droppedAcc;
  std::vector<double>& sum = droppedSum;
  acc.assign(nd + 1, 0.0);
  sum.assign(nd + 1, 0.0);
  double scale = 0.0;
  for (const auto& b : values.gamma) {
    if (!watched[b.rowCut]) continue;
    const model::CutJoint& rc = cuts.cuts()[b.rowCut];
    const model::CutJoint& cc = cuts.cuts()[b.colCut];
    const double* xc = x.data() + cc.rowAdr;
    const double* value = values.value(b);
    for (int i = 0; i < rc.rows; ++i) {
      const int k = droppedIndex[rc.rowAdr + i];
      double row = 0.0;
      for (int j = 0; j < cc.rows; ++j) {
        const double term = value[i * cc.rows + j] * xc[j];
        scale += std::abs(term);
        row += term;
      }
      if (k >= 0) acc[k] -= row;
    }
  }
  acc[nd] = scale;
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
  const double mean = sum[nd] / std::max(watchedRowCount, 1);
  return worst > kDroppedResidualTolerance * mean && worst > 0.0;
}

void TrilinosCutSolver::Impl::chooseTurned(const model::CutSet& cuts)
{
  // a cut is turned where its diagonal block's rank (eigenvalues above
  // kRedundancyTolerance of its largest) is the number of its kept rows:
  // its dropped rows depend on its own kept rows only
  turned.assign(cuts.cuts().size(), 0);
  basis.assign(cuts.cuts().size(), CutBlock());
  keptPlaces.clear();
  keptPlaceAdr.assign(1, 0);
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    for (int i = 0; i < cut.rows; ++i)
      if (droppedIndex[cut.rowAdr + i] < 0) keptPlaces.push_back(i);
    keptPlaceAdr.push_back(static_cast<int>(keptPlaces.size()));
  }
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

void TrilinosCutSolver::Impl::solveSparse(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                          dynamics::GammaConditioning& cond, Eigen::VectorXd& x)
{
  cond.rows = cond.rank = selection.kept();
  if (straightLayout(cuts, values)) {
    // the blocks straight into the band; a singular position goes the whole way below
    std::vector<double>& f = bandDirect.stored();
    std::fill(f.begin(), f.end(), 0.0);
    const double* entry = values.entries.data();
    const int* slot = straightSlot.data();
    for (std::size_t e = 0; e < straightSlot.size(); ++e)
      if (slot[e] >= 0) f[slot[e]] += entry[e];
    psiGlobal.setZero(cuts.rowCount());
    for (const auto& p : values.psi) {
      const model::CutJoint& rc = cuts.cuts()[p.cut];
      for (int i = 0; i < rc.rows; ++i) psiGlobal[rc.rowAdr + i] += p.value[i];
    }
    if (factorBand(/*stored=*/true, cond.pivotRatio)) {
      x = psiGlobal;
      bandDirect.solveInPlace(x.data());
      straightSolve = true;
      lastSingular = false;
      return;
    }
  }
  straightSolve = false;
  assembleGlobal(cuts, values);
  decouple();
  const bool regular = factorSparse(cond.pivotRatio);
  if (regular && bandedDirect) {
    x = psiGlobal;  // (x's storage kept from the last solve)
    bandDirect.solveInPlace(x.data());
  } else if (regular) {
    x = perm * psiGlobal;
    x = ldlt.solve(x);
    x = permInv * x;
  } else {
    x = solveSingular(cond);
  }
  lastSingular = !regular;
}

}  // namespace catena::cutjoint
