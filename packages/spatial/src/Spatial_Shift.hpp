#pragma once
/// \file Spatial_Shift.hpp
/// The shift operator S of the paper (eqs. 6-7): a pure change of reference
/// point in one common basis.
#include "Spatial_Types.hpp"

namespace catena::spatial {

/// S^{ik} = [U  r x; 0  U] with r the vector from the proximal point (body
/// i(k-1)'s mass center) to the distal point (body ik's mass center), eq. (6).
///
/// S moves a force system from the distal point to the proximal point (eq. 7);
/// its transpose moves a motion (velocity or acceleration matrix) from the
/// proximal point to the distal point. The pair preserves power.
class Shift {
public:
  Shift() : r_(Vec3::Zero()) {}
  explicit Shift(const Vec3& r) : r_(r) {}

  const Vec3& r() const { return r_; }

  /// S^T x: motion [w; v] at the proximal point to the distal point, [w; v + w x r].
  Vec6 shiftMotion(const Vec6& x) const
  {
    Vec6 y = x;
    y.tail<3>() += x.head<3>().cross(r_);
    return y;
  }

  /// S f: force [t; f] at the distal point to the proximal point, [t + r x f; f].
  Vec6 shiftForce(const Vec6& f) const
  {
    Vec6 y = f;
    y.head<3>() += r_.cross(f.tail<3>());
    return y;
  }

  /// S M S^T for a symmetric 6x6 M about the distal point: the same inertia
  /// (or projected composite inertia) about the proximal point, as in eq. (14).
  Mat6 shiftInertia(const Mat6& M) const
  {
    Mat6 y = Mat6::Zero();
    addShiftedInertia(M, y);
    return y;
  }

  /// out += S M S^T for a symmetric M: shiftInertia() accumulated in place.
  void addShiftedInertia(const Mat6& M, Mat6& out) const
  {
    addShiftedInertia(M, out, Vec6::Zero(), 0.0);
  }

  /// out += S (M - s u u^T) S^T for a symmetric M and a u about the distal
  /// point: a projected inertia (M - U U^T / M_kk of eq. 22) moved to the
  /// proximal point. Updates out a whole column at a time, so that reading it
  /// back as columns, as the next step of a recursion does, need not wait for
  /// partial stores; uses r x through its 6 nonzeros. Always inlined: a call
  /// would pass u through memory, on the critical path of the recursion.
  EIGEN_ALWAYS_INLINE void addShiftedInertia(const Mat6& M, Mat6& out, const Vec6& u,
                                             double s) const
  {
    // S (M - s u u^T) S^T = S K with K = (M - s u u^T) S^T: column c of K is
    // column c of M, plus (c < 3) r x-weighted columns 3-5, less s w_c u with
    // w = S u; S then adds X times the lower half of each column to its upper
    // half, X y being y0 X0 + y1 X1 + y2 X2 with X0, X1, X2 the columns of X
    // (padded with zeros to 6)
    const double x = r_.x(), y = r_.y(), z = r_.z();
    Vec6 X0, X1, X2;
    X0 << 0.0, z, -y, 0.0, 0.0, 0.0;
    X1 << -z, 0.0, x, 0.0, 0.0, 0.0;
    X2 << y, -x, 0.0, 0.0, 0.0, 0.0;
    const Vec3 w = u.head<3>() + r_.cross(u.tail<3>());  // upper half of S u
    // forced inline (Spatial_Types.hpp)
    const auto add = [&](int c, const Vec6& Mc, double wc) CATENA_LAMBDA_ALWAYS_INLINE {
      const Vec6 K = Mc - (s * wc) * u;
      out.col(c) += K + K[3] * X0 + K[4] * X1 + K[5] * X2;
    };
    add(0, M.col(0) - z * M.col(4) + y * M.col(5), w[0]);
    add(1, M.col(1) + z * M.col(3) - x * M.col(5), w[1]);
    add(2, M.col(2) - y * M.col(3) + x * M.col(4), w[2]);
    for (int c = 3; c < 6; ++c) add(c, M.col(c), u[c]);
  }

  /// S^{ij} = S^{ik} S^{kj}: shifts compose by adding their offsets.
  Shift then(const Shift& next) const { return Shift(r_ + next.r_); }

  /// The explicit 6x6 matrix of eq. (6), for tests and dense references.
  Mat6 matrix() const
  {
    Mat6 m = Mat6::Identity();
    m.topRightCorner<3, 3>() = skew(r_);
    return m;
  }

private:
  Vec3 r_;
};

}  // namespace catena::spatial
