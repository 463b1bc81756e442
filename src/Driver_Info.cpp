// catena info DECK.xml: a model summary.
#include <cstdio>
#include <algorithm>
#include <map>

#include <iostream>

#include <Teuchos_XMLParameterListHelpers.hpp>

#include "Catena_Simulation.hpp"
#include "CutJoint_Parallel.hpp"
#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

int infoCommand(const CommandLine& cl, const ParallelSession& session)
{
  if (cl.has("valid-parameters")) {
    if (!cl.args.empty()) throw UsageError{"info --valid-parameters takes no deck"};
    if (session.rank() == 0) Teuchos::writeParameterListToXmlOStream(*Simulation::validParameters(), std::cout);
    return 0;
  }
  if (cl.args.size() != 1) throw UsageError{"info needs one deck file"};
  const decks::Deck deck = readDeckEverywhere(cl.args[0], session);
  // the redundant rows of Gamma: found by the solver at the initial state (collective)
  std::vector<std::string> dropped;
  if (!deck.model.loopJoints().empty()) {
    SimulationOptions options;
    Simulation sim(deck, session.comm(), options);
    dropped = sim.droppedGammaRows();
  }
  if (session.rank() != 0) return 0;
  const model::Model& m = deck.model;
  std::map<std::string, int> types;
  int roots = 0, tips = 0;
  for (int k = 0; k < m.nbody(); ++k) {
    ++types[model::jointTypeName(m.joint(k).type)];
    roots += m.parent(k) < 0 ? 1 : 0;
    tips += m.children(k).empty() ? 1 : 0;
  }
  std::printf("deck          %s\n", deck.file.c_str());
  if (!deck.title.empty()) std::printf("title         %s\n", deck.title.c_str());
  std::printf("bodies        %d\n", m.nbody());
  std::printf("joints        %d (", m.nbody());
  bool first = true;
  for (const auto& [name, count] : types) {
    std::printf("%s%d %s", first ? "" : ", ", count, name.c_str());
    first = false;
  }
  std::printf(")\n");
  std::printf("dof           %d generalized speeds, %d coordinates\n", m.nv(), m.nq());
  std::printf("specified     %d speeds with specified motion\n", m.prescribedSpeedCount());
  std::printf("topology      depth %d, %d bodies on ground, %d branch bodies, %d tips\n", m.depth(),
              roots, m.branchCount(), tips);
  std::printf("loads         gravity (%g, %g, %g), %zu body loads, %zu point-to-point elements\n",
              m.gravity().x(), m.gravity().y(), m.gravity().z(), m.bodyLoads().size(),
              m.pointToPoint().size());
  // the cut system, with the numbering the deck asks for and with the other one
  decks::CutOptions natural = deck.cuts, rcm = deck.cuts;
  natural.reverseCuthillMcKee = false;
  rcm.reverseCuthillMcKee = true;
  const model::CutSet cuts = deck.cuts.cutSet(m, session.size());
  const model::CutSet cn = natural.cutSet(m, session.size()), cr = rcm.cutSet(m, session.size());
  std::size_t largest = 0, smallest = m.nbody();
  for (const auto& s : cuts.subchains()) {
    largest = std::max(largest, s.bodies.size());
    smallest = std::min(smallest, s.bodies.size());
  }
  std::printf("subchains     %zu (%zu to %zu bodies), %zu cut joints (%zu closing loops)\n",
              cuts.subchains().size(), smallest, largest, cuts.cuts().size(), m.loopJoints().size());
  if (!cuts.cuts().empty()) {
    std::printf("Gamma         %d rows, %d nonzero blocks, half-bandwidth %d (natural numbering %d, "
                "reverse Cuthill-McKee %d)\n",
                cuts.rowCount(), cuts.blockCount(), cuts.bandwidth(), cn.bandwidth(), cr.bandwidth());
    std::string names;
    for (std::size_t c = 0; c < cuts.cuts().size() && c < 12; ++c)
      names += (c ? ", " : "") + cuts.cuts()[c].name + (cuts.cuts()[c].isLoop() ? " (loop)" : "");
    if (cuts.cuts().size() > 12) names += ", ...";
    std::printf("cut joints    %s\n", names.c_str());
  }
  if (!dropped.empty()) {
    int planar = 0;
    for (const model::LoopJoint& l : m.loopJoints()) planar += 6 - model::speedCount(l.joint.type) - l.rows;
    const int all = cuts.rowCount() + planar, ranked = static_cast<int>(dropped.size()) - planar;
    std::printf("redundant     %zu of %d rows of Gamma dropped (%d kept): %d out of the plane in which the tree "
                "holds their loop joints (never formed), %d by rank tests at the initial state:\n",
                dropped.size(), all, all - static_cast<int>(dropped.size()), planar, ranked);
    for (const std::string& row : dropped) std::printf("                %s\n", row.c_str());
  }
  std::printf("integration   %s, final time %g s, output every %g s to %s\n",
              deck.integration.method == dynamics::IntegratorOptions::Method::RungeKutta4
                  ? "Runge-Kutta 4" : "Dormand-Prince 5",
              deck.finalTime, deck.output.interval, deck.output.file.c_str());
  return 0;
}

}  // namespace catena::driver
