// catena import ROBOT.urdf [-o DECK.xml] [--gravity gx,gy,gz] [--title T]:
// a deck for a URDF robot (Decks_Urdf.hpp), on stdout or into a new file.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "Decks_Urdf.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

int importCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"import needs one URDF file"};
  double g[3] = {0.0, 0.0, -9.81};
  if (cl.has("gravity")) {
    const std::string v = cl.value("gravity");
    std::size_t at = 0;
    for (int i = 0; i < 3; ++i) {
      const std::size_t comma = v.find(',', at);
      const std::string part = v.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      const std::optional<double> x = finiteNumber(part);
      if (!x || (i < 2 && comma == std::string::npos) || (i == 2 && comma != std::string::npos))
        throw UsageError{"--gravity needs three numbers gx,gy,gz [m/s^2], got '" + v + "'"};
      g[i] = *x;
      at = comma + 1;
    }
  }
  const std::string title = cl.value("title", "URDF robot " + std::filesystem::path(cl.args[0]).filename().string());
  const std::string deck = decks::urdfDeckXml(cl.args[0], g, title);
  decks::parseDeck(deck, cl.args[0]);  // the model checked as a deck reads it (masses, inertias), naming the link
  if (!cl.has("output")) {
    std::fputs(deck.c_str(), stdout);
    return 0;
  }
  const std::string out = cl.value("output");
  if (std::filesystem::exists(out)) throw std::runtime_error("deck file '" + out + "' exists; it was left untouched");
  std::ofstream f(out);
  f << deck;
  f.close();
  if (!f) throw std::runtime_error("deck file '" + out + "': cannot write it");
  std::fprintf(stderr, "catena: wrote %s\n", out.c_str());
  return 0;
}

}  // namespace catena::driver
