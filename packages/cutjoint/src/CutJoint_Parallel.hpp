#pragma once
/// \file CutJoint_Parallel.hpp
/// The MPI session of a Catena run, and the distribution of subchains over
/// ranks, without MPI or Tpetra in the header.
#include <memory>
#include <string>
#include <vector>

#include "Dynamics_HybridExchange.hpp"
#include "Model_CutSet.hpp"

namespace Teuchos {
template <class T>
class RCP;
template <class Ordinal>
class Comm;
}  // namespace Teuchos

namespace catena::cutjoint {

struct Distribution;

/// What mpiExchange() carries besides the gathered results.
struct ExchangeOptions {
  bool pointToPoint = true;    ///< the point-to-point messages (false: a replicated evaluation forms every base itself)
  bool parallelPrefix = true;  ///< the parallel prefix of the parents' states (HybridExchange::sendPrefix)
};

/// The communicator a Catena simulation runs on, and the collectives it
/// needs. Every MPI call in Catena goes through one of these.
class ParallelSession {
public:
  /// For a program that Catena owns (the driver, the benchmarks): starts MPI
  /// and Kokkos for the process's lifetime, as Tpetra::ScopeGuard, and runs
  /// on MPI_COMM_WORLD.
  ParallelSession(int* argc, char*** argv);
  /// For an application that owns MPI: runs on `comm` (an MPI or serial
  /// Teuchos communicator; a sub-communicator is fine) and starts nothing.
  /// MPI must be running where `comm` has several ranks.
  explicit ParallelSession(const Teuchos::RCP<const Teuchos::Comm<int>>& comm);
  ~ParallelSession();
  ParallelSession(const ParallelSession&) = delete;
  ParallelSession& operator=(const ParallelSession&) = delete;
  int rank() const;
  int size() const;
  /// The communicator (for Tpetra objects built on the same ranks).
  const Teuchos::RCP<const Teuchos::Comm<int>>& comm() const;
  /// Sums x over all ranks, in place; every rank gets the same bits.
  void sum(std::vector<double>& x) const;
  /// Rank 0's string on every rank.
  std::string broadcast(const std::string& s) const;
  /// Rank 0's x on every rank (every rank's x must have rank 0's size).
  void broadcast(std::vector<double>& x) const;
  /// The largest value over all ranks (e.g. an error flag).
  int max(int value) const;
  double max(double value) const;
  /// Every rank's `mine`, concatenated in rank order, into rank 0's `all`
  /// (MPI_Gatherv; the sizes may change from call to call); collective.
  void gatherToRoot(const std::vector<double>& mine, std::vector<double>& all) const;
  /// A barrier in which the waiting ranks sleep (100 us at a time) instead
  /// of polling: while one rank times something alone, the others then
  /// leave the machine quiet (MPI's busy polling slows the other core).
  void quietBarrier() const;
  /// For a program that owns the process (the first constructor): after an
  /// exception, whether every rank has one too, known within `seconds` on a
  /// communicator of its own (a rank that failed alone must not wait in a
  /// collective the others will never join). Collective in intent: every
  /// rank that fails calls it.
  bool allRanksFail(double seconds) const;
  /// MPI_Abort on every rank of the session (never returns).
  [[noreturn]] void abort(int code) const;

  /// HybridDynamics' exchange over the session's ranks (mpiExchange()), or
  /// none on one rank; collective.
  std::shared_ptr<dynamics::HybridExchange> exchange(const model::CutSet& cuts, const Distribution& dist,
                                                     const ExchangeOptions& options = {}) const;

  struct Impl;  ///< the communicator and its raw MPI handle (CutJoint_Parallel.cpp)
  const Impl& impl() const { return *impl_; }

private:
  std::unique_ptr<Impl> impl_;
};

/// HybridDynamics' exchange over the session's ranks, implemented with MPI
/// on the session's communicator (collective: every rank calls it; it keeps
/// that communicator, which must stay valid while it is used).
/// - gather(): MPI_Iallgatherv of one packet per rank, the sizes gathered
///   on the first call and kept (a packet must keep its size);
/// - the point-to-point messages: MPI_Isend on communicators of their own
///   (duplicated here), a parent's state tagged with the distal subchain,
///   a cut joint's state and the parent's share of its qdd with the cut
///   (2c and 2c + 1), a body's state with the body, the prefix's partial
///   states with round * cuts + cut.
/// Every wait (a receive, a send buffer's reuse, the gather) polls MPI for
/// kSpinMicroseconds and then sleeps between polls, so that a rank waiting
/// long (more ranks than cores, a busy machine) leaves its core to the
/// ranks with work instead of spinning.
/// \param ownerOfSubchain the rank of every subchain.
std::shared_ptr<dynamics::HybridExchange> mpiExchange(const ParallelSession& session, const model::CutSet& cuts,
                                                      const std::vector<int>& ownerOfSubchain,
                                                      const ExchangeOptions& options = {});
constexpr int kSpinMicroseconds = 300;

/// Which rank sweeps which subchain: contiguous runs of subchains with
/// balanced body counts; a cut's rows belong to its distal subchain's rank.
struct Distribution {
  std::vector<int> ownerOfSubchain;
  std::vector<int> ownerOfCut;
  std::vector<int> owned;  ///< subchains of this rank
};
Distribution distribute(const model::CutSet& cuts, int ranks, int rank);

}  // namespace catena::cutjoint
