#include "CutJoint_Parallel.hpp"

#include <mpi.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <thread>

#include <Teuchos_CommHelpers.hpp>
#include <Tpetra_Core.hpp>

namespace catena::cutjoint {

struct ParallelSession::Impl {
  Tpetra::ScopeGuard guard;
  Teuchos::RCP<const Teuchos::Comm<int>> comm;
  Impl(int* argc, char*** argv) : guard(argc, argv), comm(Tpetra::getDefaultComm()) {}
};

namespace {

/// Open MPI sends shared-memory messages up to 4 KB eagerly and larger ones by
/// rendezvous, which cost 6-7 us more per exchange on the benchmark machine;
/// an evaluation's exchange is a few KB to a few tens of KB per rank, so
/// Catena raises the limit to 64 KB unless the user has set it (before
/// MPI_Init, which reads it). bench/README.md, "Two ranks vs one".
int raiseEagerLimit()
{
  ::setenv("OMPI_MCA_btl_vader_eager_limit", "65536", /*overwrite=*/0);
  return 0;
}

}  // namespace

ParallelSession::ParallelSession(int* argc, char*** argv)
    : impl_((raiseEagerLimit(), std::make_unique<Impl>(argc, argv))) {}
ParallelSession::~ParallelSession() = default;
int ParallelSession::rank() const { return impl_->comm->getRank(); }
int ParallelSession::size() const { return impl_->comm->getSize(); }

void ParallelSession::sum(std::vector<double>& x) const
{
  if (size() == 1) return;
  const std::vector<double> in = x;
  Teuchos::reduceAll(*impl_->comm, Teuchos::REDUCE_SUM, static_cast<int>(x.size()), in.data(), x.data());
}

std::string ParallelSession::broadcast(const std::string& s) const
{
  int n = static_cast<int>(s.size());
  Teuchos::broadcast(*impl_->comm, 0, &n);
  std::string out = s;
  out.resize(n);
  if (n > 0) Teuchos::broadcast(*impl_->comm, 0, n, &out[0]);
  return out;
}

int ParallelSession::max(int value) const
{
  int out = value;
  Teuchos::reduceAll(*impl_->comm, Teuchos::REDUCE_MAX, value, Teuchos::outArg(out));
  return out;
}

void ParallelSession::quietBarrier() const
{
  if (size() == 1) return;
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

dynamics::HybridDynamics::ProcessExchange ParallelSession::exchanger() const
{
  if (size() == 1) return {};
  return worldExchange();
}

dynamics::HybridDynamics::BaseLink ParallelSession::baseLink(const model::CutSet& cuts,
                                                            const Distribution& dist) const
{
  if (size() == 1) return {};
  return cutjoint::baseLink(cuts, dist.ownerOfSubchain);
}

dynamics::HybridDynamics::ProcessExchange worldExchange()
{
  struct Layout {
    std::vector<int> counts, displs;
    int total = 0;
  };
  auto layout = std::make_shared<Layout>();
  return [layout](const std::vector<double>& mine, std::vector<double>& all) {
    Layout& l = *layout;
    int size = 0, rank = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const int n = static_cast<int>(mine.size());
    if (l.counts.empty()) {
      l.counts.resize(size);
      l.displs.assign(size, 0);
      MPI_Allgather(&n, 1, MPI_INT, l.counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
      for (int r = 1; r < size; ++r) l.displs[r] = l.displs[r - 1] + l.counts[r - 1];
      l.total = l.displs[size - 1] + l.counts[size - 1];
    }
    if (n != l.counts[rank]) throw std::logic_error("worldExchange: a packet changed its size");
    all.resize(l.total);
    MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), l.counts.data(), l.displs.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
  };
}

dynamics::HybridDynamics::BaseLink baseLink(const model::CutSet& cuts, const std::vector<int>& ownerOfSubchain)
{
  constexpr int n = dynamics::HybridDynamics::kBaseStateSize;
  struct Channels {
    MPI_Comm comm = MPI_COMM_NULL;
    std::vector<int> owner, source;  ///< per subchain: its rank, and that of its proximal subchain
    /// per destination subchain: the state in flight and its request (a
    /// buffer is reused only once its last send has completed)
    std::vector<std::array<double, n>> out;
    std::vector<MPI_Request> pending;
    ~Channels()
    {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (finalized) return;
      for (MPI_Request& r : pending)
        if (r != MPI_REQUEST_NULL) MPI_Wait(&r, MPI_STATUS_IGNORE);
      if (comm != MPI_COMM_NULL) MPI_Comm_free(&comm);
    }
  };
  auto ch = std::make_shared<Channels>();
  MPI_Comm_dup(MPI_COMM_WORLD, &ch->comm);
  const int ns = static_cast<int>(cuts.subchains().size());
  ch->owner = ownerOfSubchain;
  ch->source.assign(ns, -1);
  for (int s = 0; s < ns; ++s) {
    const int base = cuts.subchains()[s].baseCut;
    if (base >= 0 && cuts.cuts()[base].proximal >= 0) ch->source[s] = ownerOfSubchain.at(cuts.cuts()[base].proximal);
  }
  ch->out.resize(ns);
  ch->pending.assign(ns, MPI_REQUEST_NULL);
  dynamics::HybridDynamics::BaseLink link;
  link.send = [ch](int to, const double* state) {
    MPI_Request& r = ch->pending.at(to);
    if (r != MPI_REQUEST_NULL) MPI_Wait(&r, MPI_STATUS_IGNORE);
    std::copy(state, state + n, ch->out[to].begin());
    MPI_Isend(ch->out[to].data(), n, MPI_DOUBLE, ch->owner[to], to, ch->comm, &r);
  };
  link.receive = [ch](int s, double* state) {
    MPI_Recv(state, n, MPI_DOUBLE, ch->source.at(s), s, ch->comm, MPI_STATUS_IGNORE);
  };
  return link;
}

Distribution distribute(const model::CutSet& cuts, int ranks, int rank)
{
  const int ns = static_cast<int>(cuts.subchains().size());
  Distribution d;
  d.ownerOfSubchain.resize(ns);
  // contiguous runs of subchains, cut where the running body count passes r/P of the total
  long total = 0;
  for (const auto& s : cuts.subchains()) total += static_cast<long>(s.bodies.size());
  long running = 0;
  for (int s = 0; s < ns; ++s) {
    const long mid = running + static_cast<long>(cuts.subchains()[s].bodies.size()) / 2;
    d.ownerOfSubchain[s] = ns <= ranks ? s : std::min(ranks - 1, static_cast<int>(mid * ranks / std::max(1L, total)));
    running += static_cast<long>(cuts.subchains()[s].bodies.size());
    if (d.ownerOfSubchain[s] == rank) d.owned.push_back(s);
  }
  for (const auto& c : cuts.cuts()) d.ownerOfCut.push_back(d.ownerOfSubchain[c.distal]);
  return d;
}

}  // namespace catena::cutjoint
