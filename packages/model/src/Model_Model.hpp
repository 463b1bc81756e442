#pragma once
/// \file Model_Model.hpp
/// The multibody model: bodies, joints (a tree rooted at ground), loads and
/// specified motions. Immutable once built; algorithms take it by const&.
///
/// Bodies are stored in topological order (depth-first from ground, so every
/// subtree is a contiguous range and parent[k] < k). Body k's inboard joint is
/// joint k. The order in which the user listed joints is kept in deckOrder.
#include <string>
#include <unordered_map>
#include <vector>

#include "Model_Joint.hpp"
#include "Model_Loads.hpp"

namespace catena::model {

/// Pose of a frame B in a frame A: x_A = R x_B + p.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};

/// A rigid body: mass properties in its own body frame.
struct Body {
  std::string name;
  double mass = 1.0;              ///< [kg]
  Vec3 com = Vec3::Zero();        ///< mass center in the body frame [m]
  Mat3 inertia = Mat3::Identity();  ///< central inertia, body-frame axes [kg m^2]
};

/// A joint between a parent body (or ground, -1) and a child body.
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  int parent = -1;     ///< parent body, -1 for ground
  int child = -1;      ///< child body
  Pose inParent;       ///< the parent joint frame Jp in the parent body frame (world for ground)
  Pose inChild;        ///< the child joint frame Jc in the child body frame
};

/// A loop-closing joint: a joint between two bodies the tree already
/// connects (or a body and ground). It adds no coordinates; it is always a
/// cut joint, its constraint loads entering Gamma F_c = Psi (eq. 35), and its
/// frames are kept in the bodies' computational frames for the kinematics.
struct LoopJoint {
  Joint joint;       ///< type, name, bodies (model indices) and frames in the body frames
  Pose parentFrame;  ///< Jp in the parent's computational frame (world for ground)
  Pose childFrame;   ///< Jc in the child's computational frame
  /// The rows Gamma carries for this joint: 6 - nu, or fewer where the tree
  /// keeps both bodies in one plane and the other rows repeat it
  /// (Model_PlanarLoops.hpp)
  int rows = 0;
  /// rows < 6 - nu: the plane in the child's computational frame (column 0
  /// its normal, columns 1-2 in it), and the plane's motions the kept rows
  /// are formed from, in order (planarLoopRows())
  Mat3 plane = Mat3::Identity();
  signed char planeMotions[3] = {0, 1, 2};
  bool planar() const { return rows < 6 - speedCount(joint.type); }
};

/// One subchain: a connected set of bodies swept by one O(n) recursion
/// (built by CutSet, Model_CutSet.hpp). Without cuts the whole tree is one
/// subchain.
struct Subchain {
  std::vector<int> bodies;      ///< model body indices, parents first
  int baseCut = -1;             ///< cut joint whose child is the base (floating base); -1: grounded
  std::vector<int> distalCuts;  ///< cut joints whose parent body lies in this subchain
  std::vector<int> loopCuts;    ///< cut loop-closing joints with a body in this subchain
};

class ModelBuilder;

class Model {
public:
  int nbody() const { return static_cast<int>(bodies_.size()); }
  int nq() const { return nq_; }
  int nv() const { return nv_; }

  const Body& body(int k) const { return bodies_[k]; }
  const Joint& joint(int k) const { return joints_[k]; }
  int parent(int k) const { return joints_[k].parent; }
  const std::vector<int>& children(int k) const { return children_[k]; }

  int qAdr(int k) const { return q_adr_[k]; }  ///< first coordinate of joint k
  int qNum(int k) const { return q_num_[k]; }
  int vAdr(int k) const { return v_adr_[k]; }  ///< first generalized speed of joint k
  int vNum(int k) const { return v_num_[k]; }

  /// Pose of joint k's parent frame Jp in the parent's computational frame
  /// (the parent's own child joint frame Jc; the world frame for ground).
  const Pose& treePose(int k) const { return tree_pose_[k]; }
  /// Mass center of body k in its computational frame (its Jc).
  const Vec3& comInJointFrame(int k) const { return com_jc_[k]; }
  /// Central inertia of body k in its computational frame's axes.
  const Mat3& inertiaInJointFrame(int k) const { return inertia_jc_[k]; }

  const Vec3& gravity() const { return gravity_; }
  const std::vector<JointLoad>& jointLoads() const { return joint_loads_; }  ///< (nbody)
  const std::vector<BodyLoad>& bodyLoads() const { return body_loads_; }
  const std::vector<PointToPointElement>& pointToPoint() const { return p2p_; }
  /// Specified motion per joint; empty coordinate list where the joint is free.
  const std::vector<PrescribedMotion>& prescribed() const { return prescribed_; }
  bool isPrescribed(int k) const { return !prescribed_[k].coordinate.empty(); }

  const std::vector<Subchain>& subchains() const { return subchains_; }

  /// The loop-closing joints, in the order declared.
  const std::vector<LoopJoint>& loopJoints() const { return loop_joints_; }
  /// Loop-closing joint index by name, -1 if absent.
  int loopJointIndex(const std::string& name) const;

  /// Joint indices in the order the user declared them.
  const std::vector<int>& deckOrder() const { return deck_order_; }
  /// Body index by name, -1 if absent ("ground" is -1 too).
  int bodyIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;

  /// Depth of the tree (bodies on the longest ground-to-tip path).
  int depth() const;
  /// Bodies with more than one child.
  int branchCount() const;
  int prescribedSpeedCount() const;

  /// The neutral state: identity rotations, zero offsets.
  std::vector<double> neutralConfiguration() const;

private:
  friend class ModelBuilder;
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<std::vector<int>> children_;
  std::vector<int> q_adr_, q_num_, v_adr_, v_num_;
  std::vector<Pose> tree_pose_;
  std::vector<Vec3> com_jc_;
  std::vector<Mat3> inertia_jc_;
  Vec3 gravity_ = Vec3::Zero();
  std::vector<JointLoad> joint_loads_;
  std::vector<BodyLoad> body_loads_;
  std::vector<PointToPointElement> p2p_;
  std::vector<PrescribedMotion> prescribed_;
  std::vector<Subchain> subchains_;
  std::vector<LoopJoint> loop_joints_;
  std::vector<int> deck_order_;
  int nq_ = 0, nv_ = 0;
};

/// Collects bodies, joints and loads in any order, checks them and builds a
/// Model. Errors are std::invalid_argument naming the body or joint.
class ModelBuilder {
public:
  /// Adds a body; returns its builder index. Mass properties are checked here.
  int addBody(const Body& body);
  /// Adds a joint between bodies named by builder index (parent -1 = ground).
  /// For axial joints (revolute, prismatic, cylindrical) `axis`, given in the
  /// parent joint frame, is the joint axis; the joint frames are turned so it
  /// becomes their z axis.
  int addJoint(const Joint& joint, const Vec3& axis = Vec3::UnitZ());
  /// Adds a loop-closing joint (same conventions as addJoint) between two
  /// bodies that the tree of ordinary joints connects already.
  int addLoopJoint(const Joint& joint, const Vec3& axis = Vec3::UnitZ());
  void setGravity(const Vec3& g) { gravity_ = g; }
  void setJointLoad(int joint, const JointLoad& load);
  void addBodyLoad(const BodyLoad& load);
  void addPointToPoint(const PointToPointElement& element);
  void setPrescribedMotion(int joint, const PrescribedMotion& motion);

  int bodyIndex(const std::string& name) const;  ///< builder index, -1 if none
  int jointIndex(const std::string& name) const;
  int bodyCount() const { return static_cast<int>(bodies_.size()); }

  /// Checks the topology (every body reached from ground by exactly one
  /// inboard joint, no cycles) and builds the model.
  Model build() const;
  /// Whether build() keeps only the in-plane rows of loop joints that the
  /// tree holds in a plane (Model_PlanarLoops.hpp; default true).
  void setPlanarLoopRows(bool reduce) { planar_loop_rows_ = reduce; }

private:
  std::vector<Body> bodies_;
  Joint checkedJoint(const Joint& joint, const Vec3& axis) const;
  /// build()'s steps: each body's one inboard joint (connected to ground,
  /// no cycle); the depth-first order from ground; the model's joint tree in
  /// that order; its constant geometry; the joint loads' sizes; the body
  /// loads, point-to-point elements and loop joints renumbered.
  std::vector<int> inboardJoints() const;
  std::vector<int> depthFirstOrder() const;
  void formTree(Model& m, const std::vector<int>& order, const std::vector<int>& inboard,
                const std::vector<int>& newIndex) const;
  static void formConstantGeometry(Model& m);
  static void checkJointLoads(const Model& m);
  void addElements(Model& m, const std::vector<int>& newIndex) const;
  static void formPlanarLoops(Model& m);  // Model_PlanarLoops.cpp
  bool planar_loop_rows_ = true;
  std::vector<Joint> joints_, loop_joints_;
  std::vector<JointLoad> joint_loads_;
  std::vector<BodyLoad> body_loads_;
  std::vector<PointToPointElement> p2p_;
  std::vector<PrescribedMotion> prescribed_;
  Vec3 gravity_ = Vec3::Zero();
  /// name -> builder index; joint names of both kinds share one map (loop
  /// joints as -2 - index), so duplicate checks stay O(1) on large decks
  std::unordered_map<std::string, int> body_index_, joint_index_;
};

/// Throws std::invalid_argument unless the central inertia is symmetric,
/// positive definite and its principal moments satisfy the triangle inequality.
void checkMassProperties(const Body& body);

}  // namespace catena::model
