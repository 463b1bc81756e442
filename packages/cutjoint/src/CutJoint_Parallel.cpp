#include "CutJoint_Parallel.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <thread>

#include <optional>

#include <Teuchos_CommHelpers.hpp>
#include <Teuchos_DefaultMpiComm.hpp>
#include <Tpetra_Core.hpp>

namespace catena::cutjoint {

struct ParallelSession::Impl {
  std::optional<Tpetra::ScopeGuard> guard;  ///< only where the session started MPI and Kokkos
  Teuchos::RCP<const Teuchos::Comm<int>> comm;
  MPI_Comm raw = MPI_COMM_SELF;  ///< comm's MPI communicator (MPI_COMM_SELF for a serial one)
  MPI_Comm failures = MPI_COMM_NULL;  ///< a duplicate for allRanksFail() (a session that owns the process)
  ~Impl()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (failures != MPI_COMM_NULL && !finalized) MPI_Comm_free(&failures);
  }

  void adopt(Teuchos::RCP<const Teuchos::Comm<int>> c)
  {
    if (c.is_null()) throw std::invalid_argument("catena: the communicator is null");
    comm = std::move(c);
    if (auto mpi = Teuchos::rcp_dynamic_cast<const Teuchos::MpiComm<int>>(comm); !mpi.is_null())
      raw = *mpi->getRawMpiComm();
    else if (comm->getSize() > 1)
      throw std::invalid_argument("catena: a communicator of several ranks must be a Teuchos::MpiComm");
  }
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
  // a rank waiting for a message yields its core: with more ranks than
  // cores (the tests' 3 and 4 ranks on 2 cores) spinning ranks starve the
  // ones with work
  ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", /*overwrite=*/0);
  return 0;
}

}  // namespace

ParallelSession::ParallelSession(int* argc, char*** argv) : impl_(std::make_unique<Impl>())
{
  raiseEagerLimit();
  impl_->guard.emplace(argc, argv);
  impl_->adopt(Tpetra::getDefaultComm());
  if (impl_->comm->getSize() > 1) MPI_Comm_dup(impl_->raw, &impl_->failures);
}

ParallelSession::ParallelSession(const Teuchos::RCP<const Teuchos::Comm<int>>& comm) : impl_(std::make_unique<Impl>())
{
  impl_->adopt(comm);
}

ParallelSession::~ParallelSession() = default;
const Teuchos::RCP<const Teuchos::Comm<int>>& ParallelSession::comm() const { return impl_->comm; }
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

void ParallelSession::broadcast(std::vector<double>& x) const
{
  if (size() > 1 && !x.empty()) Teuchos::broadcast(*impl_->comm, 0, static_cast<int>(x.size()), x.data());
}

int ParallelSession::max(int value) const
{
  int out = value;
  Teuchos::reduceAll(*impl_->comm, Teuchos::REDUCE_MAX, value, Teuchos::outArg(out));
  return out;
}

double ParallelSession::max(double value) const
{
  double out = value;
  if (size() > 1) MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, impl_->raw);
  return out;
}

void ParallelSession::gatherToRoot(const std::vector<double>& mine, std::vector<double>& all) const
{
  if (size() == 1) {
    all = mine;
    return;
  }
  const int n = static_cast<int>(mine.size()), root = rank() == 0;
  std::vector<int> counts(root ? size() : 0), displs(root ? size() : 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, impl_->raw);
  if (root) {
    for (int r = 1; r < size(); ++r) displs[r] = displs[r - 1] + counts[r - 1];
    all.resize(displs.back() + counts.back());
  }
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, impl_->raw);
}

bool ParallelSession::allRanksFail(double seconds) const
{
  if (size() == 1) return true;
  if (impl_->failures == MPI_COMM_NULL) return false;
  MPI_Request request;
  MPI_Ibarrier(impl_->failures, &request);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return true;
    if (std::chrono::steady_clock::now() > end) return false;  // the request is left: MPI_Abort follows
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void ParallelSession::abort(int code) const
{
  MPI_Abort(impl_->raw, code);
  std::_Exit(code);  // MPI_Abort does not return; should it, leave anyway
}

void ParallelSession::quietBarrier() const
{
  if (size() == 1) return;
  MPI_Request request;
  MPI_Ibarrier(impl_->raw, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

dynamics::HybridDynamics::ProcessExchange ParallelSession::exchanger() const
{
  if (size() == 1) return {};
  return allGatherExchange(*this);
}

dynamics::HybridDynamics::BaseLink ParallelSession::baseLink(const model::CutSet& cuts, const Distribution& dist,
                                                            bool distributeState) const
{
  if (size() == 1) return {};
  dynamics::HybridDynamics::BaseLink link = cutjoint::baseLink(*this, cuts, dist.ownerOfSubchain);
  link.distributedState = distributeState;
  return link;
}

dynamics::HybridDynamics::ProcessExchange allGatherExchange(const ParallelSession& session)
{
  const MPI_Comm comm = session.impl().raw;
  struct Layout {
    std::vector<int> counts, displs;
    int total = 0;
  };
  auto layout = std::make_shared<Layout>();
  return [layout, comm](const std::vector<double>& mine, std::vector<double>& all) {
    Layout& l = *layout;
    int size = 0, rank = 0;
    MPI_Comm_size(comm, &size);
    MPI_Comm_rank(comm, &rank);
    const int n = static_cast<int>(mine.size());
    if (l.counts.empty()) {
      l.counts.resize(size);
      l.displs.assign(size, 0);
      MPI_Allgather(&n, 1, MPI_INT, l.counts.data(), 1, MPI_INT, comm);
      for (int r = 1; r < size; ++r) l.displs[r] = l.displs[r - 1] + l.counts[r - 1];
      l.total = l.displs[size - 1] + l.counts[size - 1];
    }
    if (n != l.counts[rank]) throw std::logic_error("allGatherExchange: a packet changed its size");
    all.resize(l.total);
    MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), l.counts.data(), l.displs.data(), MPI_DOUBLE,
                   comm);
  };
}

namespace {

/// Messages of n doubles on a communicator of their own, one buffer per
/// tag: a buffer is reused only once its last send has completed.
class Channel {
public:
  Channel(MPI_Comm parent, int n, int tags)
      : n_(n), out_(static_cast<std::size_t>(n) * tags), pending_(tags, MPI_REQUEST_NULL)
  {
    MPI_Comm_dup(parent, &comm_);
  }
  ~Channel()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) return;
    for (MPI_Request& r : pending_)
      if (r != MPI_REQUEST_NULL) MPI_Wait(&r, MPI_STATUS_IGNORE);
    MPI_Comm_free(&comm_);
  }
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  void send(int to, int tag, const double* x)
  {
    MPI_Request& r = pending_.at(tag);
    if (r != MPI_REQUEST_NULL) MPI_Wait(&r, MPI_STATUS_IGNORE);
    double* buffer = out_.data() + static_cast<std::size_t>(n_) * tag;
    std::copy(x, x + n_, buffer);
    MPI_Isend(buffer, n_, MPI_DOUBLE, to, tag, comm_, &r);
  }
  void receive(int from, int tag, double* x) { MPI_Recv(x, n_, MPI_DOUBLE, from, tag, comm_, MPI_STATUS_IGNORE); }

private:
  int n_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::vector<double> out_;
  std::vector<MPI_Request> pending_;
};

/// Messages of n doubles on a communicator of their own for sparse tags
/// (the parallel prefix's: round * cuts + cut): a buffer per tag used, made
/// on its first send and reused once its last send has completed.
class SparseChannel {
public:
  SparseChannel(MPI_Comm parent, int n) : n_(n) { MPI_Comm_dup(parent, &comm_); }
  ~SparseChannel()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) return;
    for (auto& [tag, slot] : slots_)
      if (slot.request != MPI_REQUEST_NULL) MPI_Wait(&slot.request, MPI_STATUS_IGNORE);
    MPI_Comm_free(&comm_);
  }
  SparseChannel(const SparseChannel&) = delete;
  SparseChannel& operator=(const SparseChannel&) = delete;

  void send(int to, int tag, const double* x)
  {
    Slot& slot = slots_[tag];
    if (slot.request != MPI_REQUEST_NULL) MPI_Wait(&slot.request, MPI_STATUS_IGNORE);
    slot.buffer.assign(x, x + n_);
    MPI_Isend(slot.buffer.data(), n_, MPI_DOUBLE, to, tag, comm_, &slot.request);
  }
  void receive(int from, int tag, double* x) { MPI_Recv(x, n_, MPI_DOUBLE, from, tag, comm_, MPI_STATUS_IGNORE); }

private:
  struct Slot {
    std::vector<double> buffer;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  int n_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::map<int, Slot> slots_;
};

}  // namespace

dynamics::HybridDynamics::BaseLink baseLink(const ParallelSession& session, const model::CutSet& cuts,
                                            const std::vector<int>& ownerOfSubchain)
{
  const MPI_Comm comm = session.impl().raw;
  using Link = dynamics::HybridDynamics::BaseLink;
  const int ns = static_cast<int>(cuts.subchains().size()), nc = static_cast<int>(cuts.cuts().size());
  int nbody = 0;
  for (const model::Subchain& s : cuts.subchains()) nbody += static_cast<int>(s.bodies.size());
  struct Channels {
    Channel states, cutStates, bodyStates;
    SparseChannel prefix;
    std::vector<int> owner, source;     ///< per subchain: its rank, and that of its proximal subchain
    std::vector<int> proximal, distal;  ///< per cut: the ranks of its subchains (-1: ground)
    std::vector<int> ownerOfBody;
    Channels(MPI_Comm comm, int ns, int nc, int nb)
        : states(comm, Link::kStateSize, ns), cutStates(comm, Link::kCutStateSize, 2 * nc),
          bodyStates(comm, Link::kStateSize, nb), prefix(comm, Link::kStateSize)
    {
    }
  };
  auto ch = std::make_shared<Channels>(comm, ns, std::max(nc, 1), std::max(nbody, 1));
  for (int b = 0; b < nbody; ++b) ch->ownerOfBody.push_back(ownerOfSubchain.at(cuts.subchainOf(b)));
  ch->owner = ownerOfSubchain;
  ch->source.assign(ns, -1);
  for (int s = 0; s < ns; ++s) {
    const int base = cuts.subchains()[s].baseCut;
    if (base >= 0 && cuts.cuts()[base].proximal >= 0) ch->source[s] = ownerOfSubchain.at(cuts.cuts()[base].proximal);
  }
  for (const model::CutJoint& c : cuts.cuts()) {
    ch->proximal.push_back(c.proximal >= 0 ? ownerOfSubchain.at(c.proximal) : -1);
    ch->distal.push_back(ownerOfSubchain.at(c.distal));
  }
  Link link;
  link.ownerOfSubchain = ownerOfSubchain;
  link.send = [ch](int to, const double* state) { ch->states.send(ch->owner.at(to), to, state); };
  link.receive = [ch](int s, double* state) { ch->states.receive(ch->source.at(s), s, state); };
  // a share is shorter than a cut state: it goes in a cut state's buffer
  link.sendCutState = [ch](int c, const double* state) { ch->cutStates.send(ch->proximal.at(c), 2 * c, state); };
  link.receiveCutState = [ch](int c, double* state) { ch->cutStates.receive(ch->distal.at(c), 2 * c, state); };
  link.sendShare = [ch](int c, const double* share) {
    double padded[Link::kCutStateSize] = {};
    std::copy(share, share + Link::kShareSize, padded);
    ch->cutStates.send(ch->distal.at(c), 2 * c + 1, padded);
  };
  link.receiveShare = [ch](int c, double* share) {
    double padded[Link::kCutStateSize];
    ch->cutStates.receive(ch->proximal.at(c), 2 * c + 1, padded);
    std::copy(padded, padded + Link::kShareSize, share);
  };
  // the parallel prefix: round r's partial state for cut c goes to the rank
  // of c's proximal subchain, tagged r * cuts + c
  link.sendPrefix = [ch, nc](int round, int c, const double* state) {
    ch->prefix.send(ch->proximal.at(c), round * nc + c, state);
  };
  link.receivePrefix = [ch, nc](int round, int c, int from, double* state) {
    ch->prefix.receive(ch->proximal.at(from), round * nc + c, state);
  };
  link.sendBodyState = [ch](int to, int body, const double* state) { ch->bodyStates.send(ch->owner.at(to), body, state); };
  link.receiveBodyState = [ch](int body, double* state) { ch->bodyStates.receive(ch->ownerOfBody.at(body), body, state); };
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
