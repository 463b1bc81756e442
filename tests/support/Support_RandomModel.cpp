#include "Support_RandomModel.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace catena::test {

using model::Body;
using model::Joint;
using model::JointType;
using spatial::Mat3;
using spatial::Quat;
using spatial::Vec3;

namespace {

Mat3 randomRotation(std::mt19937& rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Vec3 randomVec(std::mt19937& rng, double scale)
{
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

}  // namespace

model::ModelBuilder randomTreeBuilder(const RandomTreeOptions& o)
{
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<JointType> types = o.types;
  if (types.empty())
    types = {JointType::Revolute,  JointType::Prismatic, JointType::Cylindrical,
             JointType::Universal, JointType::Spherical, JointType::Planar,
             JointType::Free,      JointType::Weld};
  model::ModelBuilder b;
  for (int k = 0; k < o.nbody; ++k) {
    Body body;
    body.name = "b" + std::to_string(k);
    body.mass = 0.5 + 1.5 * u01(rng);
    body.com = randomVec(rng, 0.3);
    // principal moments satisfying the triangle inequality, randomly rotated
    const double a = 0.05 + 0.2 * u01(rng), c = 0.05 + 0.2 * u01(rng);
    const double bmin = std::abs(a - c) + 0.01, bmax = a + c - 0.01;
    const double bm = bmin + (bmax - bmin) * u01(rng);
    const Mat3 Rp = randomRotation(rng);
    body.inertia = Rp * Vec3(a, bm, c).asDiagonal() * Rp.transpose();
    body.inertia = 0.5 * (body.inertia + body.inertia.transpose()).eval();
    b.addBody(body);

    Joint j;
    j.name = "j" + std::to_string(k);
    j.type = types[k % types.size()];
    j.child = k;
    // mostly a chain, with branches and now and then a second root on ground
    const double draw = u01(rng);
    if (k == 0 || draw < o.newRoot)
      j.parent = -1;
    else if (draw < o.newRoot + o.branching)
      j.parent = static_cast<int>(u01(rng) * k);
    else
      j.parent = k - 1;
    j.inParent.R = randomRotation(rng);
    j.inParent.p = randomVec(rng, 0.6);
    j.inChild.R = randomRotation(rng);
    j.inChild.p = randomVec(rng, 0.4);
    b.addJoint(j, randomVec(rng, 1.0) + Vec3(0.0, 0.0, 0.1));
  }
  if (o.gravity) b.setGravity(Vec3(0.3, -0.2, -9.81));
  if (o.loads) {
    for (int k = 0; k < o.nbody; k += 2) {
      model::JointLoad l;
      l.damping = 0.1 * u01(rng);
      const JointType t = types[k % types.size()];
      if (model::hasScalarCoordinates(t)) {
        l.stiffness = 2.0 * u01(rng);
        l.restPosition.assign(model::coordinateCount(t), 0.1);
      }
      l.constant.assign(model::speedCount(t), 0.3);
      b.setJointLoad(k, l);
    }
    model::BodyLoad bl;
    bl.body = o.nbody - 1;
    bl.force = Vec3(1.0, 0.5, -0.2);
    bl.torque = Vec3(0.1, 0.0, 0.3);
    bl.point = Vec3(0.1, 0.2, 0.0);
    bl.inWorldFrame = false;
    b.addBodyLoad(bl);
    model::PointToPointElement e;
    e.name = "spring";
    e.bodyA = -1;
    e.pointA = Vec3(0.5, 0.5, 1.0);
    e.bodyB = o.nbody / 2;
    e.pointB = Vec3(0.1, 0.0, 0.1);
    e.freeLength = 0.3;
    e.stiffness = 20.0;
    e.damping = 0.5;
    e.force = 1.0;
    b.addPointToPoint(e);
    if (o.nbody > 2) {
      e.name = "strut";
      e.bodyA = 1;
      e.bodyB = o.nbody - 1;
      b.addPointToPoint(e);
    }
  }
  return b;
}

model::Model randomTree(const RandomTreeOptions& o) { return randomTreeBuilder(o).build(); }

model::Model withSpecifiedMotion(const model::Model& plain, int count, std::vector<int>& specified)
{
  // rebuilt through the builder: the joint frames already carry the axis alignment
  model::ModelBuilder b;
  for (int k = 0; k < plain.nbody(); ++k) b.addBody(plain.body(k));
  for (int k = 0; k < plain.nbody(); ++k) b.addJoint(plain.joint(k));
  b.setGravity(plain.gravity());
  specified.clear();
  for (int k = 1; k < plain.nbody() && static_cast<int>(specified.size()) < count; ++k)
    if (model::hasScalarCoordinates(plain.joint(k).type)) specified.push_back(k);
  for (int k : specified) {
    model::PrescribedMotion pm;
    pm.coordinate.resize(plain.qNum(k));
    for (auto& f : pm.coordinate) {
      f.polynomial = {0.1, 0.2, -0.3};
      f.amplitude = 0.2;
      f.frequency = 0.5;
    }
    b.setPrescribedMotion(k, pm);
  }
  return b.build();
}

std::vector<model::Pose> bodyFramesInWorld(const model::Model& m, const std::vector<double>& q)
{
  // plain forward kinematics of the computational frames, then each body frame
  std::vector<model::Pose> comp(m.nbody()), body(m.nbody());
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < m.nbody(); ++k) {
    model::JointKinematics jk;
    model::evaluateJoint(m.joint(k).type, q.data() + m.qAdr(k), zero, jk);
    const model::Pose parent = m.parent(k) >= 0 ? comp[m.parent(k)] : model::Pose{};
    const Mat3 RJp = parent.R * m.treePose(k).R;
    comp[k].R = RJp * jk.R;
    comp[k].p = parent.p + parent.R * m.treePose(k).p + RJp * jk.p;
    const model::Pose& jc = m.joint(k).inChild;
    body[k].R = comp[k].R * jc.R.transpose();
    body[k].p = comp[k].p - body[k].R * jc.p;
  }
  return body;
}

model::Model randomClosedLoops(const RandomTreeOptions& o, const std::vector<JointType>& loopTypes,
                               unsigned seed, std::vector<double>& q)
{
  model::ModelBuilder b = randomTreeBuilder(o);
  const model::Model tree = b.build();
  std::vector<double> v;
  randomState(tree, seed, q, v);
  const std::vector<model::Pose> frame = bodyFramesInWorld(tree, q);
  std::mt19937 rng(seed + 7919);
  std::uniform_int_distribution<int> pick(0, o.nbody - 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (std::size_t l = 0; l < loopTypes.size(); ++l) {
    // two distinct bodies (builder indices), or a body and ground
    const int child = pick(rng);
    int parent = u01(rng) < 0.2 ? -1 : pick(rng);
    while (parent == child) parent = pick(rng);
    auto world = [&](int builderBody) {
      return builderBody < 0 ? model::Pose{} : frame[tree.bodyIndex("b" + std::to_string(builderBody))];
    };
    // one world frame seen from both bodies: the joint sits at its neutral pose
    const model::Pose shared{randomRotation(rng), world(child).p + randomVec(rng, 0.5)};
    auto inBody = [&](const model::Pose& f) {
      return model::Pose{f.R.transpose() * shared.R, f.R.transpose() * (shared.p - f.p)};
    };
    Joint j;
    j.name = "loop" + std::to_string(l);
    j.type = loopTypes[l];
    j.parent = parent;
    j.child = child;
    j.inParent = inBody(world(parent));
    j.inChild = inBody(world(child));
    b.addLoopJoint(j, randomVec(rng, 1.0) + Vec3(0.0, 0.0, 0.1));
  }
  return b.build();
}

void randomState(const model::Model& m, unsigned seed, std::vector<double>& q,
                 std::vector<double>& v)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q.resize(m.nq());
  v.resize(m.nv());
  for (double& x : q) x = u(rng);
  for (double& x : v) x = u(rng);
  for (int k = 0; k < m.nbody(); ++k) model::normalizeCoordinates(m.joint(k).type, q.data() + m.qAdr(k));
}

double relativeDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  double scale = 1.0, worst = 0.0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst / scale;
}

}  // namespace catena::test
