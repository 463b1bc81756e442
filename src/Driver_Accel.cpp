// catena accel DECK.xml [--method auto|recursive|mass-matrix|hybrid] [--repeat K]
//
// Prints qdd at the deck's initial state, one value per line (%.17g), in
// deck joint order; with --repeat K also times K evaluations (stderr).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "CutJoint_Gather.hpp"
#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"
#include "Driver_Evaluators.hpp"

namespace catena::driver {

int accelCommand(const CommandLine& cl, const ParallelSession& session)
{
  if (cl.args.size() != 1) throw UsageError{"accel needs one deck file"};
  const decks::Deck deck = readDeckEverywhere(cl.args[0], session);
  const std::string method = cl.value("method", "auto");
  Evaluator e = makeEvaluator(deck, method, session, /*distributeState=*/true);
  dynamics::DynamicsEvaluator* dyn = e.dynamics.get();
  std::vector<double> qdd(deck.model.nv());
  dyn->accelerations(0.0, deck.q0.data(), deck.v0.data(), qdd.data());
  if (e.distributed) {
    // each rank has its share of qdd: rank 0 gathers them
    cutjoint::SharedInstant x{deck.q0, deck.v0, qdd, dyn->drivingForces(), e.hybrid->cutLoads()};
    cutjoint::gatherShares(session, deck.model, *e.cuts, e.hybrid->ownedBodies(), e.hybrid->ownedRowCuts(), x);
    qdd = x.qdd;
  }
  if (session.rank() == 0)
    for (const int k : deck.model.deckOrder())
      for (int i = 0; i < deck.model.vNum(k); ++i) std::printf("%.17g\n", qdd[deck.model.vAdr(k) + i]);

  if (cl.has("repeat")) {
    const long reps = std::stol(cl.value("repeat"));
    if (reps < 1) throw UsageError{"--repeat needs a positive count"};
    std::vector<double> ns(reps);
    for (double& x : ns) {
      const auto t0 = std::chrono::steady_clock::now();
      dyn->accelerations(0.0, deck.q0.data(), deck.v0.data(), qdd.data());
      x = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
    std::sort(ns.begin(), ns.end());
    if (session.rank() == 0)
      std::fprintf(stderr, "%s: %ld evaluations, median %.0f ns, min %.0f ns per evaluation (%d bodies, %d dof)\n",
                   e.description.c_str(), reps, ns[ns.size() / 2], ns.front(), deck.model.nbody(), deck.model.nv());
  }
  return 0;
}

}  // namespace catena::driver
