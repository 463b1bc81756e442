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
    // with M = [A B; B^T C] and X = skew(r): S M S^T =
    // [A + X B^T + B X^T + X C X^T,  B + X C;  (B + X C)^T,  C]
    const Mat3 X = skew(r_);
    const Mat3 XC = X * M.bottomRightCorner<3, 3>();
    const Mat3 BB = M.topRightCorner<3, 3>() + XC;
    Mat6 y;
    y.topLeftCorner<3, 3>() = M.topLeftCorner<3, 3>() + X * M.bottomLeftCorner<3, 3>() -
                              BB * X;
    y.topRightCorner<3, 3>() = BB;
    y.bottomLeftCorner<3, 3>() = BB.transpose();
    y.bottomRightCorner<3, 3>() = M.bottomRightCorner<3, 3>();
    return y;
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
