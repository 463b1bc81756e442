#pragma once
/// \file CutJoint_Gather.hpp
/// One instant of a run whose ranks each hold a share of the state
/// (HybridDynamics with a distributed state), gathered on rank 0: for
/// output (`catena run` writes one HDF5 file from it) or for an
/// application that embeds Catena.
#include <vector>

#include "CutJoint_Parallel.hpp"

namespace catena::cutjoint {

/// Model-layout arrays of one instant: on each rank, its share's entries
/// (the others are not read); after gather(), all of them on rank 0.
struct SharedInstant {
  std::vector<double> q, v, qdd, drive, lambda;
};

/// Collective: rank 0's `x` gets every rank's share of q, v, qdd and the
/// driving forces (the joints of `ownedBodies`) and the F_c rows of its
/// `ownedRowCuts` (cut ids of `cuts`). On one rank it does nothing.
void gatherShares(const ParallelSession& session, const model::Model& m, const model::CutSet& cuts,
                  const std::vector<int>& ownedBodies, const std::vector<int>& ownedRowCuts, SharedInstant& x);

}  // namespace catena::cutjoint
