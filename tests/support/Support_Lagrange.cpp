#include "Support_Lagrange.hpp"

#include <Eigen/Cholesky>

#include "Support_RandomModel.hpp"

namespace catena::test {

using dynamics::BodyKinematics;
using dynamics::MassMatrixDynamics;
using model::JointType;
using model::Model;
using spatial::Mat3;
using spatial::Vec3;
using spatial::Vec6;

namespace {

// Rows (world, acting on [w_rel; v_rel of the Jc origin]) that the joint's
// allowed relative motion leaves zero, from the joint frames alone.
std::vector<Vec6> constraintRows(JointType type, const Mat3& Rp, const Mat3& Rc)
{
  const Vec3 x = Rp.col(0), y = Rp.col(1), z = Rp.col(2);
  auto ang = [](const Vec3& a) { Vec6 r; r << a, Vec3::Zero(); return r; };
  auto lin = [](const Vec3& a) { Vec6 r; r << Vec3::Zero(), a; return r; };
  switch (type) {
    case JointType::Revolute: return {ang(x), ang(y), lin(x), lin(y), lin(z)};
    case JointType::Prismatic: return {ang(x), ang(y), ang(z), lin(x), lin(y)};
    case JointType::Cylindrical: return {ang(x), ang(y), lin(x), lin(y)};
    case JointType::Universal: return {ang(x.cross(Rc.col(1))), lin(x), lin(y), lin(z)};  // axes x_p and y_c
    case JointType::Spherical: return {lin(x), lin(y), lin(z)};
    case JointType::Planar: return {ang(x), ang(y), lin(z)};
    case JointType::Weld: return {ang(x), ang(y), ang(z), lin(x), lin(y), lin(z)};
    case JointType::Free: return {};
  }
  return {};
}

// Phi(q, v) = C(q) v over all loop joints, from the world kinematics of the
// O(n^3) formulation.
}  // namespace

Eigen::VectorXd loopVelocities(const Model& m, MassMatrixDynamics& mm, const std::vector<double>& q,
                               const std::vector<double>& v)
{
  std::vector<double> qdd(m.nv());
  mm.accelerations(0.0, q.data(), v.data(), qdd.data());
  const BodyKinematics& kin = mm.kinematics();
  std::vector<double> out;
  for (const model::LoopJoint& l : m.loopJoints()) {
    const int a = l.joint.parent, b = l.joint.child;
    const Mat3 Rp = a >= 0 ? Mat3(kin.R[a] * l.parentFrame.R) : l.parentFrame.R;
    const Mat3 Rc = kin.R[b] * l.childFrame.R;
    const Vec3 oc = kin.o[b] + kin.R[b] * l.childFrame.p;
    auto pointVelocity = [&](int k) {
      if (k < 0) return Vec6(Vec6::Zero());
      Vec6 V;
      V << kin.V[k].head<3>(), kin.V[k].tail<3>() + kin.V[k].head<3>().cross(oc - kin.com[k]);
      return V;
    };
    const Vec6 rel = pointVelocity(b) - pointVelocity(a);
    for (const Vec6& row : constraintRows(l.joint.type, Rp, Rc)) out.push_back(row.dot(rel));
  }
  return Eigen::Map<Eigen::VectorXd>(out.data(), out.size());
}

Eigen::MatrixXd loopJacobian(const Model& m, MassMatrixDynamics& mm, const std::vector<double>& q)
{
  std::vector<double> e(m.nv(), 0.0);
  Eigen::MatrixXd C(loopVelocities(m, mm, q, e).size(), m.nv());
  for (int i = 0; i < m.nv(); ++i) {
    e[i] = 1.0;
    C.col(i) = loopVelocities(m, mm, q, e);
    e[i] = 0.0;
  }
  return C;
}

namespace {

// q moved by h along the motion of speeds v
std::vector<double> moved(const Model& m, const std::vector<double>& q, const std::vector<double>& v, double h)
{
  std::vector<double> out = q, rate(7);
  for (int k = 0; k < m.nbody(); ++k) {
    model::coordinateRates(m.joint(k).type, q.data() + m.qAdr(k), v.data() + m.vAdr(k), rate.data());
    for (int i = 0; i < m.qNum(k); ++i) out[m.qAdr(k) + i] += h * rate[i];
    model::normalizeCoordinates(m.joint(k).type, out.data() + m.qAdr(k));
  }
  return out;
}

}  // namespace

Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> minimumNorm(const Eigen::MatrixXd& A)
{
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A);
  cod.setThreshold(1e-10);
  return cod;
}

std::vector<double> lagrangeQdd(const Model& m, const std::vector<double>& q, const std::vector<double>& v, double t)
{
  MassMatrixDynamics mm(m);
  std::vector<double> free(m.nv());
  mm.accelerations(t, q.data(), v.data(), free.data());
  const Eigen::MatrixXd M = mm.massMatrix();
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  const Eigen::MatrixXd C = loopJacobian(m, mm, q);
  // C qdd = -d/dt(C) v: central differences of Phi along the motion (error ~ h^2)
  const double h = 1e-5;
  const Eigen::VectorXd gamma = -(loopVelocities(m, mm, moved(m, q, v, h), v) -
                                  loopVelocities(m, mm, moved(m, q, v, -h), v)) / (2 * h);
  const Eigen::Map<const Eigen::VectorXd> q0(free.data(), m.nv());
  const Eigen::MatrixXd MinvCt = llt.solve(C.transpose());
  const Eigen::VectorXd mu = minimumNorm(C * MinvCt).solve(gamma - C * q0);
  const Eigen::VectorXd qdd = q0 + MinvCt * mu;
  return {qdd.data(), qdd.data() + qdd.size()};
}

std::vector<double> admissibleSpeeds(const Model& m, const std::vector<double>& q, unsigned seed)
{
  std::vector<double> qq, v;
  randomState(m, seed, qq, v);
  MassMatrixDynamics mm(m);
  const Eigen::MatrixXd C = loopJacobian(m, mm, q);
  Eigen::Map<Eigen::VectorXd> vv(v.data(), v.size());
  vv -= minimumNorm(C).solve(Eigen::VectorXd(C * vv));
  return v;
}

}  // namespace catena::test
