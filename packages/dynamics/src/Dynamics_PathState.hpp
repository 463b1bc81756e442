#pragma once
/// \file Dynamics_PathState.hpp
/// One body's world pose and twist straight from the coordinates of the
/// joints on its path from the ground, without its ancestors' kinematics:
/// what a process needs of a proximal subchain it does not sweep (the parent
/// of its own subchain's cut joint), in a fraction of the time their poses
/// and twists take. The pose is a product of rigid transforms and the twist
/// a sum of relative twists, both associative: the path is split into eight
/// runs composed in SIMD lanes, then chained (speed only; the equations in
/// docs/hybrid.md, "Path states"; bench/README.md, "Two ranks vs one").
#include <vector>

#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

class BodyPathState {
public:
  /// \param from an ancestor of `body` whose world state compute() finds in
  ///   its kin (the path then starts below it), or -1: the ground
  BodyPathState(const Model& m, int body, int from = -1);
  int body() const { return body_; }
  int from() const { return from_; }
  /// kin.R, o, com and V of body() at (q, v), from kin's state of from();
  /// nothing else of kin is read or written, and of q and v only the
  /// coordinates and speeds of the path's joints are read.
  void compute(const double* q, const double* v, BodyKinematics& kin);
  /// The same with the revolute joints' sines and cosines of q taken from
  /// `formed` (formJointSines(), Dynamics_Recursive.hpp) where it has every
  /// joint of the path (spatial::sinCos gives an angle the same bits
  /// wherever it sits in a batch: so do both ways), else formed here.
  void compute(const double* q, const double* v, BodyKinematics& kin, const SubchainData& formed);

  static constexpr int kLanes = 8;

private:
  template <bool kAllRevolute>
  void scan(BodyKinematics& kin);

  const Model& model_;
  int body_, from_;
  std::vector<int> path_;  ///< first below from_ first
  int steps_ = 0;          ///< path bodies per lane (the last lanes padded with identities)
  bool allRevolute_ = true;
  /// per step, lane-interleaved: the joints' tree poses (R by rows, p), constant
  std::vector<double> treeR_, treeP_;
  /// per call: the revolute joints' cosines, sines and rates (lane-interleaved),
  /// or every joint's relative pose and twist in the parent's frame (R by
  /// rows, p, w, v) where the path has other joints
  std::vector<double> angle_, sin_, cos_, c_, s_, rate_, local_;
  /// each path joint's place in the subchain data last given to compute()
  /// (empty: not every joint is there), and which data that was
  std::vector<int> placeIn_;
  const SubchainData* placesOf_ = nullptr;
  /// the lanes from the path's sines, cosines and rates
  void fillRevoluteLanes(const double* v);
};

/// A body's world state from that of a frame F and its state relative to F,
/// each as BodyKinematics::kStateSize doubles (R, o, com, V): `outer` is F's
/// body's world state, `inner` the body's state in F's frame with F at rest
/// at the identity (what BodyPathState gives from such a state of F):
///     R = R_F R',  o = o_F + R_F o',  com = o_F + R_F com',
///     w = w_F + R_F w',  v = v_F + w_F x (com - com_F) + R_F v'.
/// Associative in exact arithmetic: the parents' states along a cut tree are
/// then a parallel prefix of such relative states (Dynamics_Hybrid.hpp, the
/// link's prefix). `out` may be `inner` or `outer`.
void composeBodyStates(const double* outer, const double* inner, double* out);

}  // namespace catena::dynamics
