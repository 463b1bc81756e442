// catena info DECK.xml: a model summary.
#include <cstdio>
#include <map>

#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

int infoCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"info needs one deck file"};
  const decks::Deck deck = decks::readDeck(cl.args[0]);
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
  std::printf("subchains     %zu (no cut joints)\n", m.subchains().size());
  std::printf("integration   %s, final time %g s, output every %g s to %s\n",
              deck.integration.method == dynamics::IntegratorOptions::Method::RungeKutta4
                  ? "Runge-Kutta 4" : "Dormand-Prince 5",
              deck.finalTime, deck.output.interval, deck.output.file.c_str());
  return 0;
}

}  // namespace catena::driver
