#pragma once
/// \file CutJoint_Operators.hpp
/// Gamma and Catena's own preconditioners as Tpetra operators for Belos,
/// applied straight from the arrays of Gamma's CrsMatrix (private to the
/// cutjoint package). On a 5-row Gamma, Tpetra's CrsMatrix::apply and
/// Ifpack2's Relaxation::apply each cost 10 000-13 000 instructions of views
/// and checks around 25 multiply-adds (callgrind, bench/README.md "The cost
/// of one solve"); these cost a few hundred. Gamma's CrsMatrix stays: it is
/// what Ifpack2 and Amesos2 read, and its values are replaced in place, so
/// the arrays these operators hold stay where they are.
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "CutJoint_Band.hpp"
#include <Tpetra_Import.hpp>

#include "CutJoint_SolverTypes.hpp"

namespace catena::cutjoint::detail {

/// Gamma's owned rows as Belos applies them: Y = beta Y + alpha Gamma X.
class GammaOperator : public op_type {
public:
  explicit GammaOperator(Teuchos::RCP<const crs_type> gamma);
  Teuchos::RCP<const map_type> getDomainMap() const override { return gamma_->getDomainMap(); }
  Teuchos::RCP<const map_type> getRangeMap() const override { return gamma_->getRangeMap(); }
  bool hasTransposeApply() const override { return true; }
  void apply(const mv_type& X, mv_type& Y, Teuchos::ETransp mode = Teuchos::NO_TRANS, SC alpha = 1.0,
             SC beta = 0.0) const override;

private:
  Teuchos::RCP<const crs_type> gamma_;
  crs_type::local_matrix_host_type local_;
  Teuchos::RCP<const Tpetra::Import<>> importer_;  ///< null where the column map is the domain map
  mutable Teuchos::RCP<mv_type> columns_;          ///< X on the column map (several ranks)
};

/// A preconditioner of Catena's own: recomputed from Gamma's values at
/// every solve, applied as Y = beta Y + alpha M^-1 X.
class CutPreconditioner : public op_type {
public:
  /// From Gamma's current values; throws std::runtime_error where they are
  /// singular (a singular position of a loop: the caller hands it on).
  virtual void compute() = 0;
  Teuchos::RCP<const map_type> getDomainMap() const override { return gamma_->getDomainMap(); }
  Teuchos::RCP<const map_type> getRangeMap() const override { return gamma_->getRangeMap(); }
  bool hasTransposeApply() const override { return true; }

protected:
  explicit CutPreconditioner(Teuchos::RCP<const crs_type> gamma);
  /// Where Gamma's entry (local row, owned local column) is in its value array; -1: no entry.
  long long placeOf(LO row, LO column) const;
  Teuchos::RCP<const crs_type> gamma_;
  crs_type::local_matrix_host_type local_;
  std::vector<LO> ownedColumn_;  ///< (column map) the domain map's local index, -1 if another rank's
};

/// "CUT BLOCKS": block Jacobi, one block per cut joint, its 6 - nu rows'
/// diagonal block of Gamma (inverted through its Cholesky factor).
class CutBlocks final : public CutPreconditioner {
public:
  /// \param blocks (first owned local row, rows) of each cut this rank owns
  CutBlocks(Teuchos::RCP<const crs_type> gamma, std::vector<std::pair<LO, int>> blocks);
  void compute() override;
  void apply(const mv_type& X, mv_type& Y, Teuchos::ETransp mode = Teuchos::NO_TRANS, SC alpha = 1.0,
             SC beta = 0.0) const override;

private:
  std::vector<std::pair<LO, int>> blocks_;
  /// (blocks, side by side from placeAdr_[b] and inverseAdr_[b]) each block's lower half's places in
  /// Gamma's values, column by column; its inverse, rows x rows column-major
  std::vector<long long> places_;
  std::vector<double> inverse_;
  std::vector<std::size_t> placeAdr_, inverseAdr_;
};

/// "RANK LDLT": each rank's rows of Gamma against its own columns, factored
/// at every solve: Gamma's exact inverse on one rank, block Jacobi by ranks
/// (additive Schwarz without overlap) on several. A band of at most
/// kBandLimit sub-diagonals (a chain's Gamma has 2(6 - nu) - 1; a tree's
/// after Reverse Cuthill-McKee, often few) is factored by banded L D L^T (no square roots);
/// a wider one by sparse LDL^T, its pattern analysed once.
class RankLdlt final : public CutPreconditioner {
public:
  static constexpr int kBandLimit = BandLdlt::kBandLimit;
  explicit RankLdlt(Teuchos::RCP<const crs_type> gamma);
  void compute() override;
  void apply(const mv_type& X, mv_type& Y, Teuchos::ETransp mode = Teuchos::NO_TRANS, SC alpha = 1.0,
             SC beta = 0.0) const override;
  /// Sub-diagonals of the rank's rows (-1: factored sparse).
  int band() const { return band_; }

private:
  [[noreturn]] void singular(double pivot, double largest) const;
  Eigen::Index n_ = 0;
  int band_ = -1;
  BandLdlt banded_;  ///< where band_ >= 0
  // sparse
  Eigen::SparseMatrix<double> rows_;   ///< owned rows x owned columns
  std::vector<long long> places_;      ///< (rows_'s stored entries) place in Gamma's values
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  mutable Eigen::VectorXd in_, out_;
};

}  // namespace catena::cutjoint::detail
