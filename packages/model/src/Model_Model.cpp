#include "Model_Model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "Spatial_Rotation.hpp"

namespace catena::model {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

bool isAxial(JointType t)
{
  return t == JointType::Revolute || t == JointType::Prismatic || t == JointType::Cylindrical;
}

}  // namespace

void checkMassProperties(const Body& body)
{
  const std::string who = "body '" + body.name + "': ";
  if (!(body.mass > 0.0) || !std::isfinite(body.mass))
    fail(who + "'Mass' must be positive and finite (got " + std::to_string(body.mass) + ")");
  const Mat3& I = body.inertia;
  if (!I.allFinite()) fail(who + "'Inertia' has non-finite entries");
  const double scale = std::max(I.cwiseAbs().maxCoeff(), 1e-300);
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    fail(who + "'Inertia' is not symmetric");
  const Vec3 m = Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues();
  if (!(m.minCoeff() > 0.0))
    fail(who + "'Inertia' is not positive definite (smallest principal moment " +
         std::to_string(m.minCoeff()) + ")");
  const double tol = 1e-12 * m.sum();
  if (m[2] > m[0] + m[1] + tol) {
    std::ostringstream os;
    os << who << "'Inertia' violates the triangle inequality of principal moments ("
       << m[0] << " + " << m[1] << " < " << m[2] << "): no rigid body has it";
    fail(os.str());
  }
}

int ModelBuilder::addBody(const Body& body)
{
  if (body.name.empty()) fail("a body needs a name");
  if (body.name == "ground") fail("'ground' is reserved for the inertial frame");
  if (bodyIndex(body.name) >= 0) fail("body '" + body.name + "' is defined twice");
  checkMassProperties(body);
  body_index_.emplace(body.name, bodyCount());
  bodies_.push_back(body);
  return static_cast<int>(bodies_.size()) - 1;
}

Joint ModelBuilder::checkedJoint(const Joint& joint, const Vec3& axis) const
{
  if (joint.name.empty()) fail("a joint needs a name");
  if (joint_index_.count(joint.name) > 0) fail("joint '" + joint.name + "' is defined twice");
  const int nb = bodyCount();
  if (joint.child < 0 || joint.child >= nb)
    fail("joint '" + joint.name + "': its child body does not exist");
  if (joint.parent < -1 || joint.parent >= nb)
    fail("joint '" + joint.name + "': its parent body does not exist");
  if (joint.parent == joint.child)
    fail("joint '" + joint.name + "' connects body '" + bodies_[joint.child].name + "' to itself");
  Joint j = joint;
  if (isAxial(j.type)) {
    if (!(axis.norm() > 0.0) || !axis.allFinite())
      fail("joint '" + joint.name + "': 'Axis' must be a nonzero vector");
    const Mat3 align = spatial::frameWithZAxis(axis);
    j.inParent.R = j.inParent.R * align;
    j.inChild.R = j.inChild.R * align;
  }
  return j;
}

int ModelBuilder::addJoint(const Joint& joint, const Vec3& axis)
{
  joints_.push_back(checkedJoint(joint, axis));
  joint_index_.emplace(joint.name, static_cast<int>(joints_.size()) - 1);
  joint_loads_.emplace_back();
  prescribed_.emplace_back();
  return static_cast<int>(joints_.size()) - 1;
}

int ModelBuilder::addLoopJoint(const Joint& joint, const Vec3& axis)
{
  if (joint.type == JointType::Free)
    fail("loop-closing joint '" + joint.name + "' is Free: it would constrain nothing");
  loop_joints_.push_back(checkedJoint(joint, axis));
  joint_index_.emplace(joint.name, -1 - static_cast<int>(loop_joints_.size()));
  return static_cast<int>(loop_joints_.size()) - 1;
}

void ModelBuilder::setJointLoad(int joint, const JointLoad& load) { joint_loads_.at(joint) = load; }
void ModelBuilder::addBodyLoad(const BodyLoad& load) { body_loads_.push_back(load); }
void ModelBuilder::addPointToPoint(const PointToPointElement& e) { p2p_.push_back(e); }

void ModelBuilder::setPrescribedMotion(int joint, const PrescribedMotion& motion)
{
  const Joint& j = joints_.at(joint);
  if (!hasScalarCoordinates(j.type))
    fail("joint '" + j.name + "': specified motion needs scalar coordinates (not " +
         jointTypeName(j.type) + ")");
  if (static_cast<int>(motion.coordinate.size()) != coordinateCount(j.type))
    fail("joint '" + j.name + "': specified motion needs one function per coordinate (" +
         std::to_string(coordinateCount(j.type)) + ")");
  prescribed_.at(joint) = motion;
}

int ModelBuilder::bodyIndex(const std::string& name) const
{
  const auto it = body_index_.find(name);
  return it == body_index_.end() ? -1 : it->second;
}

int ModelBuilder::jointIndex(const std::string& name) const
{
  const auto it = joint_index_.find(name);
  return it == joint_index_.end() || it->second < 0 ? -1 : it->second;
}

std::vector<int> ModelBuilder::inboardJoints() const
{
  const int nb = bodyCount();
  // each body needs exactly one inboard joint
  std::vector<int> inboard(nb, -1);
  for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
    const int c = joints_[j].child;
    if (inboard[c] >= 0)
      fail("body '" + bodies_[c].name + "' is the child of two joints ('" +
           joints_[inboard[c]].name + "' and '" + joints_[j].name +
           "'): that closes a loop, which needs a loop-closing (cut) joint");
    inboard[c] = j;
  }
  for (int b = 0; b < nb; ++b)
    if (inboard[b] < 0)
      fail("body '" + bodies_[b].name + "' is not connected to ground: no joint has it as child");

  // walking parents from any body must reach ground without revisiting; each
  // body is walked once (state 2: reaches ground), so this is O(n) on chains
  std::vector<char> state(nb, 0);  // 0 unseen, 1 on the current walk, 2 reaches ground
  for (int b = 0; b < nb; ++b) {
    std::vector<int> path;
    int cur = b;
    while (cur >= 0 && state[cur] != 2) {
      if (state[cur] == 1) {
        std::string names;
        for (auto it = std::find(path.begin(), path.end(), cur); it != path.end(); ++it)
          names += (names.empty() ? "'" : ", '") + joints_[inboard[*it]].name + "'";
        fail("joints " + names + " form a cycle that never reaches ground");
      }
      state[cur] = 1;
      path.push_back(cur);
      cur = joints_[inboard[cur]].parent;
    }
    for (int x : path) state[x] = 2;
  }

  return inboard;
}

std::vector<int> ModelBuilder::depthFirstOrder() const
{
  const int nb = bodyCount();
  // depth-first order from ground: subtrees are contiguous, parents first
  std::vector<std::vector<int>> kids(nb + 1);  // kids[0] = roots, kids[b+1] = children of b
  for (int j = 0; j < static_cast<int>(joints_.size()); ++j)
    kids[joints_[j].parent + 1].push_back(joints_[j].child);
  std::vector<int> order, stack(kids[0].rbegin(), kids[0].rend());
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    order.push_back(b);
    for (auto it = kids[b + 1].rbegin(); it != kids[b + 1].rend(); ++it) stack.push_back(*it);
  }
  return order;
}

void ModelBuilder::formTree(Model& m, const std::vector<int>& order, const std::vector<int>& inboard,
                            const std::vector<int>& newIndex) const
{
  const int nb = bodyCount();
  m.bodies_.resize(nb);
  m.joints_.resize(nb);
  m.children_.assign(nb, {});
  m.joint_loads_.resize(nb);
  m.prescribed_.resize(nb);
  m.q_adr_.resize(nb);
  m.q_num_.resize(nb);
  m.v_adr_.resize(nb);
  m.v_num_.resize(nb);
  m.tree_pose_.resize(nb);
  m.com_jc_.resize(nb);
  m.inertia_jc_.resize(nb);
  for (int k = 0; k < nb; ++k) {
    const int b = order[k];
    const int j = inboard[b];
    m.bodies_[k] = bodies_[b];
    Joint jt = joints_[j];
    jt.child = k;
    jt.parent = jt.parent < 0 ? -1 : newIndex[jt.parent];
    m.joints_[k] = jt;
    if (jt.parent >= 0) m.children_[jt.parent].push_back(k);
    m.joint_loads_[k] = joint_loads_[j];
    m.prescribed_[k] = prescribed_[j];
    m.q_adr_[k] = m.nq_;
    m.q_num_[k] = coordinateCount(jt.type);
    m.v_adr_[k] = m.nv_;
    m.v_num_[k] = speedCount(jt.type);
    m.nq_ += m.q_num_[k];
    m.nv_ += m.v_num_[k];
  }
  m.deck_order_.resize(joints_.size());
  for (int j = 0; j < static_cast<int>(joints_.size()); ++j)
    m.deck_order_[j] = newIndex[joints_[j].child];

}

void ModelBuilder::formConstantGeometry(Model& m)
{
  const int nb = m.nbody();
  // constant geometry in each body's computational frame (its child joint frame Jc)
  for (int k = 0; k < nb; ++k) {
    const Joint& jt = m.joints_[k];
    const Body& bd = m.bodies_[k];
    const Mat3 Rc = jt.inChild.R;
    m.com_jc_[k] = Rc.transpose() * (bd.com - jt.inChild.p);
    m.inertia_jc_[k] = Rc.transpose() * bd.inertia * Rc;
    if (jt.parent < 0) {
      m.tree_pose_[k] = jt.inParent;
    } else {
      const Pose& pc = m.joints_[jt.parent].inChild;
      m.tree_pose_[k].R = pc.R.transpose() * jt.inParent.R;
      m.tree_pose_[k].p = pc.R.transpose() * (jt.inParent.p - pc.p);
    }
  }

}

void ModelBuilder::checkJointLoads(const Model& m)
{
  const int nb = m.nbody();
  for (int k = 0; k < nb; ++k) {
    const JointLoad& l = m.joint_loads_[k];
    const Joint& jt = m.joints_[k];
    const std::string who = "joint '" + jt.name + "': ";
    if (l.stiffness != 0.0 && !hasScalarCoordinates(jt.type))
      fail(who + "a joint spring needs scalar coordinates (not " + jointTypeName(jt.type) + ")");
    if (!l.restPosition.empty() && static_cast<int>(l.restPosition.size()) != m.q_num_[k])
      fail(who + "'Rest Position' needs " + std::to_string(m.q_num_[k]) + " entries");
    if (!l.constant.empty() && static_cast<int>(l.constant.size()) != m.v_num_[k])
      fail(who + "'Force' needs " + std::to_string(m.v_num_[k]) + " entries");
    for (const auto& row : l.table.values)
      if (static_cast<int>(row.size()) != m.v_num_[k])
        fail(who + "'Force Table' rows need " + std::to_string(m.v_num_[k]) + " entries");
    for (std::size_t i = 1; i < l.table.times.size(); ++i)
      if (!(l.table.times[i] > l.table.times[i - 1]))
        fail(who + "'Force Table' times must increase strictly");
  }

}

void ModelBuilder::addElements(Model& m, const std::vector<int>& newIndex) const
{
  m.body_loads_ = body_loads_;
  for (auto& l : m.body_loads_) l.body = newIndex.at(l.body);
  m.p2p_ = p2p_;
  for (auto& e : m.p2p_) {
    if (e.bodyA == e.bodyB) fail("point-to-point element '" + e.name + "' joins a body to itself");
    if (e.bodyA >= 0) e.bodyA = newIndex.at(e.bodyA);
    if (e.bodyB >= 0) e.bodyB = newIndex.at(e.bodyB);
    if (e.freeLength < 0.0) fail("point-to-point element '" + e.name + "': 'Free Length' < 0");
  }
  // loop-closing joints: frames in the bodies' computational frames (their Jc)
  auto inComputationalFrame = [&](int body, const Pose& inBody) {
    if (body < 0) return inBody;
    const Pose& jc = m.joints_[body].inChild;
    return Pose{jc.R.transpose() * inBody.R, jc.R.transpose() * (inBody.p - jc.p)};
  };
  for (const Joint& lj : loop_joints_) {
    LoopJoint l;
    l.joint = lj;
    l.joint.child = newIndex[lj.child];
    l.joint.parent = lj.parent < 0 ? -1 : newIndex[lj.parent];
    l.parentFrame = inComputationalFrame(l.joint.parent, lj.inParent);
    l.childFrame = inComputationalFrame(l.joint.child, lj.inChild);
    l.rows = 6 - speedCount(lj.type);
    m.loop_joints_.push_back(l);
  }
}

Model ModelBuilder::build() const
{
  const int nb = bodyCount();
  if (nb == 0) fail("the model has no bodies");
  const std::vector<int> inboard = inboardJoints();
  const std::vector<int> order = depthFirstOrder();
  std::vector<int> newIndex(nb);
  for (int k = 0; k < nb; ++k) newIndex[order[k]] = k;
  Model m;
  formTree(m, order, inboard, newIndex);
  formConstantGeometry(m);
  checkJointLoads(m);
  addElements(m, newIndex);
  if (planar_loop_rows_) formPlanarLoops(m);
  m.gravity_ = gravity_;
  m.subchains_.resize(1);
  m.subchains_[0].bodies.resize(nb);
  for (int k = 0; k < nb; ++k) m.subchains_[0].bodies[k] = k;
  return m;
}

int Model::bodyIndex(const std::string& name) const
{
  for (int k = 0; k < nbody(); ++k)
    if (bodies_[k].name == name) return k;
  return -1;
}

int Model::jointIndex(const std::string& name) const
{
  for (int k = 0; k < nbody(); ++k)
    if (joints_[k].name == name) return k;
  return -1;
}

int Model::loopJointIndex(const std::string& name) const
{
  for (int i = 0; i < static_cast<int>(loop_joints_.size()); ++i)
    if (loop_joints_[i].joint.name == name) return i;
  return -1;
}

int Model::depth() const
{
  std::vector<int> d(nbody(), 1);
  int best = 0;
  for (int k = 0; k < nbody(); ++k) {
    if (parent(k) >= 0) d[k] = d[parent(k)] + 1;
    best = std::max(best, d[k]);
  }
  return best;
}

int Model::branchCount() const
{
  int n = 0;
  for (int k = 0; k < nbody(); ++k) n += children_[k].size() > 1 ? 1 : 0;
  return n;
}

int Model::prescribedSpeedCount() const
{
  int n = 0;
  for (int k = 0; k < nbody(); ++k) n += isPrescribed(k) ? v_num_[k] : 0;
  return n;
}

std::vector<double> Model::neutralConfiguration() const
{
  std::vector<double> q(nq_);
  for (int k = 0; k < nbody(); ++k) neutralCoordinates(joints_[k].type, q.data() + q_adr_[k]);
  return q;
}

}  // namespace catena::model
