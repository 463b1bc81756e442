// An application that owns MPI embeds Catena: it initializes MPI itself (no
// Trilinos ScopeGuard), splits its ranks in two and runs one simulation on
// each half at the same time, each on a sub-communicator handed to
// catena::Simulation; Catena initializes and finalizes nothing (Kokkos is
// started by Tpetra's first object, as Tpetra does for any caller). Each half
// checks its run against the same deck on one process (MPI_COMM_SELF); the
// exit status says whether every rank agreed to 1e-9.
//
//   mpirun -np 4 ./application_owns_mpi DECK_A.xml DECK_B.xml
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Teuchos_DefaultMpiComm.hpp>

#include <catena/catena.hpp>

namespace {

double largestDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  double d = a.size() == b.size() ? 0.0 : INFINITY;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

Teuchos::RCP<const Teuchos::Comm<int>> wrap(MPI_Comm comm)
{
  return Teuchos::rcp(new Teuchos::MpiComm<int>(Teuchos::opaqueWrapper(comm)));
}

}  // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (argc != 3 || size < 2) {
    if (rank == 0) std::fprintf(stderr, "usage: mpirun -np P (P >= 2) application_owns_mpi DECK_A DECK_B\n");
    MPI_Finalize();
    return 2;
  }
  const int half = rank < size / 2 ? 0 : 1;
  MPI_Comm mine;
  MPI_Comm_split(MPI_COMM_WORLD, half, rank, &mine);
  int bad = 0;
  try {
    const Teuchos::RCP<const Teuchos::Comm<int>> comm = wrap(mine), self = wrap(MPI_COMM_SELF);
    const std::string deck = argv[1 + half];
    catena::Simulation together(catena::readDeckFile(deck, comm), comm);
    catena::Simulation alone(catena::readDeckFile(deck, self), self);
    const double dq0 = largestDifference(together.initialAccelerations(), alone.initialAccelerations());
    together.advance(0.02);
    alone.advance(0.02);
    std::vector<double> q, v, q1, v1;
    together.wholeState(q, v);
    alone.wholeState(q1, v1);
    const double dx = std::max(largestDifference(q, q1), largestDifference(v, v1));
    int sub = 0;
    MPI_Comm_rank(mine, &sub);
    if (sub == 0)
      std::printf("half %d (%d ranks) %s: %s; qdd(0) differs from one process by %.2g, the state at 0.02 s by %.2g\n",
                  half, together.size(), deck.c_str(), together.description().c_str(), dq0, dx);
    bad = !(dq0 <= 1e-9 && dx <= 1e-9);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", rank, e.what());
    bad = 1;
  }
  int anyBad = 0;
  MPI_Allreduce(&bad, &anyBad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Comm_free(&mine);
  MPI_Finalize();
  return anyBad;
}
