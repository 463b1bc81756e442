#pragma once
/// \file Dynamics_StatePartition.hpp
/// The share of the state x = [q; v] that one process integrates: the
/// coordinates and speeds of a set of bodies' joints, kept as [q share;
/// v share] in model order, and its copies to and from the model's layout.
#include <vector>

#include "Model_Model.hpp"

namespace catena::dynamics {

class StatePartition {
public:
  /// Every body: the share is the whole state, in the model's layout.
  explicit StatePartition(const model::Model& m);
  /// The joints of `bodies` (any order; each at most once).
  StatePartition(const model::Model& m, std::vector<int> bodies);

  const std::vector<int>& bodies() const { return bodies_; }  ///< ascending
  bool whole() const { return whole_; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  int size() const { return nq_ + nv_; }
  /// Where body bodies()[i]'s coordinates and speeds sit in the share.
  int qAdr(int i) const { return qAdr_[i]; }
  int vAdr(int i) const { return nq_ + vAdr_[i]; }

  /// The share's entries of model-layout q and v into x (size()).
  void gather(const double* q, const double* v, double* x) const;
  /// x into the share's entries of model-layout q and v; others untouched.
  void scatter(const double* x, double* q, double* v) const;
  /// The share's entries of a model-layout speed vector (nv: qdd, forces)
  /// into out (nv()), and back.
  void gatherSpeeds(const double* modelSpeeds, double* out) const;
  void scatterSpeeds(const double* speeds, double* modelSpeeds) const;

private:
  /// contiguous runs of model entries: [model start, share start, length)
  struct Run {
    int model, share, n;
  };
  static void addRun(std::vector<Run>& runs, int model, int share, int n);
  std::vector<int> bodies_, qAdr_, vAdr_;
  std::vector<Run> qRuns_, vRuns_;
  int nq_ = 0, nv_ = 0;
  bool whole_ = false;
};

}  // namespace catena::dynamics
