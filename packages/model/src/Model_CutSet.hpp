#pragma once
/// \file Model_CutSet.hpp
/// Cutting a tree into subchains (paper section II, Fig. 1): which joints are
/// cut, which bodies each subchain sweeps, and how the cut joints' constraint
/// rows are numbered in Gamma F_c = Psi (eq. 35).
///
/// Loop-closing joints (Model::loopJoints()) are cut joints in every cut set:
/// they follow the tree cuts in the numbering and touch the subchains of both
/// their bodies (Subchain::loopCuts).
///
/// Cutting joint c turns its child body into the floating base of a new
/// subchain (6-DOF P, eq. 31); the joint's own speeds become redundant and are
/// eliminated with chi (eqs. 32-33), leaving 6 - nu constraint load measure
/// numbers. A cut may sit below any body of a subchain, not only a terminal
/// one, so branched trees can be cut anywhere. Cutting nothing is the
/// sequential O(n) method; cutting every joint is the full descriptor method.
#include <string>
#include <vector>

#include "Model_Model.hpp"

namespace catena::model {

/// A cut joint: a tree joint cut to split the tree, or a loop-closing joint.
struct CutJoint {
  int joint = -1;       ///< model joint index (= its child body, the distal subchain's base); -1 for a loop joint
  int loop = -1;        ///< index in Model::loopJoints() of a loop-closing joint, else -1
  int child = -1;       ///< the child body (for a tree cut: the distal subchain's base)
  int parentBody = -1;  ///< the joint's parent body, -1 for ground
  int distal = -1;      ///< subchain holding the child (for a tree cut: whose floating base it is)
  int proximal = -1;    ///< subchain holding the parent body, -1 for ground
  int rows = 0;         ///< 6 - nu constraint load measure numbers (eq. 32)
  int rowAdr = 0;       ///< first row of this cut in Gamma
  std::string name;     ///< the joint's name, for messages
  bool isLoop() const { return loop >= 0; }
};

class CutSet {
public:
  /// No cuts: each tree on ground is one subchain (the sequential O(n) method).
  static CutSet none(const Model& m);
  /// Every joint cut: one body per subchain (the full descriptor method).
  static CutSet all(const Model& m);
  /// The named joints (model indices) cut. Throws std::invalid_argument for a
  /// joint with specified motion, or an index out of range.
  static CutSet joints(const Model& m, std::vector<int> cut);
  /// About `subchains` subchains of balanced work, chosen by a greedy
  /// tip-to-base sweep of subtree work with a bisected goal. A subchain with
  /// distal cuts pays `handleCost` extra per body for its handle
  /// coefficients; when each subchain has an MPI rank of its own, the rank of
  /// a floating-base subchain also forms the state of its base's parent from
  /// the coordinates of that parent's path, at `poseCost` per body on it
  /// (both relative to a body's sweep; bench/README.md, "Two ranks vs one").
  /// The costlier subchains get fewer bodies.
  static CutSet balanced(const Model& m, int subchains, double handleCost = kHandleCost, double poseCost = 0.0);
  /// Against a sweep of about 88 ns per body in quiet minutes, the handle
  /// pass (riding in the triangularization) costs about 15 ns per body on
  /// its path (bench/results/hybrid-ranks-phases-0839.csv) and the path
  /// state 5.5 ns per body (bench/results/recursion-passes.csv, "tip
  /// state"), which is what a pose costs where every rank holds the whole
  /// state; with it distributed, the proximal rank forms that state and the
  /// distal one waits for it, and decks apply no pose cost.
  static constexpr double kHandleCost = 0.15, kPoseCost = 0.06;

  const std::vector<Subchain>& subchains() const { return subchains_; }
  const std::vector<CutJoint>& cuts() const { return cuts_; }
  int subchainOf(int body) const { return subchain_of_[body]; }
  /// Index in cuts() of the cut at joint k, -1 if joint k is not cut.
  int cutAt(int joint) const { return cut_at_[joint]; }
  /// Index in cuts() of loop-closing joint l.
  int loopCutAt(int loop) const { return loop_cut_at_[loop]; }
  bool hasLoops() const { return !loop_cut_at_.empty(); }
  int rowCount() const { return rows_; }  ///< rows of Gamma

  /// Renumbers the cut joints by reverse Cuthill-McKee on the graph of
  /// Gamma's blocks (cuts that share a subchain couple), to keep Gamma's
  /// bandwidth small (paper section III.C).
  void orderReverseCuthillMcKee();
  /// Half-bandwidth of Gamma in rows, for the current numbering.
  int bandwidth() const;
  /// Nonzero 6x6-or-smaller blocks of Gamma (couplings counted both ways).
  int blockCount() const;
  /// For each cut, the cuts its row block couples with (itself included),
  /// sorted: those sharing a subchain with it (eq. 34).
  std::vector<std::vector<int>> couplings() const;

private:
  void build(const Model& m, const std::vector<bool>& isCut);
  void numberRows();
  std::vector<Subchain> subchains_;
  std::vector<CutJoint> cuts_;
  std::vector<int> subchain_of_, cut_at_, loop_cut_at_;
  int rows_ = 0;
};

}  // namespace catena::model
