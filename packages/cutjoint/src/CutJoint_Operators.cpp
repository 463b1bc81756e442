#include "CutJoint_Operators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "CutJoint_Redundancy.hpp"
#include "Spatial_SmallInverse.hpp"

namespace catena::cutjoint::detail {

namespace {

/// Y = beta Y + alpha Z, column by column (beta = 0 overwrites Y, NaN or not).
inline void scaleInto(double& y, double z, SC alpha, SC beta)
{
  y = beta == 0.0 ? alpha * z : beta * y + alpha * z;
}

}  // namespace

GammaOperator::GammaOperator(Teuchos::RCP<const crs_type> gamma)
    : gamma_(std::move(gamma)), local_(gamma_->getLocalMatrixHost()), importer_(gamma_->getGraph()->getImporter())
{
}

void GammaOperator::apply(const mv_type& X, mv_type& Y, Teuchos::ETransp mode, SC alpha, SC beta) const
{
  // Gamma is symmetric: every mode is the same product
  (void)mode;
  const mv_type* from = &X;
  if (!importer_.is_null()) {
    if (columns_.is_null() || columns_->getNumVectors() != X.getNumVectors())
      columns_ = Teuchos::rcp(new mv_type(gamma_->getColMap(), X.getNumVectors()));
    columns_->doImport(X, *importer_, Tpetra::INSERT);
    from = columns_.get();
  }
  const auto x = from->getLocalViewHost(Tpetra::Access::ReadOnly);
  const auto y = Y.getLocalViewHost(Tpetra::Access::ReadWrite);
  const auto& start = local_.graph.row_map;
  const auto& column = local_.graph.entries;
  const auto& value = local_.values;
  const LO rows = static_cast<LO>(y.extent(0));
  for (std::size_t k = 0; k < y.extent(1); ++k)
    for (LO r = 0; r < rows; ++r) {
      // two sums, alternating: a row's entries are not one chain of dependent additions
      double s0 = 0.0, s1 = 0.0;
      auto p = start(r);
      const auto end = start(r + 1);
      for (; p + 1 < end; p += 2) {
        s0 += value(p) * x(column(p), k);
        s1 += value(p + 1) * x(column(p + 1), k);
      }
      if (p < end) s0 += value(p) * x(column(p), k);
      scaleInto(y(r, k), s0 + s1, alpha, beta);
    }
}

CutPreconditioner::CutPreconditioner(Teuchos::RCP<const crs_type> gamma)
    : gamma_(std::move(gamma)), local_(gamma_->getLocalMatrixHost())
{
  const map_type& columns = *gamma_->getColMap();
  const map_type& owned = *gamma_->getDomainMap();
  ownedColumn_.resize(columns.getNodeNumElements());
  for (LO c = 0; c < static_cast<LO>(ownedColumn_.size()); ++c)
    ownedColumn_[c] = owned.getLocalElement(columns.getGlobalElement(c));
}

long long CutPreconditioner::placeOf(LO row, LO column) const
{
  for (auto p = local_.graph.row_map(row); p < local_.graph.row_map(row + 1); ++p)
    if (ownedColumn_[local_.graph.entries(p)] == column) return static_cast<long long>(p);
  return -1;
}

CutBlocks::CutBlocks(Teuchos::RCP<const crs_type> gamma, std::vector<std::pair<LO, int>> blocks)
    : CutPreconditioner(std::move(gamma)), blocks_(std::move(blocks))
{
  for (const auto& [first, rows] : blocks_) {
    if (rows < 1 || rows > 6) throw std::logic_error("CutBlocks: a cut joint has 1 to 6 rows");
    placeAdr_.push_back(places_.size());
    inverseAdr_.push_back(inverse_.size());
    for (int c = 0; c < rows; ++c)
      for (int r = c; r < rows; ++r) places_.push_back(placeOf(first + r, first + c));
    inverse_.resize(inverse_.size() + static_cast<std::size_t>(rows) * rows, 0.0);
  }
}

void CutBlocks::compute()
{
  // each block's inverse by its Cholesky factor (spatial::invertSymmetricPositive; in
  // closed form for one or two rows)
  const auto& value = local_.values;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const int n = blocks_[b].second;
    double g[36];  // the block's lower half, column-major with stride 6
    double largest = 0.0;
    const long long* place = places_.data() + placeAdr_[b];
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r, ++place) g[r + 6 * c] = *place < 0 ? 0.0 : value(*place);
    for (int i = 0; i < n; ++i) largest = std::max(largest, g[i + 6 * i]);
    // a cut's block is singular where its rows are dependent (a singular
    // position of a loop, or a joint's rows that repeat each other)
    double* inv = inverse_.data() + inverseAdr_[b];
    const double floor = kSparseRegularPivotRatio * largest;
    if (!(largest > 0.0) || !(n <= 2 ? spatial::invertSymmetricPositiveUpTo2(g, n, inv, floor)
                                     : spatial::invertSymmetricPositive(g, n, inv, floor)))
      throw std::runtime_error("CUT BLOCKS: the diagonal block of the cut joint at row " +
                               std::to_string(gamma_->getRowMap()->getGlobalElement(blocks_[b].first)) +
                               " is singular");
  }
}

void CutBlocks::apply(const mv_type& X, mv_type& Y, Teuchos::ETransp, SC alpha, SC beta) const
{
  const auto x = X.getLocalViewHost(Tpetra::Access::ReadOnly);
  const auto y = Y.getLocalViewHost(Tpetra::Access::ReadWrite);
  for (std::size_t k = 0; k < y.extent(1); ++k)
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const auto [first, rows] = blocks_[b];
      const double* inv = inverse_.data() + inverseAdr_[b];  // column-major, symmetric
      double z[6];
      for (int i = 0; i < rows; ++i) {
        double s = 0.0;
        for (int j = 0; j < rows; ++j) s += inv[i + rows * j] * x(first + j, k);
        z[i] = s;
      }
      for (int i = 0; i < rows; ++i) scaleInto(y(first + i, k), z[i], alpha, beta);
    }
}

RankLdlt::RankLdlt(Teuchos::RCP<const crs_type> gamma) : CutPreconditioner(std::move(gamma))
{
  n_ = static_cast<Eigen::Index>(gamma_->getDomainMap()->getNodeNumElements());
  std::vector<Eigen::Triplet<double, int>> entries;
  int band = 0;
  for (LO r = 0; r < n_; ++r)
    for (auto p = local_.graph.row_map(r); p < local_.graph.row_map(r + 1); ++p) {
      const LO c = ownedColumn_[local_.graph.entries(p)];
      if (c < 0) continue;
      band = std::max(band, static_cast<int>(r - c));
      // an entry's value is its place, + 1 (0 would not be stored)
      entries.emplace_back(r, c, static_cast<double>(p) + 1.0);
    }
  in_.resize(n_);
  out_.resize(n_);
  if (band <= kBandLimit) {
    band_ = band;
    std::vector<BandLdlt::Entry> lower;
    for (const auto& e : entries)
      if (e.col() <= e.row()) lower.push_back({e.row(), e.col(), static_cast<long long>(e.value()) - 1});
    banded_.analyze(static_cast<int>(n_), lower);
    return;
  }
  rows_.resize(n_, n_);
  rows_.setFromTriplets(entries.begin(), entries.end());
  rows_.makeCompressed();
  places_.resize(rows_.nonZeros());
  for (Eigen::Index k = 0; k < rows_.nonZeros(); ++k) places_[k] = static_cast<long long>(rows_.valuePtr()[k]) - 1;
  ldlt_.analyzePattern(rows_);
}

void RankLdlt::singular(double pivot, double largest) const
{
  throw std::runtime_error("RANK LDLT: this rank's rows of Gamma are singular (a pivot of " + std::to_string(pivot) +
                           " against " + std::to_string(largest) + ")");
}

void RankLdlt::compute()
{
  // Gamma is positive definite where the constraints are independent: a
  // non-positive or vanishing pivot is a singular position
  const auto& value = local_.values;
  if (n_ == 0) return;
  if (band_ >= 0) {
    banded_.factor(value, [this](double pivot, double largest) {
      if (!(largest > 0.0) || !(pivot >= kSparseRegularPivotRatio * largest)) singular(pivot, largest);
      return true;
    });
    return;
  }
  for (Eigen::Index k = 0; k < rows_.nonZeros(); ++k) rows_.valuePtr()[k] = value(places_[k]);
  ldlt_.factorize(rows_);
  const Eigen::VectorXd d = ldlt_.vectorD();
  const double largest = d.maxCoeff();
  if (ldlt_.info() != Eigen::Success || !(largest > 0.0) || !(d.minCoeff() > 1e-14 * largest))
    singular(d.minCoeff(), largest);
}

void RankLdlt::apply(const mv_type& X, mv_type& Y, Teuchos::ETransp, SC alpha, SC beta) const
{
  const auto x = X.getLocalViewHost(Tpetra::Access::ReadOnly);
  const auto y = Y.getLocalViewHost(Tpetra::Access::ReadWrite);
  for (std::size_t k = 0; k < y.extent(1); ++k) {
    if (band_ >= 0) {
      for (Eigen::Index i = 0; i < n_; ++i) out_[i] = x(i, k);
      banded_.solveInPlace(out_.data());
    } else {
      for (Eigen::Index i = 0; i < n_; ++i) in_[i] = x(i, k);
      out_ = ldlt_.solve(in_);
    }
    for (Eigen::Index i = 0; i < n_; ++i) scaleInto(y(i, k), out_[i], alpha, beta);
  }
}

}  // namespace catena::cutjoint::detail
