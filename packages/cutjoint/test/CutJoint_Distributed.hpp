#pragma once
/// \file CutJoint_Distributed.hpp
/// The cut-joint tests' distribution of a cut set over the ranks of the
/// default communicator: subchains dealt in order, each cut owned by its
/// distal subchain's rank, and the MPI exchange between them.
#include <memory>
#include <vector>

#include <Tpetra_Core.hpp>

#include "CutJoint_Parallel.hpp"
#include "Model_CutSet.hpp"

namespace catena::test {

struct Distributed {
  std::vector<int> owned;     // subchains of this rank
  std::vector<int> cutOwner;  // rank of each cut
  std::shared_ptr<dynamics::HybridExchange> exchange;  // none on one rank
  std::shared_ptr<dynamics::HybridExchange> hopByHop;  // the same without the parallel prefix
};

inline Distributed distribute(const model::CutSet& cuts)
{
  auto comm = Tpetra::getDefaultComm();
  const int P = comm->getSize(), rank = comm->getRank();
  const int ns = static_cast<int>(cuts.subchains().size());
  Distributed d;
  std::vector<int> ownerOf(ns);
  for (int s = 0; s < ns; ++s) {
    ownerOf[s] = static_cast<int>(static_cast<long>(s) * P / ns);
    if (ownerOf[s] == rank) d.owned.push_back(s);
  }
  for (const auto& c : cuts.cuts()) d.cutOwner.push_back(ownerOf[c.distal]);
  if (P > 1) {
    const cutjoint::ParallelSession session(comm);
    d.exchange = cutjoint::mpiExchange(session, cuts, ownerOf);
    cutjoint::ExchangeOptions noPrefix;
    noPrefix.parallelPrefix = false;
    d.hopByHop = cutjoint::mpiExchange(session, cuts, ownerOf, noPrefix);
  }
  return d;
}

}  // namespace catena::test
