#pragma once
/// \file Model_Joint.hpp
/// Joint types: coordinates, generalized speeds, relative kinematics, and the
/// partial-velocity matrix P with its orthogonal complement chi (eqs. 9, 32).
///
/// Every joint connects a frame fixed in its parent (the parent joint frame,
/// Jp) to a frame fixed in its child (the child joint frame, Jc); at the
/// neutral configuration the two coincide. Axial joints act along the local z
/// axis of the joint frames (the model builder rotates the frames so that a
/// user-given axis becomes z).
///
/// Generalized speed conventions (also in docs/input-decks.md):
///   revolute     q = [angle]             v = qdot
///   prismatic    q = [distance]          v = qdot
///   cylindrical  q = [angle, distance]   v = qdot
///   universal    q = [a about x, b about the rotated y]   v = qdot
///   spherical    q = unit quaternion (w,x,y,z) of Jc in Jp;  v = angular
///                velocity of Jc relative to Jp, in Jc coordinates
///   planar       q = [x, y, angle] in the xy plane of Jp;   v = qdot
///   free         q = [position of Jc origin in Jp, quaternion (w,x,y,z)];
///                v = [angular velocity; velocity of the Jc origin], both
///                relative to Jp and in Jc coordinates
///   weld         no coordinates
#include <string>

#include "Spatial_Types.hpp"

namespace catena::model {

using spatial::Mat3;
using spatial::Mat6;
using spatial::Vec3;
using spatial::Vec6;

enum class JointType { Revolute, Prismatic, Cylindrical, Universal, Spherical, Planar, Free, Weld };

/// Number of position coordinates of a joint type.
int coordinateCount(JointType type);
/// Number of generalized speeds (degrees of freedom, nu) of a joint type.
int speedCount(JointType type);
/// True when the coordinates are plain numbers with qdot == v (no quaternion).
bool hasScalarCoordinates(JointType type);

std::string jointTypeName(JointType type);
/// Parses a joint type name ("Revolute", "Free", ...); throws std::invalid_argument.
JointType jointTypeFromName(const std::string& name);

/// Relative kinematics of Jc with respect to Jp, all in Jp coordinates.
struct JointKinematics {
  Mat3 R;  ///< orientation of Jc in Jp
  Vec3 p;  ///< position of the Jc origin in Jp
  /// Columns 0..nu-1: [relative angular velocity; velocity of the Jc origin
  /// relative to Jp] per unit generalized speed (6 x nu).
  Mat6 G;
  /// The part of d/dt [relative angular velocity; relative velocity] (time
  /// derivatives taken in Jp) that does not contain vdot: Gdot * v.
  Vec6 c;
};

/// Evaluates the joint at coordinates q (coordinateCount values) and speeds v
/// (speedCount values).
void evaluateJoint(JointType type, const double* q, const double* v, JointKinematics& out);

/// The coordinates whose pose of Jc in Jp is nearest to (R, p): exact for a
/// pose the joint can reach; otherwise the components it cannot reach are
/// dropped (used for loop-closing joints, whose coordinates are not state).
void fitCoordinates(JointType type, const Mat3& R, const Vec3& p, double* q);

/// How far frame Jc is off the reach of a joint whose kinematics at the
/// coordinates fitted to it (fitCoordinates()) are jk, both frames in world
/// (R, p): the rotation vector of Jc's orientation off the reached one and
/// the offset of its origin, moved to a point d from that origin as a small
/// motion: [theta; offset + theta x d] (a loop joint's violation, chi e).
Vec6 jointMisfit(const Mat3& RJp, const Vec3& pJp, const Mat3& RJc, const Vec3& pJc, const JointKinematics& jk,
                 const Vec3& d);

/// Time derivative of the coordinates for speeds v (qdot has coordinateCount entries).
void coordinateRates(JointType type, const double* q, const double* v, double* qdot);

/// Writes the neutral configuration (identity rotation, zero offsets) into q.
void neutralCoordinates(JointType type, double* q);

/// Restores the unit norm of quaternion coordinates; no-op for other types.
void normalizeCoordinates(JointType type, double* q);

/// The partial-velocity matrix of the joint in child-joint-frame terms:
/// columns are the relative twist [angular velocity; velocity of the Jc
/// origin] of Jc per unit speed, in Jc coordinates (6 x nu).
Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> partialVelocities(JointType type, const double* q);

/// chi of eq. (32) for the same frame: (6 - nu) x 6, orthonormal rows, chi P = 0.
Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6> orthogonalComplement(JointType type,
                                                                         const double* q);

}  // namespace catena::model
