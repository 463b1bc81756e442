#pragma once
/// \file Spatial_Types.hpp
/// Small fixed-size linear algebra for Catena: the one place where the spatial
/// vector ordering is chosen.
///
/// Ordering: every 6-vector is [angular; linear], as the paper's A = [alpha; a]
/// (eq. 3) and R = [t; f] (eq. 8). Motion vectors hold angular velocity (or
/// acceleration) of a body and the velocity (acceleration) of a named point of
/// it; force vectors hold the moment about that point and the resultant force.
/// Unless a name says otherwise, vectors are expressed in the Newtonian (world)
/// basis, as in the paper.
#include <Eigen/Core>
#include <Eigen/Geometry>

// Inlining hints for the O(n) sweeps and their small kernels. Left to
// itself, GCC stops inlining Eigen's small loops (and lambdas inside the
// kernels) once a translation unit instantiates several sweeps: 20-40 %
// slower. CATENA_FLATTEN inlines everything a sweep calls.
#if defined(__GNUC__)
#define CATENA_FLATTEN __attribute__((flatten))
#define CATENA_LAMBDA_ALWAYS_INLINE __attribute__((always_inline))
#else
#define CATENA_FLATTEN
#define CATENA_LAMBDA_ALWAYS_INLINE
#endif

namespace catena::spatial {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

/// The cross-product matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a)
{
  Mat3 m;
  m << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return m;
}

inline Vec3 angular(const Vec6& x) { return x.head<3>(); }
inline Vec3 linear(const Vec6& x) { return x.tail<3>(); }

inline Vec6 stack(const Vec3& ang, const Vec3& lin)
{
  Vec6 x;
  x << ang, lin;
  return x;
}

}  // namespace catena::spatial
