#include "Model_Joint.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "Spatial_Rotation.hpp"

namespace catena::model {

using spatial::quaternionRate;
using spatial::rotationFromWxyz;
using spatial::rotX;
using spatial::rotY;
using spatial::rotZ;

int coordinateCount(JointType type)
{
  switch (type) {
    case JointType::Revolute: return 1;
    case JointType::Prismatic: return 1;
    case JointType::Cylindrical: return 2;
    case JointType::Universal: return 2;
    case JointType::Spherical: return 4;
    case JointType::Planar: return 3;
    case JointType::Free: return 7;
    case JointType::Weld: return 0;
  }
  return 0;
}

int speedCount(JointType type)
{
  switch (type) {
    case JointType::Revolute: return 1;
    case JointType::Prismatic: return 1;
    case JointType::Cylindrical: return 2;
    case JointType::Universal: return 2;
    case JointType::Spherical: return 3;
    case JointType::Planar: return 3;
    case JointType::Free: return 6;
    case JointType::Weld: return 0;
  }
  return 0;
}

bool hasScalarCoordinates(JointType type)
{
  return type != JointType::Spherical && type != JointType::Free;
}

std::string jointTypeName(JointType type)
{
  switch (type) {
    case JointType::Revolute: return "Revolute";
    case JointType::Prismatic: return "Prismatic";
    case JointType::Cylindrical: return "Cylindrical";
    case JointType::Universal: return "Universal";
    case JointType::Spherical: return "Spherical";
    case JointType::Planar: return "Planar";
    case JointType::Free: return "Free";
    case JointType::Weld: return "Weld";
  }
  return "?";
}

JointType jointTypeFromName(const std::string& name)
{
  for (JointType t : {JointType::Revolute, JointType::Prismatic, JointType::Cylindrical,
                      JointType::Universal, JointType::Spherical, JointType::Planar,
                      JointType::Free, JointType::Weld}) {
    if (jointTypeName(t) == name) return t;
  }
  throw std::invalid_argument("unknown joint type '" + name +
                              "' (expected Revolute, Prismatic, Cylindrical, Universal, "
                              "Spherical, Planar, Free or Weld)");
}

void fitCoordinates(JointType type, const Mat3& R, const Vec3& p, double* q)
{
  auto wxyz = [&R](double* out) {
    const Eigen::Quaterniond quat(R);
    out[0] = quat.w();
    out[1] = quat.x();
    out[2] = quat.y();
    out[3] = quat.z();
  };
  const double angleZ = std::atan2(R(1, 0), R(0, 0));
  switch (type) {
    case JointType::Revolute: q[0] = angleZ; break;
    case JointType::Prismatic: q[0] = p.z(); break;
    case JointType::Cylindrical:
      q[0] = angleZ;
      q[1] = p.z();
      break;
    case JointType::Universal:
      // R = Rx(a) Ry(b): R(2,1) = sin a, R(1,1) = cos a, R(0,2) = sin b, R(0,0) = cos b
      q[0] = std::atan2(R(2, 1), R(1, 1));
      q[1] = std::atan2(R(0, 2), R(0, 0));
      break;
    case JointType::Spherical: wxyz(q); break;
    case JointType::Planar:
      q[0] = p.x();
      q[1] = p.y();
      q[2] = angleZ;
      break;
    case JointType::Free:
      q[0] = p.x();
      q[1] = p.y();
      q[2] = p.z();
      wxyz(q + 3);
      break;
    case JointType::Weld: break;
  }
}

void evaluateJoint(JointType type, const double* q, const double* v, JointKinematics& out)
{
  out.R.setIdentity();
  out.p.setZero();
  out.G.setZero();
  out.c.setZero();
  switch (type) {
    case JointType::Revolute:
      out.R = rotZ(q[0]);
      out.G(2, 0) = 1.0;
      break;
    case JointType::Prismatic:
      out.p.z() = q[0];
      out.G(5, 0) = 1.0;
      break;
    case JointType::Cylindrical:
      out.R = rotZ(q[0]);
      out.p.z() = q[1];
      out.G(2, 0) = 1.0;
      out.G(5, 1) = 1.0;
      break;
    case JointType::Universal: {
      // R = Rx(a) Ry(b): w = e_x adot + Rx(a) e_y bdot
      const Mat3 Ra = rotX(q[0]);
      out.R = Ra * rotY(q[1]);
      out.G(0, 0) = 1.0;
      out.G.block<3, 1>(0, 1) = Ra.col(1);
      // d/dt (Rx(a) e_y) = (e_x adot) x (Rx(a) e_y)
      out.c.head<3>() = Vec3::UnitX().cross(Ra.col(1)) * (v[0] * v[1]);
      break;
    }
    case JointType::Spherical:
      // w_rel = R w_c; d/dt(R) w_c = R (w_c x w_c) = 0
      out.R = rotationFromWxyz(q);
      out.G.block<3, 3>(0, 0) = out.R;
      break;
    case JointType::Planar:
      out.R = rotZ(q[2]);
      out.p << q[0], q[1], 0.0;
      out.G(3, 0) = 1.0;
      out.G(4, 1) = 1.0;
      out.G(2, 2) = 1.0;
      break;
    case JointType::Free: {
      // w_rel = R w_c, pdot = R v_c; d/dt(R) v_c = R (w_c x v_c)
      out.R = rotationFromWxyz(q + 3);
      out.p << q[0], q[1], q[2];
      out.G.block<3, 3>(0, 0) = out.R;
      out.G.block<3, 3>(3, 3) = out.R;
      const Vec3 wc(v[0], v[1], v[2]), vc(v[3], v[4], v[5]);
      out.c.tail<3>() = out.R * wc.cross(vc);
      break;
    }
    case JointType::Weld:
      break;
  }
}

namespace {

/// The rotation vector (angle times axis) of a rotation matrix. A small
/// angle (sin < 1e-4, cos > 0: the joints' misfits) from its skew part
/// alone, u = vee(M - M^T) / 2 = sin(theta) axis, times theta / sin(theta)
/// = asin(s) / s by its series to s^6 (exact to rounding there; no square
/// root or division on the loop joints' chain); otherwise by its
/// quaternion, the angle 2 atan2(|v|, w) with w >= 0, the same with atan's
/// series where that angle is small.
Vec3 rotationVector(const Mat3& M)
{
  const Vec3 u = 0.5 * Vec3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
  const double s2 = u.squaredNorm();
  if (s2 < 1e-8 && M.trace() > 1.0) return (1.0 + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0)))) * u;
  const Eigen::Quaterniond q(M);
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const double w = sign * q.w();
  const Vec3 v = sign * q.vec();
  const double s = v.norm();
  if (s == 0.0) return Vec3::Zero();
  if (s < 1e-4 * w) {
    const double x = s / w, x2 = x * x;
    // 2 atan(x) / s = (2 / w) (1 - x^2/3 + x^4/5 - x^6/7)
    return (2.0 / w) * (1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0)))) * v;
  }
  return (2.0 * std::atan2(s, w) / s) * v;
}

}  // namespace

Vec6 jointMisfit(const Mat3& RJp, const Vec3& pJp, const Mat3& RJc, const Vec3& pJc, const JointKinematics& jk,
                 const Vec3& d)
{
  const Mat3 reach = RJp * jk.R;
  const Vec3 theta = rotationVector(RJc * reach.transpose());
  const Vec3 offset = pJc - (pJp + RJp * jk.p);
  Vec6 e;
  e << theta, offset + theta.cross(d);
  return e;
}

void coordinateRates(JointType type, const double* q, const double* v, double* qdot)
{
  switch (type) {
    case JointType::Spherical: {
      const Eigen::Vector4d d = quaternionRate(Eigen::Vector4d(q[0], q[1], q[2], q[3]),
                                               Vec3(v[0], v[1], v[2]));
      for (int i = 0; i < 4; ++i) qdot[i] = d[i];
      break;
    }
    case JointType::Free: {
      const Vec3 pdot = rotationFromWxyz(q + 3) * Vec3(v[3], v[4], v[5]);
      const Eigen::Vector4d d = quaternionRate(Eigen::Vector4d(q[3], q[4], q[5], q[6]),
                                               Vec3(v[0], v[1], v[2]));
      for (int i = 0; i < 3; ++i) qdot[i] = pdot[i];
      for (int i = 0; i < 4; ++i) qdot[3 + i] = d[i];
      break;
    }
    default:
      for (int i = 0; i < coordinateCount(type); ++i) qdot[i] = v[i];
  }
}

void neutralCoordinates(JointType type, double* q)
{
  for (int i = 0; i < coordinateCount(type); ++i) q[i] = 0.0;
  if (type == JointType::Spherical) q[0] = 1.0;
  if (type == JointType::Free) q[3] = 1.0;
}

void normalizeCoordinates(JointType type, double* q)
{
  double* quat = type == JointType::Spherical ? q : type == JointType::Free ? q + 3 : nullptr;
  if (!quat) return;
  const double n = std::sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] +
                             quat[3] * quat[3]);
  for (int i = 0; i < 4; ++i) quat[i] /= n;
}

Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> partialVelocities(JointType type, const double* q)
{
  const int nu = speedCount(type);
  double zero[6] = {0, 0, 0, 0, 0, 0};
  JointKinematics jk;
  evaluateJoint(type, q, zero, jk);
  // rotate the Jp-coordinate columns into Jc coordinates
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> P(6, nu);
  for (int i = 0; i < nu; ++i) {
    P.block<3, 1>(0, i) = jk.R.transpose() * jk.G.block<3, 1>(0, i);
    P.block<3, 1>(3, i) = jk.R.transpose() * jk.G.block<3, 1>(3, i);
  }
  return P;
}

Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6> orthogonalComplement(JointType type,
                                                                         const double* q)
{
  return spatial::orthogonalComplement(partialVelocities(type, q));
}

}  // namespace catena::model
