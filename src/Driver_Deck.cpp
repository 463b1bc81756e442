// One deck text for every rank: rank 0 reads the file, all ranks parse it,
// so they build the same model and report the same errors.
#include <fstream>
#include <sstream>

#include "CutJoint_Parallel.hpp"
#include "Decks_Validation.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

decks::Deck readDeckEverywhere(const std::string& file, const ParallelSession& session)
{
  if (session.size() == 1) return decks::readDeck(file);
  std::string text;
  int readable = 1;
  if (session.rank() == 0) {
    std::ifstream in(file);
    readable = in ? 1 : 0;
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  if (session.broadcast(readable ? "1" : "0") == "0")
    throw decks::DeckError(file + ": cannot open the deck file for reading");
  return decks::parseDeck(session.broadcast(text), file);
}

}  // namespace catena::driver
