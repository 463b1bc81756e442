// catena run DECK.xml [--output FILE] [--overwrite] [--quiet] [--method M]
//
// Simulates the deck and writes the time history to HDF5, with a progress
// line on stderr. The results file is created before the first step, so an
// existing file is refused before any work is done; on an error or an
// interrupt the rows already flushed stay readable and /status says why.
// Under mpirun every rank sweeps its subchains and integrates their share
// of the state (all of it where the deck projects onto loop constraints);
// rank 0 gathers the shares at output times and writes the file. The run is
// catena::Simulation's, as an application embedding Catena would drive it.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>

#include "Catena_Simulation.hpp"
#include "CutJoint_Parallel.hpp"
#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

namespace {

std::atomic<int> g_interrupted{0};  ///< the signal that interrupted the run, 0 if none
void onSignal(int signal) { g_interrupted = signal; }

/// CATENA_FAIL_ON_RANK=R makes rank R alone throw after the first output
/// interval: the failure path of a rank that fails while the others wait
/// for it (tests/mpi_failure_test.py).
void injectedFailure(int rank)
{
  const char* r = std::getenv("CATENA_FAIL_ON_RANK");
  if (r && std::atoi(r) == rank) throw std::runtime_error("failure injected on this rank (CATENA_FAIL_ON_RANK)");
}

using clock = std::chrono::steady_clock;

std::string seconds(double s)
{
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// Where a run writes, and from which row: a restart continues the run of
/// a results file, into that file unless --output names another (its rows
/// up to the restart row copied first).
struct Destination {
  std::string path;
  bool overwrite = false;
  long long firstRow = 1;
};

Destination destinationOf(const CommandLine& cl, const decks::Deck& deck, Simulation& sim)
{
  Destination d{cl.value("output", deck.output.file), deck.output.overwrite || cl.has("overwrite"), 1};
  if (!cl.has("restart")) {
    if (cl.has("from-time")) throw UsageError{"--from-time goes with --restart"};
    return d;
  }
  double from = std::numeric_limits<double>::quiet_NaN();
  if (cl.has("from-time")) {
    const std::string f = cl.value("from-time");
    const std::optional<double> t = finiteNumber(f);
    if (!t) throw UsageError{"--from-time needs a time in s, got '" + f + "'"};
    from = *t;
  }
  d.firstRow = sim.restartFrom(cl.value("restart"), from) + 1;
  if (!cl.has("output")) {
    d.path = cl.value("restart");
    d.overwrite = true;  // the file is continued: its rows so far are copied
  }
  return d;
}

}  // namespace

int runCommand(const CommandLine& cl, const ParallelSession& session)
{
  if (cl.args.size() != 1) throw UsageError{"run needs one deck file"};
  SimulationOptions options;
  options.method = cl.value("method", "auto");
  Simulation sim(readDeckEverywhere(cl.args[0], session), session.comm(), options);
  const decks::Deck& deck = sim.deck();
  const bool root = session.rank() == 0;
  const bool quiet = cl.has("quiet") || deck.output.progressInterval <= 0.0 || !root;

  const Destination out = destinationOf(cl, deck, sim);
  const std::string& path = out.path;
  const long long firstRow = out.firstRow;
  // rank 0 creates the file first: an existing one is refused before any work
  sim.openResults(path, out.overwrite);
  if (root && !quiet) std::fprintf(stderr, "catena: %s: %s\n", deck.file.c_str(), sim.description().c_str());

  g_interrupted = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto start = clock::now();
  auto lastProgress = start;
  const bool tty = isatty(STDERR_FILENO);
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };

  double e0 = 0.0, e = 0.0;
  const long rows = static_cast<long>(std::ceil(deck.finalTime / deck.output.interval - 1e-9));
  bool interrupted = false;
  try {
    if (firstRow == 1) sim.writeRow(0.0);  // a restart has its rows so far
    e = e0 = firstRow == 1 ? sim.lastRowEnergy() : sim.energy().total();
    for (long i = static_cast<long>(firstRow); i <= rows; ++i) {
      // all ranks stop together when any of them was interrupted
      interrupted = session.max(g_interrupted ? 1 : 0) != 0;
      if (interrupted) break;
      sim.advance(std::min(deck.finalTime, i * deck.output.interval));
      if (i == firstRow) injectedFailure(session.rank());
      if (!sim.writeRow(wall()))
        throw std::runtime_error("the state became non-finite at t = " + std::to_string(sim.time()) + " s");
      e = sim.lastRowEnergy();
      const auto now = clock::now();
      if (!quiet && std::chrono::duration<double>(now - lastProgress).count() >= deck.output.progressInterval) {
        lastProgress = now;
        const double t = sim.time(), w = wall(), eta = t > 0 ? w * (deck.finalTime - t) / t : 0.0;
        const dynamics::IntegratorStats& st = sim.integratorStats();
        std::fprintf(stderr, "%st = %.4g of %g s (%.0f%%), %lld steps, step %.3g s, wall %s, ETA %s%s",
                     tty ? "\r" : "", t, deck.finalTime, 100.0 * t / std::max(deck.finalTime, 1e-300),
                     static_cast<long long>(st.steps), st.lastStep, seconds(w).c_str(), seconds(eta).c_str(),
                     tty ? "   " : "\n");
      }
    }
  } catch (const std::exception& ex) {
    sim.closeResults(std::string("failed: ") + ex.what());
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    throw std::runtime_error(deck.file + ": simulation stopped at t = " + std::to_string(sim.time()) +
                             " s: " + ex.what() + " (rows up to there are in " + path + ")");
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!quiet && tty) std::fputc('\n', stderr);
  const long long written = sim.rowsWritten();
  if (interrupted) {
    sim.closeResults("interrupted at t = " + std::to_string(sim.time()) + " s");
    if (root) std::fprintf(stderr, "catena: interrupted at t = %g s; %lld rows are in %s\n", sim.time(), written, path.c_str());
    // as the shell reports a process the signal ended: 130 for SIGINT, 143 for SIGTERM
    const int signal = session.max(static_cast<int>(g_interrupted));
    return 128 + (signal > 0 ? signal : SIGINT);
  }
  sim.closeResults("complete");
  if (!root) return 0;
  const dynamics::IntegratorStats& st = sim.integratorStats();
  const std::string solver = sim.solverSummary();
  std::fprintf(stderr,
               "catena: %s: t = %g s in %lld steps (%lld rejected, %lld evaluations), wall %s; "
               "%lld rows in %s; energy %.9g -> %.9g J%s\n",
               deck.file.c_str(), sim.time(), static_cast<long long>(st.steps), static_cast<long long>(st.rejected),
               static_cast<long long>(st.evaluations), seconds(wall()).c_str(), written, path.c_str(), e0, e,
               solver.empty() ? "" : ("; " + solver).c_str());
  return 0;
}

}  // namespace catena::driver
