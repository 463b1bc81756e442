#include "CutJoint_Redundancy.hpp"

#include <algorithm>

#include <Eigen/Core>

namespace catena::cutjoint {

RowSelection findRedundantRows(const Eigen::SparseMatrix<double>& gamma, double tolerance)
{
  const int m = static_cast<int>(gamma.rows());
  RowSelection s;
  s.keep.assign(m, 1);
  if (m == 0) return s;

  // the band of Gamma (row order as given), and Gamma's lower triangle in it
  int b = 0;
  for (int j = 0; j < gamma.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(gamma, j); it; ++it)
      if (it.value() != 0.0) b = std::max(b, std::abs(static_cast<int>(it.row()) - static_cast<int>(it.col())));
  // A(i, i - j) = Gamma_ij for 0 <= i - j <= b
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, b + 1);
  for (int j = 0; j < gamma.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(gamma, j); it; ++it) {
      const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
      if (r >= c && r - c <= b) A(r, r - c) = it.value();  // (stored zeros may lie outside the band)
    }
  double top = 0.0;
  for (int i = 0; i < m; ++i) top = std::max(top, A(i, 0));

  // up-looking LDL^T by rows, skipping dependent rows: L(i, i - j) = L_ij
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, b + 1);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    const int j0 = std::max(0, i - b);
    // L_ij d_j = Gamma_ij - sum_{l < j} L_il d_l L_jl over kept l (row i of L D)
    for (int j = j0; j < i; ++j) {
      if (!s.keep[j]) continue;
      double w = A(i, i - j);
      for (int l = std::max(j0, j - b); l < j; ++l)
        if (s.keep[l]) w -= L(i, i - l) * d[l] * L(j, j - l);
      L(i, i - j) = w / d[j];
    }
    // the pivot: what row i adds to the span of the kept rows before it
    double di = A(i, 0);
    for (int j = j0; j < i; ++j)
      if (s.keep[j]) di -= L(i, i - j) * L(i, i - j) * d[j];
    const double gii = A(i, 0);
    if (gii <= tolerance * top || di <= tolerance * gii) {
      s.keep[i] = 0;
      s.dropped.push_back(i);
      L.row(i).setZero();
    } else {
      d[i] = di;
    }
  }
  return s;
}

}  // namespace catena::cutjoint
