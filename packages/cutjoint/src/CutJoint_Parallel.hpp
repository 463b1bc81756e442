#pragma once
/// \file CutJoint_Parallel.hpp
/// The MPI session of a Catena run, and the distribution of subchains over
/// ranks, without MPI or Tpetra in the header.
#include <memory>
#include <string>
#include <vector>

#include "Dynamics_Hybrid.hpp"

namespace catena::cutjoint {

struct Distribution;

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
  /// A barrier in which the waiting ranks sleep (100 us at a time) instead
  /// of polling: while one rank times something alone, the others then
  /// leave the machine quiet (MPI's busy polling slows the other core).
  void quietBarrier() const;
  /// HybridDynamics' exchange of packets over all ranks (none on one rank).
  dynamics::HybridDynamics::ProcessExchange exchanger() const;
  /// HybridDynamics' link for floating bases' parent states (none on one
  /// rank); collective.
  dynamics::HybridDynamics::BaseLink baseLink(const model::CutSet& cuts, const Distribution& dist) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// An MPI_Allgatherv over MPI_COMM_WORLD of one packet per rank (MPI must be
/// running). The packet sizes are gathered on the first call and kept: each
/// rank's packet must keep its size from call to call.
dynamics::HybridDynamics::ProcessExchange worldExchange();

/// HybridDynamics' link for floating bases' parent states over
/// MPI_COMM_WORLD (MPI must be running; collective: every rank calls it):
/// each state goes by MPI_Isend from the rank of the cut's proximal subchain
/// to that of its distal one, on a communicator of its own, tagged with the
/// distal subchain. \param ownerOfSubchain the rank of every subchain.
dynamics::HybridDynamics::BaseLink baseLink(const model::CutSet& cuts, const std::vector<int>& ownerOfSubchain);

/// Which rank sweeps which subchain: contiguous runs of subchains with
/// balanced body counts; a cut's rows belong to its distal subchain's rank.
struct Distribution {
  std::vector<int> ownerOfSubchain;
  std::vector<int> ownerOfCut;
  std::vector<int> owned;  ///< subchains of this rank
};
Distribution distribute(const model::CutSet& cuts, int ranks, int rank);

}  // namespace catena::cutjoint
