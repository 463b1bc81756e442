#include "CutJoint_Parallel.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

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
  // with more ranks on this machine than cores (the tests' 3 and 4 ranks on
  // 2 cores) a rank waiting for a message yields its core, or spinning ranks
  // starve the ones with work; with a core each it spins, since a yield in
  // every poll costs each message microseconds (bench/README.md, "Two ranks
  // vs one")
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const long ranksHere = local ? std::strtol(local, nullptr, 10) : 0;
  const long cores = static_cast<long>(std::thread::hardware_concurrency());
  if (ranksHere <= 0 || cores <= 0 || ranksHere > cores)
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

std::shared_ptr<dynamics::HybridExchange> ParallelSession::exchange(const model::CutSet& cuts, const Distribution& dist,
                                                                   const ExchangeOptions& options) const
{
  if (size() == 1) return nullptr;
  return mpiExchange(*this, cuts, dist.ownerOfSubchain, options);
}

namespace {

/// Completes `r`: MPI_Test in a loop for kSpinMicroseconds (a message of a
/// balanced evaluation arrives within a few), then between naps, so that a
/// rank that waits long leaves its core to the ranks with work (MPI_Wait
/// polls, even with Open MPI's yield-when-idle, which only yields).
void waitQuietly(MPI_Request& r)
{
  int done = 0;
  MPI_Test(&r, &done, MPI_STATUS_IGNORE);
  if (done) return;
  const auto spinEnd = std::chrono::steady_clock::now() + std::chrono::microseconds(kSpinMicroseconds);
  for (int polls = 1;; ++polls) {
    MPI_Test(&r, &done, MPI_STATUS_IGNORE);
    if (done) return;
    if (polls % 32 == 0 && std::chrono::steady_clock::now() > spinEnd) break;
  }
  for (;;) {
    std::this_thread::sleep_for(std::chrono::microseconds(10));
    MPI_Test(&r, &done, MPI_STATUS_IGNORE);
    if (done) return;
  }
}

/// Messages of n doubles on a communicator of their own; a send's buffer
/// per tag, made on its first send and reused once its last send has
/// completed.
class Channel {
public:
  Channel(MPI_Comm parent, int n) : n_(n) { MPI_Comm_dup(parent, &comm_); }
  ~Channel()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) return;
    for (auto& [tag, slot] : slots_)
      if (slot.request != MPI_REQUEST_NULL) waitQuietly(slot.request);
    MPI_Comm_free(&comm_);
  }
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  void send(int to, int tag, const double* x)
  {
    Slot& slot = slots_[tag];
    if (slot.request != MPI_REQUEST_NULL) waitQuietly(slot.request);
    slot.buffer.assign(x, x + n_);
    MPI_Isend(slot.buffer.data(), n_, MPI_DOUBLE, to, tag, comm_, &slot.request);
  }
  void receive(int from, int tag, double* x)
  {
    MPI_Request r;
    MPI_Irecv(x, n_, MPI_DOUBLE, from, tag, comm_, &r);
    waitQuietly(r);
  }

private:
  struct Slot {
    std::vector<double> buffer;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  int n_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::map<int, Slot> slots_;
};

/// The exchange of mpiExchange(): who sends to whom, and under which tag.
class MpiExchange final : public dynamics::HybridExchange {
public:
  MpiExchange(MPI_Comm comm, const model::CutSet& cuts, const std::vector<int>& ownerOfSubchain,
              const ExchangeOptions& options)
      : comm_(comm), options_(options), owner_(ownerOfSubchain), states_(comm, kStateSize),
        cutStates_(comm, kCutStateSize), bodyStates_(comm, kStateSize), prefix_(comm, kStateSize),
        cuts_(static_cast<int>(cuts.cuts().size()))
  {
    MPI_Comm_size(comm, &size_);
    MPI_Comm_rank(comm, &rank_);
    const int ns = static_cast<int>(cuts.subchains().size());
    if (static_cast<int>(owner_.size()) != ns)
      throw std::invalid_argument("mpiExchange: ownerOfSubchain needs one rank per subchain");
    for (int r : owner_)
      if (r < 0 || r >= size_) throw std::invalid_argument("mpiExchange: a subchain's rank is not one of the session's");
    source_.assign(ns, -1);
    for (int s = 0; s < ns; ++s) {
      const int base = cuts.subchains()[s].baseCut;
      if (base >= 0 && cuts.cuts()[base].proximal >= 0) source_[s] = owner_[cuts.cuts()[base].proximal];
    }
    for (const model::CutJoint& c : cuts.cuts()) {
      proximal_.push_back(c.proximal >= 0 ? owner_[c.proximal] : -1);
      distal_.push_back(owner_[c.distal]);
    }
    for (const model::Subchain& s : cuts.subchains())
      for (int b : s.bodies) {
        if (b >= static_cast<int>(ownerOfBody_.size())) ownerOfBody_.resize(b + 1, -1);
        ownerOfBody_[b] = owner_[cuts.subchainOf(b)];
      }
  }

  const std::vector<int>& ownerOfSubchain() const override { return owner_; }
  bool pointToPoint() const override { return options_.pointToPoint; }
  bool parallelPrefix() const override { return options_.pointToPoint && options_.parallelPrefix; }

  void gather(const std::vector<double>& mine, std::vector<double>& all) override
  {
    const int n = static_cast<int>(mine.size());
    if (counts_.empty()) {
      counts_.resize(size_);
      displs_.assign(size_, 0);
      MPI_Allgather(&n, 1, MPI_INT, counts_.data(), 1, MPI_INT, comm_);
      for (int r = 1; r < size_; ++r) displs_[r] = displs_[r - 1] + counts_[r - 1];
      total_ = displs_[size_ - 1] + counts_[size_ - 1];
    }
    if (n != counts_[rank_]) throw std::logic_error("mpiExchange: a packet changed its size");
    all.resize(total_);
    MPI_Request r;
    MPI_Iallgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts_.data(), displs_.data(), MPI_DOUBLE, comm_, &r);
    waitQuietly(r);
  }

  void sendParentState(int s, const double* state) override { states_.send(owner_.at(s), s, state); }
  void receiveParentState(int s, double* state) override { states_.receive(source_.at(s), s, state); }
  void sendCutState(int c, const double* state) override { cutStates_.send(proximal_.at(c), 2 * c, state); }
  void receiveCutState(int c, double* state) override { cutStates_.receive(distal_.at(c), 2 * c, state); }
  // a share is shorter than a cut state: it goes padded, on the same channel
  void sendShare(int c, const double* share) override
  {
    double padded[kCutStateSize] = {};
    std::copy(share, share + kShareSize, padded);
    cutStates_.send(distal_.at(c), 2 * c + 1, padded);
  }
  void receiveShare(int c, double* share) override
  {
    double padded[kCutStateSize];
    cutStates_.receive(proximal_.at(c), 2 * c + 1, padded);
    std::copy(padded, padded + kShareSize, share);
  }
  void sendBodyState(int to, int body, const double* state) override { bodyStates_.send(owner_.at(to), body, state); }
  void receiveBodyState(int body, double* state) override
  {
    bodyStates_.receive(ownerOfBody_.at(body), body, state);
  }
  // round r's partial state for cut c goes to the rank of c's proximal
  // subchain, tagged r * cuts + c
  void sendPrefix(int round, int c, const double* state) override
  {
    prefix_.send(proximal_.at(c), round * cuts_ + c, state);
  }
  void receivePrefix(int round, int c, int from, double* state) override
  {
    prefix_.receive(proximal_.at(from), round * cuts_ + c, state);
  }

private:
  MPI_Comm comm_;
  ExchangeOptions options_;
  int size_ = 1, rank_ = 0;
  std::vector<int> owner_, source_;   ///< per subchain: its rank, and that of its proximal subchain
  std::vector<int> proximal_, distal_;  ///< per cut: the ranks of its subchains (-1: ground)
  std::vector<int> ownerOfBody_;
  Channel states_, cutStates_, bodyStates_, prefix_;
  int cuts_;
  std::vector<int> counts_, displs_;  ///< gather()'s packet sizes, from its first call
  int total_ = 0;
};

}  // namespace

std::shared_ptr<dynamics::HybridExchange> mpiExchange(const ParallelSession& session, const model::CutSet& cuts,
                                                      const std::vector<int>& ownerOfSubchain,
                                                      const ExchangeOptions& options)
{
  return std::make_shared<MpiExchange>(session.impl().raw, cuts, ownerOfSubchain, options);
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
