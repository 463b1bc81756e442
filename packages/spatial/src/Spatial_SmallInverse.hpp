#pragma once
/// \file Spatial_SmallInverse.hpp
/// The inverse of a small (n <= 6) symmetric positive definite matrix by
/// Cholesky, in plain loops: a joint's M_kk (Dynamics_Triangularize.hpp) and
/// a cut joint's diagonal block of Gamma (CUT BLOCKS, CutJoint_Operators).
/// Eigen's dynamic-size LLT or LU there cost more in its blocked kernels
/// (packing, a triangular solve per column) than the arithmetic.
#include <cmath>

namespace catena::spatial {

/// D's lower half, column-major with stride 6, in; its whole inverse,
/// column-major with stride n, out (exactly symmetric). L L^T = D, then L^-1
/// with the reciprocal pivots (no division on the chains but those), then
/// L^-T L^-1. False (out untouched) at the first pivot not above
/// `minPivot` (a pivot is D(j, j) less the squares of row j of L so far).
inline bool invertSymmetricPositive(const double* D, int n, double* out, double minPivot = 0.0)
{
  double L[36], Li[36];  // L and L^-1, lower halves, stride 6
  for (int c = 0; c < n; ++c) {
    double s = D[c + 6 * c];
    for (int k = 0; k < c; ++k) s -= L[c + 6 * k] * L[c + 6 * k];
    if (!(s > minPivot)) return false;
    const double lc = std::sqrt(s), inv = 1.0 / lc;
    L[c + 6 * c] = lc;
    Li[c + 6 * c] = inv;
    for (int r = c + 1; r < n; ++r) {
      double x = D[r + 6 * c];
      for (int k = 0; k < c; ++k) x -= L[r + 6 * k] * L[c + 6 * k];
      L[r + 6 * c] = x * inv;
    }
  }
  for (int c = 0; c < n; ++c)
    for (int r = c + 1; r < n; ++r) {
      double x = 0.0;
      for (int k = c; k < r; ++k) x += L[r + 6 * k] * Li[k + 6 * c];
      Li[r + 6 * c] = -x * Li[r + 6 * r];
    }
  for (int c = 0; c < n; ++c)
    for (int r = c; r < n; ++r) {
      double x = 0.0;
      for (int k = r; k < n; ++k) x += Li[k + 6 * r] * Li[k + 6 * c];
      out[r + n * c] = out[c + n * r] = x;
    }
  return true;
}

/// invertSymmetricPositive() of one or two rows (a planar loop's block of
/// Gamma in CUT BLOCKS) in closed form: the same pivots, d and a - b^2 / d,
/// the same tests, one division. (Apart from the general one so that the
/// triangularization, which inlines that, keeps its code as it is.)
inline bool invertSymmetricPositiveUpTo2(const double* D, int n, double* out, double minPivot = 0.0)
{
  if (n == 1) {
    if (!(D[0] > minPivot)) return false;
    out[0] = 1.0 / D[0];
    return true;
  }
  const double d = D[0], b = D[1], a = D[7];
  if (!(d > minPivot)) return false;
  const double det = d * a - b * b;  // d times the second pivot
  if (!(det > minPivot * d)) return false;
  const double inv = 1.0 / det;
  out[0] = a * inv;
  out[1] = out[2] = -b * inv;
  out[3] = d * inv;
  return true;
}

}  // namespace catena::spatial
