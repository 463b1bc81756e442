#pragma once
/// \file Spatial_Rotation.hpp
/// Rotations used by the joint models: elementary rotations, quaternion
/// kinematics, and an orthonormal complement of a set of columns.
#include <cmath>

#include <Eigen/QR>

#include "Spatial_Types.hpp"

namespace catena::spatial {

/// diag(R, R) x: both halves of a spatial vector (motion or force, about
/// the same point) in axes turned by R.
template <class V>
inline Vec6 turnHalves(const Mat3& R, const Eigen::MatrixBase<V>& x)
{
  Vec6 y;
  y.head<3>() = R * x.template head<3>();
  y.tail<3>() = R * x.template segment<3>(3);
  return y;
}

/// Rotation by angle a about the z axis (columns are the rotated x, y, z axes).
inline Mat3 rotZ(double a)
{
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

inline Mat3 rotX(double a)
{
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return m;
}

inline Mat3 rotY(double a)
{
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return m;
}

/// A rotation whose third column is the unit vector `axis`: it maps the local
/// z axis onto `axis`. Used to place every axial joint on its local z axis.
inline Mat3 frameWithZAxis(const Vec3& axis)
{
  const Vec3 z = axis.normalized();
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (helper - helper.dot(z) * z).normalized();  // z = e_z gives the identity
  Mat3 m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}

/// Time derivative of a unit quaternion q (parent-to-child rotation) whose
/// body rotates with angular velocity w expressed in the child (body) frame:
/// qdot = 1/2 q (x) (0, w).
inline Eigen::Vector4d quaternionRate(const Eigen::Vector4d& wxyz, const Vec3& w_child)
{
  const double qw = wxyz[0], qx = wxyz[1], qy = wxyz[2], qz = wxyz[3];
  Eigen::Vector4d d;
  d[0] = 0.5 * (-qx * w_child.x() - qy * w_child.y() - qz * w_child.z());
  d[1] = 0.5 * (qw * w_child.x() + qy * w_child.z() - qz * w_child.y());
  d[2] = 0.5 * (qw * w_child.y() + qz * w_child.x() - qx * w_child.z());
  d[3] = 0.5 * (qw * w_child.z() + qx * w_child.y() - qy * w_child.x());
  return d;
}

/// Rotation matrix of a quaternion stored as (w, x, y, z); the quaternion need
/// not be normalized exactly (it is normalized here).
inline Mat3 rotationFromWxyz(const double* wxyz)
{
  return Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}

/// orthogonalComplement() of one column a (a revolute or prismatic joint's
/// chi), written into the first five rows of chi, its sixth row zero: one
/// reflector, H = I - tau w w^T with w = (1, e); QR's Q is H, and its last
/// five columns are (H symmetric) its last five rows, formed here without
/// the QR's general machinery, column by column.
inline void orthogonalComplementOfOne(const Eigen::Matrix<double, 6, 1>& a, Mat6& chi)
{
  Eigen::Matrix<double, 5, 1> e;
  double tau = 0.0, beta = 0.0;
  a.makeHouseholder(e, tau, beta);
  const Eigen::Matrix<double, 5, 1> te = -tau * e;
  chi.col(0).head<5>() = te;  // w_0 = 1
  for (int c = 1; c < 6; ++c) {
    chi.col(c).head<5>() = te * e[c - 1];
    chi(c - 1, c) += 1.0;
  }
  chi.row(5).setZero();
}

/// Rows spanning the orthogonal complement of the columns of A (6 x n, full
/// column rank): a (6-n) x 6 matrix chi with chi * A = 0 and chi chi^T = U
/// (the chi of eq. 32).
inline Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6>
orthogonalComplement(const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>& A)
{
  const int n = static_cast<int>(A.cols());
  if (n == 0) return Mat6::Identity();
  if (n == 1) {
    Mat6 chi;
    orthogonalComplementOfOne(A.col(0), chi);
    return chi.topRows<5>();
  }
  Eigen::HouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>> qr(A);
  const Mat6 Q = qr.householderQ();
  return Q.rightCols(6 - n).transpose();
}

}  // namespace catena::spatial
