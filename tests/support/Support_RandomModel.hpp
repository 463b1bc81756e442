#pragma once
/// \file Support_RandomModel.hpp
/// Random trees and states for tests that compare formulations.
#include <vector>

#include "Model_Model.hpp"

namespace catena::test {

struct RandomTreeOptions {
  int nbody = 10;
  unsigned seed = 1;
  /// Joint types drawn in turn; empty means every type.
  std::vector<model::JointType> types;
  /// Probability that a body hangs off a random earlier body instead of the previous one.
  double branching = 0.4;
  /// Probability that a body starts a new tree on ground.
  double newRoot = 0.05;
  bool gravity = true;
  /// Add joint springs/dampers, a body load and point-to-point elements.
  bool loads = true;
};

/// A tree with random mass properties, joint frames and joint types.
model::Model randomTree(const RandomTreeOptions& options);

/// The builder of randomTree(), to extend the tree before building it.
model::ModelBuilder randomTreeBuilder(const RandomTreeOptions& options);

/// randomTree(options) with loop-closing joints of the given types between
/// random pairs of bodies (or a body and ground), placed so that every loop
/// is closed exactly at the coordinates q it returns (randomState(tree, seed)).
model::Model randomClosedLoops(const RandomTreeOptions& options, const std::vector<model::JointType>& loopTypes,
                               unsigned seed, std::vector<double>& q);

/// `plain` with specified motion (a polynomial plus a sine per coordinate) on
/// its first `count` joints with scalar coordinates past the first body;
/// their model indices in `specified`.
model::Model withSpecifiedMotion(const model::Model& plain, int count, std::vector<int>& specified);

/// World poses of the body frames (not the computational frames) at q.
std::vector<model::Pose> bodyFramesInWorld(const model::Model& m, const std::vector<double>& q);

/// Random coordinates (unit quaternions) and speeds for the model.
void randomState(const model::Model& m, unsigned seed, std::vector<double>& q,
                 std::vector<double>& v);

/// Largest |a_i - b_i| / max(1, max_j |b_j|): the relative difference used by the comparisons.
double relativeDifference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace catena::test
