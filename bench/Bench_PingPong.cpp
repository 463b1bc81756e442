// MPI ping-pong between ranks 0 and 1: the one-way time of a message of b
// bytes, and the least-squares fit t = alpha + beta b of the paper's Table 1
// communication model (alpha: latency, beta: cost per byte).
//
//   mpirun -np 2 catena-bench-pingpong [--out FILE] [--fit-out FILE]
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

/// Median one-way time [ns] of `bytes`-byte messages over 15 batches.
double oneWayNs(int rank, int bytes, std::vector<char>& buf)
{
  // batches of round trips long enough (~2 ms) for the clock
  const int reps = std::max(20, std::min(2000, 200000000 / std::max(1, 4 * bytes + 100000)));
  std::vector<double> ns;
  for (int b = 0; b < 15; ++b) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    for (int i = 0; i < reps; ++i) {
      if (rank == 0) {
        MPI_Send(buf.data(), bytes, MPI_BYTE, 1, 0, MPI_COMM_WORLD);
        MPI_Recv(buf.data(), bytes, MPI_BYTE, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      } else if (rank == 1) {
        MPI_Recv(buf.data(), bytes, MPI_BYTE, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        MPI_Send(buf.data(), bytes, MPI_BYTE, 0, 0, MPI_COMM_WORLD);
      }
    }
    ns.push_back((MPI_Wtime() - t0) * 1e9 / (2.0 * reps));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

}  // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::string out = "bench/results/pingpong.csv", fitOut = "bench/results/pingpong-fit.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!std::strcmp(argv[i], "--fit-out")) fitOut = argv[i + 1];
  }
  if (size < 2) {
    if (rank == 0) std::fprintf(stderr, "%s needs 2 ranks: mpirun -np 2 %s\n", argv[0], argv[0]);
    MPI_Finalize();
    return 2;
  }
  std::vector<int> sizes;
  for (int b = 8; b <= (1 << 20); b *= 4) sizes.push_back(b);
  std::vector<char> buf(sizes.back(), 1);
  oneWayNs(rank, 8, buf);  // warm up the shared-memory transport
  std::vector<double> ns;
  for (int b : sizes) ns.push_back(oneWayNs(rank, b, buf));
  if (rank == 0) {
    // least squares t = alpha + beta b; each size weighted by 1/t so that the
    // small messages, which fix alpha, count as much as the large ones
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const double w = 1.0 / (ns[i] * ns[i]), x = sizes[i];
      sw += w;
      sx += w * x;
      sy += w * ns[i];
      sxx += w * x * x;
      sxy += w * x * ns[i];
    }
    const double beta = (sw * sxy - sx * sy) / (sw * sxx - sx * sx), alpha = (sy - beta * sx) / sw;
    FILE* csv = std::fopen(out.c_str(), "w");
    FILE* fit = std::fopen(fitOut.c_str(), "w");
    if (!csv || !fit) {
      std::fprintf(stderr, "cannot write %s or %s\n", out.c_str(), fitOut.c_str());
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    std::fprintf(csv, "bytes,ns_one_way_median,ns_fit\n");
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      std::printf("%8d bytes: %10.0f ns one way (fit %10.0f)\n", sizes[i], ns[i], alpha + beta * sizes[i]);
      std::fprintf(csv, "%d,%.1f,%.1f\n", sizes[i], ns[i], alpha + beta * sizes[i]);
    }
    std::printf("alpha = %.0f ns, beta = %.4f ns/byte\n", alpha, beta);
    std::fprintf(fit, "alpha_ns,beta_ns_per_byte\n%.1f,%.5f\n", alpha, beta);
    std::fclose(csv);
    std::fclose(fit);
  }
  MPI_Finalize();
  return 0;
}
