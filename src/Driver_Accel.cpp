// catena accel DECK.xml [--method auto|recursive|mass-matrix|hybrid] [--repeat K]
//
// Prints qdd at the deck's initial state, one value per line (%.17g), in
// deck joint order; with --repeat K also times K evaluations (stderr). The
// values are catena::Simulation::initialAccelerations(): what an
// application embedding Catena gets.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "Catena_Simulation.hpp"
#include "CutJoint_Parallel.hpp"
#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

int accelCommand(const CommandLine& cl, const ParallelSession& session)
{
  if (cl.args.size() != 1) throw UsageError{"accel needs one deck file"};
  long reps = 0;
  if (cl.has("repeat")) {
    const std::string r = cl.value("repeat");
    std::size_t used = 0;
    try {
      reps = std::stol(r, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != r.size() || reps < 1 || reps > 100000000)
      throw UsageError{"--repeat needs a count from 1 to 100000000, got '" + r + "'"};
  }
  SimulationOptions options;
  options.method = cl.value("method", "auto");
  Simulation sim(readDeckEverywhere(cl.args[0], session), session.comm(), options);
  const std::vector<double> qdd = sim.initialAccelerations();
  if (session.rank() == 0)
    for (const double a : qdd) std::printf("%.17g\n", a);

  if (reps > 0) {
    const decks::Deck& deck = sim.deck();
    std::vector<double> out(deck.model.nv()), ns(reps);
    for (double& x : ns) {
      const auto t0 = std::chrono::steady_clock::now();
      sim.accelerations(0.0, deck.q0, deck.v0, out);
      x = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
    std::sort(ns.begin(), ns.end());
    if (session.rank() == 0)
      std::fprintf(stderr, "%s: %ld evaluations, median %.0f ns, min %.0f ns per evaluation (%d bodies, %d dof)\n",
                   sim.description().c_str(), reps, ns[ns.size() / 2], ns.front(), deck.model.nbody(),
                   deck.model.nv());
  }
  return 0;
}

}  // namespace catena::driver
