#pragma once
/// \file CutJoint_Parallel.hpp
/// The MPI session of a Catena run, and the distribution of subchains over
/// ranks, without MPI or Tpetra in the header.
#include <memory>
#include <string>
#include <vector>

#include "Dynamics_Hybrid.hpp"

namespace catena::cutjoint {

/// Starts MPI (and Kokkos) for the process's lifetime, as Tpetra::ScopeGuard.
class ParallelSession {
public:
  ParallelSession(int* argc, char*** argv);
  ~ParallelSession();
  int rank() const;
  int size() const;
  /// Sums x over all ranks, in place; every rank gets the same bits.
  void sum(std::vector<double>& x) const;
  /// Rank 0's string on every rank.
  std::string broadcast(const std::string& s) const;
  /// The largest value over all ranks (e.g. an error flag).
  int max(int value) const;
  dynamics::HybridDynamics::ProcessSum summer() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Which rank sweeps which subchain: contiguous runs of subchains with
/// balanced body counts; a cut's rows belong to its distal subchain's rank.
struct Distribution {
  std::vector<int> ownerOfSubchain;
  std::vector<int> ownerOfCut;
  std::vector<int> owned;  ///< subchains of this rank
};
Distribution distribute(const model::CutSet& cuts, int ranks, int rank);

}  // namespace catena::cutjoint
