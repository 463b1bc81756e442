#include "Dynamics_BodyKinematics.hpp"

#include <algorithm>

namespace catena::dynamics {

Vec3 BodyKinematics::pointPosition(const Model& m, int k, const Vec3& p_body) const
{
  const model::Pose& jc = m.joint(k).inChild;
  return o[k] + R[k] * (jc.R.transpose() * (p_body - jc.p));
}

Vec3 BodyKinematics::pointVelocity(int k, const Vec3& x) const
{
  return V[k].tail<3>() + V[k].head<3>().cross(x - com[k]);
}

Mat3 BodyKinematics::bodyRotation(const Model& m, int k) const
{
  return R[k] * m.joint(k).inChild.R.transpose();
}

ElementState evaluateElement(const Model& m, const model::PointToPointElement& e,
                             const BodyKinematics& kin)
{
  ElementState s;
  s.xA = e.bodyA < 0 ? e.pointA : kin.pointPosition(m, e.bodyA, e.pointA);
  s.xB = e.bodyB < 0 ? e.pointB : kin.pointPosition(m, e.bodyB, e.pointB);
  const Vec3 vA = e.bodyA < 0 ? Vec3::Zero() : kin.pointVelocity(e.bodyA, s.xA);
  const Vec3 vB = e.bodyB < 0 ? Vec3::Zero() : kin.pointVelocity(e.bodyB, s.xB);
  const Vec3 d = s.xB - s.xA;
  s.length = d.norm();
  s.rate = s.length > 0.0 ? d.dot(vB - vA) / s.length : 0.0;
  s.tension = e.stiffness * (s.length - e.freeLength) + e.damping * s.rate + e.force;
  return s;
}

namespace {

// adds a force f through world point x to body k's resultant about its mass center
void addForceAtPoint(const BodyKinematics& kin, int k, const Vec3& f, const Vec3& x, Vec6& R)
{
  R.head<3>() += (x - kin.com[k]).cross(f);
  R.tail<3>() += f;
}

}  // namespace

void BodyKinematics::getState(int k, double* state) const
{
  std::copy(R[k].data(), R[k].data() + 9, state);
  std::copy(o[k].data(), o[k].data() + 3, state + 9);
  std::copy(com[k].data(), com[k].data() + 3, state + 12);
  std::copy(V[k].data(), V[k].data() + 6, state + 15);
}

void BodyKinematics::setState(int k, const double* state)
{
  R[k] = Eigen::Map<const Mat3>(state);
  o[k] = Eigen::Map<const Vec3>(state + 9);
  com[k] = Eigen::Map<const Vec3>(state + 12);
  V[k] = Eigen::Map<const Vec6>(state + 15);
}

void evaluateAppliedLoads(const Model& m, double t, const double* q, const double* v,
                          const BodyKinematics& kin, AppliedLoads& out, const std::vector<int>* bodies,
                          const ExternalLoads* external)
{
  std::vector<Vec6>& R = out.R;
  // gravity acts through each mass center (eq. 11), and so do external forces
  const Vec3 g = m.gravity();
  const bool externalBody = external && !external->body.empty();
  const bool externalJoint = external && !external->joint.empty();
  auto weigh = [&](int k) {
    R[k].setZero();
    R[k].tail<3>() = m.body(k).mass * g;
    if (externalBody) R[k] += external->body[k];
  };
  if (bodies) {
    for (int k : *bodies) weigh(k);
  } else {
    for (int k = 0; k < m.nbody(); ++k) weigh(k);
  }
  for (const model::BodyLoad& l : m.bodyLoads()) {
    const Mat3 Rb = l.inWorldFrame ? Mat3::Identity() : kin.bodyRotation(m, l.body);
    const Vec3 x = kin.pointPosition(m, l.body, l.point);
    addForceAtPoint(kin, l.body, Rb * l.force, x, R[l.body]);
    R[l.body].head<3>() += Rb * l.torque;
  }
  for (const model::PointToPointElement& e : m.pointToPoint()) {
    const ElementState s = evaluateElement(m, e, kin);
    if (s.length == 0.0) continue;  // no direction: the element carries no load
    const Vec3 fA = (s.xB - s.xA) * (s.tension / s.length);  // pulls A toward B
    if (e.bodyA >= 0) addForceAtPoint(kin, e.bodyA, fA, s.xA, R[e.bodyA]);
    if (e.bodyB >= 0) addForceAtPoint(kin, e.bodyB, -fA, s.xB, R[e.bodyB]);
  }

  std::vector<double>& tau = out.tau;
  std::fill(tau.begin(), tau.end(), 0.0);
  auto addJoint = [&](int k) {
    addJointLoad(m, k, t, q, v, tau.data());
    if (externalJoint)
      for (int i = m.vAdr(k); i < m.vAdr(k) + m.vNum(k); ++i) tau[i] += external->joint[i];
  };
  if (bodies) {
    for (int k : *bodies) addJoint(k);
  } else {
    for (int k = 0; k < m.nbody(); ++k) addJoint(k);
  }
}

void addJointLoad(const Model& m, int k, double t, const double* q, const double* v, double* tau)
{
  const model::JointLoad& l = m.jointLoads()[k];
  if (!l.active()) return;
  const int qa = m.qAdr(k), va = m.vAdr(k), n = m.vNum(k);
  double* f = tau + va;
  if (l.stiffness != 0.0)
    for (int i = 0; i < n; ++i) f[i] -= l.stiffness * (q[qa + i] - (l.restPosition.empty() ? 0.0 : l.restPosition[i]));
  for (int i = 0; i < n; ++i) f[i] -= l.damping * v[va + i];
  for (std::size_t i = 0; i < l.constant.size(); ++i) f[i] += l.constant[i];
  l.table.addInterpolated(t, f);
}

Energy computeEnergy(const Model& m, const double* q, const BodyKinematics& kin)
{
  Energy e;
  for (int k = 0; k < m.nbody(); ++k) {
    const Vec3 w = kin.V[k].head<3>(), vc = kin.V[k].tail<3>();
    const Mat3 Iw = kin.R[k] * m.inertiaInJointFrame(k) * kin.R[k].transpose();
    e.kinetic += 0.5 * (w.dot(Iw * w) + m.body(k).mass * vc.squaredNorm());
    e.potential -= m.body(k).mass * m.gravity().dot(kin.com[k]);
    const model::JointLoad& l = m.jointLoads()[k];
    if (l.stiffness != 0.0)
      for (int i = 0; i < m.qNum(k); ++i) {
        const double dq = q[m.qAdr(k) + i] - (l.restPosition.empty() ? 0.0 : l.restPosition[i]);
        e.potential += 0.5 * l.stiffness * dq * dq;
      }
  }
  for (const model::PointToPointElement& el : m.pointToPoint()) {
    const ElementState s = evaluateElement(m, el, kin);
    const double stretch = s.length - el.freeLength;
    e.potential += 0.5 * el.stiffness * stretch * stretch + el.force * s.length;
  }
  return e;
}

Momentum computeMomentum(const Model& m, const BodyKinematics& kin)
{
  Momentum p;
  for (int k = 0; k < m.nbody(); ++k) {
    const Vec3 w = kin.V[k].head<3>(), vc = kin.V[k].tail<3>();
    const Mat3 Iw = kin.R[k] * m.inertiaInJointFrame(k) * kin.R[k].transpose();
    const Vec3 lin = m.body(k).mass * vc;
    p.linear += lin;
    p.angular += Iw * w + kin.com[k].cross(lin);
  }
  return p;
}

}  // namespace catena::dynamics
