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

model::Model randomTree(const RandomTreeOptions& o)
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
