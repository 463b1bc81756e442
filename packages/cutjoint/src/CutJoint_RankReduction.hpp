#pragma once
/// \file CutJoint_RankReduction.hpp
/// Gamma F_c = Psi solved directly by block elimination over the ranks, for
/// cut sets without loops whose cut joints between ranks join rank r to
/// rank r + 1 only (a chain dealt out in contiguous runs, as
/// cutjoint::distribute does; bench/README.md, "Scale-out").
///
/// Each rank's subchains contribute Gamma's blocks of the cuts they touch,
/// an element matrix: the cuts it touches alone are eliminated on the rank,
/// leaving one on its interface, the cuts it shares with rank r - 1 and
/// r + 1. Pairs of neighbouring elements are then merged up a binary tree
/// of ranks (stride 1, 2, 4, ...), the cut they share eliminated by a
/// Cholesky factorization of its summed diagonal block; the cut loads come
/// back down the same tree. 2 ceil(log2 P) messages of at most 158 doubles on
/// the critical path and O(1) blocks of work per level, where summing the
/// whole Gamma on every rank (MPI_Allreduce) and factoring it there costs
/// O(P) in bytes and in work. Gamma of a cut set without loops is positive
/// definite; a non-positive pivot throws.
#include <memory>
#include <vector>

#include "Dynamics_CutSystem.hpp"
#include "Model_CutSet.hpp"

namespace Teuchos {
template <class T>
class RCP;
template <class Ordinal>
class Comm;
}  // namespace Teuchos

namespace catena::cutjoint::detail {

class RankReduction {
public:
  /// Collective (one MPI_Allgather of the cuts each rank touches, from
  /// `values`' pattern). Null where the reduction does not apply: one rank,
  /// loops, or cuts between ranks other than neighbours in rank order.
  static std::unique_ptr<RankReduction> plan(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                             const Teuchos::RCP<const Teuchos::Comm<int>>& comm);
  ~RankReduction();
  /// Collective: the rows of lambda of the cuts this rank touches (the
  /// others are left as they are). \pre values has plan()'s pattern.
  void solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values, std::vector<double>& lambda);

  struct Impl;

private:
  explicit RankReduction(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace catena::cutjoint::detail
