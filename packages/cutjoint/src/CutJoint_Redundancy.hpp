#pragma once
/// \file CutJoint_Redundancy.hpp
/// The rows of Gamma F_c = Psi (eq. 35) that repeat others, found once by a
/// rank-revealing factorization and dropped from the solve.
///
/// Gamma = C M^-1 C^T (Dynamics_Hybrid.hpp) is the Gram matrix of the cut
/// constraints' rows C_i in the metric M^-1. A pivot-skipping LDL^T in the
/// row order of Gamma (reverse Cuthill-McKee, CutSet::orderReverseCuthillMcKee)
/// forms, for row i, the pivot
///
///     d_i = Gamma_ii - Gamma_iK Gamma_KK^-1 Gamma_Ki,
///
/// K being the rows kept before i: d_i / Gamma_ii is sin^2 of the angle
/// between C_i and the span of the kept rows' C_K. Row i is dropped when
/// d_i <= tau Gamma_ii (it lies in that span to within sqrt(tau) rad) or
/// Gamma_ii <= tau max_j Gamma_jj (its constraint moves nothing, as the
/// out-of-plane rows of a planar loop do), tau = kRedundancyTolerance.
/// The kept rows' Gamma_KK is then positive definite, with the kept rows'
/// minimum pivot ratio above tau. A planar revolute loop closed by a spatial
/// revolute joint keeps 2 of its 5 rows.
///
/// The factorization is dense within Gamma's band (half-bandwidth b): m b^2
/// work and m (b+1) storage for m rows, once per detection.
///
/// Dropping is exact where the dropped rows' constraints are combinations of
/// the kept ones' (then so are their Psi rows, up to drift): the loads of the
/// kept rows alone give every acceleration, and the dropped rows' loads are
/// zero, the minimum-norm choice among the equivalent loads only for
/// orthogonal rows (the loads are not unique there). Whether that still holds
/// is checked after each solve by the dropped rows' residual
/// (droppedResidualExceeds); only then is the detection run again.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "Model_CutSet.hpp"

namespace catena::cutjoint {

/// tau above: sin^2 of the angle under which a row counts as dependent.
constexpr double kRedundancyTolerance = 1e-9;
/// The dropped rows' residual, relative to the mean size of a row's terms,
/// above which the redundant rows are detected again (a rank change).
constexpr double kDroppedResidualTolerance = 1e-6;
/// At a singular position (TrilinosCutSolver): sin^2 under which a row is a
/// suspect, one whose dependence is decided by the suspects' Schur
/// complement, and the cutoff of that complement's eigenvalues against
/// Gamma's largest diagonal (below it: a null direction of the singular
/// position). Measured on the N four-bar ladder (bench/README.md): a cutoff
/// of 1e-8 keeps N = 5, 10, 20 and 40 within 2e-4 through five singular
/// positions; 1e-11 (the dense solve's) switches branch at N = 5.
constexpr double kSuspectTolerance = 1e-6;
constexpr double kSingularCutoff = 1e-8;
/// The sparse LDL^T's pivot ratio (least over largest) down to which its
/// solve is taken; below it the singular-position solve decides. Measured
/// on the N four-bar ladder with Baumgarte's gains at 50/s (bench/README.md,
/// "Singular positions crossed"): 1e-10 rather than the dense solve's 1e-8
/// takes N = 40 over 20 s at a tolerance of 1e-10 from 9.7 s to 2.9 s
/// (fewer steps where q'' jumps at the edge of the singular solve's window)
/// with the tip error 6.0e-7 -> 3.8e-7; 1e-12 and below make it worse
/// (9.3e-5: the regular solve's error grows as the pivots fall).
constexpr double kSparseRegularPivotRatio = 1e-10;

/// Which rows of Gamma a solve uses.
struct RowSelection {
  std::vector<char> keep;    ///< (rows) 1: kept; 0: dropped (empty: every row kept)
  std::vector<int> dropped;  ///< the dropped rows, increasing
  int rows() const { return static_cast<int>(keep.size()); }
  int kept() const { return rows() - static_cast<int>(dropped.size()); }
  bool operator==(const RowSelection& o) const { return keep == o.keep; }
  bool operator!=(const RowSelection& o) const { return !(*this == o); }
};

/// Pivot-skipping LDL^T of the symmetric positive semidefinite `gamma` (both
/// triangles stored) in its row order, as above.
RowSelection findRedundantRows(const Eigen::SparseMatrix<double>& gamma, double tolerance = kRedundancyTolerance);

/// A cut's square block of Gamma (at most 6 rows), on the stack.
using CutBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

/// Q's columns on `places` (`kept` of them, distinct, each < g.rows()): an
/// orthonormal basis of the range of g, a symmetric positive semidefinite
/// block of rank `kept` (a planar loop's diagonal block of Gamma, whose
/// dropped rows repeat its kept ones); Q's other columns are left as they
/// are. Gram-Schmidt of g's columns with pivoting (the largest remainder
/// next), then one power step (g Q, orthonormalized) toward g's dominant
/// subspace, the range itself up to rounding where the rank is `kept`.
/// Where g has less rank, unit vectors complete the basis.
void rangeBasis(const CutBlock& g, int kept, const int* places, CutBlock& Q);

}  // namespace catena::cutjoint
