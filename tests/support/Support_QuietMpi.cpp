// The MPI tests' waits, quiet: the blocking calls that Tpetra, Belos and
// Catena make (waits, receives, collectives) replaced, through MPI's
// profiling interface (PMPI), by their nonblocking forms completed with a
// short spin and then naps between tests. CTest runs the 3- and 4-rank tests
// on 2 cores, beside other tests: a rank spinning in MPI_Allreduce (even
// with Open MPI's yield-when-idle, which only calls sched_yield) takes a core
// from the ranks with work, and one CG solve's collectives then wait for the
// scheduler's time slices (np4 took 152-199 s instead of 4 s beside one busy
// process, docs/reliability.md). Linked into the MPI test executables only:
// the library never changes how an application's MPI waits.
#include <mpi.h>

#include <chrono>
#include <thread>

namespace {

constexpr auto kSpin = std::chrono::microseconds(300);  // a balanced exchange completes within it
constexpr auto kNap = std::chrono::microseconds(10);

template <class Done>
void quietly(Done done)
{
  if (done()) return;
  const auto spinEnd = std::chrono::steady_clock::now() + kSpin;
  for (int polls = 1;; ++polls) {
    if (done()) return;
    if (polls % 32 == 0 && std::chrono::steady_clock::now() > spinEnd) break;
  }
  while (!done()) std::this_thread::sleep_for(kNap);
}

int complete(MPI_Request* r, MPI_Status* status)
{
  int flag = 0, rc = MPI_SUCCESS;
  quietly([&] {
    rc = PMPI_Test(r, &flag, status);
    return rc != MPI_SUCCESS || flag;
  });
  return rc;
}

int started(int rc, MPI_Request* r) { return rc == MPI_SUCCESS ? complete(r, MPI_STATUS_IGNORE) : rc; }

}  // namespace

extern "C" {

int MPI_Wait(MPI_Request* r, MPI_Status* status) { return complete(r, status); }

int MPI_Waitall(int n, MPI_Request* r, MPI_Status* statuses)
{
  int flag = 0, rc = MPI_SUCCESS;
  quietly([&] {
    rc = PMPI_Testall(n, r, &flag, statuses);
    return rc != MPI_SUCCESS || flag;
  });
  return rc;
}

int MPI_Recv(void* buf, int count, MPI_Datatype type, int source, int tag, MPI_Comm comm, MPI_Status* status)
{
  MPI_Request r;
  const int rc = PMPI_Irecv(buf, count, type, source, tag, comm, &r);
  return rc == MPI_SUCCESS ? complete(&r, status) : rc;
}

int MPI_Barrier(MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Ibarrier(comm, &r), &r);
}

int MPI_Bcast(void* buf, int count, MPI_Datatype type, int root, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Ibcast(buf, count, type, root, comm, &r), &r);
}

int MPI_Reduce(const void* in, void* out, int count, MPI_Datatype type, MPI_Op op, int root, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Ireduce(in, out, count, type, op, root, comm, &r), &r);
}

int MPI_Allreduce(const void* in, void* out, int count, MPI_Datatype type, MPI_Op op, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Iallreduce(in, out, count, type, op, comm, &r), &r);
}

int MPI_Scan(const void* in, void* out, int count, MPI_Datatype type, MPI_Op op, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Iscan(in, out, count, type, op, comm, &r), &r);
}

int MPI_Allgather(const void* in, int inCount, MPI_Datatype inType, void* out, int outCount, MPI_Datatype outType,
                  MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Iallgather(in, inCount, inType, out, outCount, outType, comm, &r), &r);
}

int MPI_Allgatherv(const void* in, int inCount, MPI_Datatype inType, void* out, const int counts[],
                   const int displs[], MPI_Datatype outType, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Iallgatherv(in, inCount, inType, out, counts, displs, outType, comm, &r), &r);
}

int MPI_Gather(const void* in, int inCount, MPI_Datatype inType, void* out, int outCount, MPI_Datatype outType,
               int root, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Igather(in, inCount, inType, out, outCount, outType, root, comm, &r), &r);
}

int MPI_Gatherv(const void* in, int inCount, MPI_Datatype inType, void* out, const int counts[], const int displs[],
                MPI_Datatype outType, int root, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Igatherv(in, inCount, inType, out, counts, displs, outType, root, comm, &r), &r);
}

int MPI_Alltoall(const void* in, int inCount, MPI_Datatype inType, void* out, int outCount, MPI_Datatype outType,
                 MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Ialltoall(in, inCount, inType, out, outCount, outType, comm, &r), &r);
}

int MPI_Reduce_scatter(const void* in, void* out, const int counts[], MPI_Datatype type, MPI_Op op, MPI_Comm comm)
{
  MPI_Request r;
  return started(PMPI_Ireduce_scatter(in, out, counts, type, op, comm, &r), &r);
}

}  // extern "C"
