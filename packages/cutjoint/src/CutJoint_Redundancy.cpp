#include "CutJoint_Redundancy.hpp"

#include <algorithm>
#include <cmath>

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

namespace {

/// Orthonormalizes column places[col] of Q against those on places[0 .. col)
/// (Gram-Schmidt, twice: the columns may start nearly parallel); false when
/// nothing is left of it.
bool orthonormalize(CutBlock& Q, const int* places, int col, double scale)
{
  auto q = Q.col(places[col]);
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < col; ++k) q -= Q.col(places[k]) * Q.col(places[k]).dot(q);
  const double n = q.norm();
  if (!(n > 1e-300 * scale)) return false;
  q /= n;
  return true;
}

}  // namespace

void rangeBasis(const CutBlock& g, int kept, const int* places, CutBlock& Q)
{
  // the columns of g by Gram-Schmidt with pivoting (the largest remainder
  // next): a basis of its range where its rank is `kept`; then one power
  // step (g Q, orthonormalized) toward its dominant subspace, which is the
  // range itself up to rounding where the rank is exactly `kept`
  const int n = static_cast<int>(g.rows());
  CutBlock w = g;
  const double scale = std::max(g.cwiseAbs().maxCoeff(), 1e-300);
  bool used[6] = {false, false, false, false, false, false};
  for (int s = 0; s < kept; ++s) {
    int best = -1;
    double bestNorm = -1.0;
    for (int j = 0; j < n; ++j)
      if (!used[j] && w.col(j).squaredNorm() > bestNorm) {
        best = j;
        bestNorm = w.col(j).squaredNorm();
      }
    used[best] = true;
    Q.col(places[s]) = g.col(best);
    if (!orthonormalize(Q, places, s, scale)) {
      // g has less rank than kept rows (not at a detection's choice): a unit
      // vector orthogonal to the others stands in
      for (int e = 0; e < n; ++e) {
        Q.col(places[s]).setZero();
        Q(e, places[s]) = 1.0;
        if (orthonormalize(Q, places, s, 1.0)) break;
      }
    }
    const auto q = Q.col(places[s]);
    for (int j = 0; j < n; ++j)
      if (!used[j]) w.col(j) -= q * q.dot(w.col(j));
  }
  CutBlock power(n, n);
  power.setZero();
  for (int s = 0; s < kept; ++s) power.col(places[s]) = g * Q.col(places[s]);
  for (int s = 0; s < kept; ++s) {
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> keep = Q.col(places[s]);
    Q.col(places[s]) = power.col(places[s]);
    if (!orthonormalize(Q, places, s, scale)) Q.col(places[s]) = keep;  // g Q lost it: keep the column's own
  }
}

}  // namespace catena::cutjoint
