#pragma once
/// \file Driver_Commands.hpp
/// The `catena` sub-commands. Each returns the process exit code and throws
/// on errors, which main() prints as one line.
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "Decks_Deck.hpp"

namespace catena::cutjoint {
class ParallelSession;
}

namespace catena::driver {

using cutjoint::ParallelSession;

/// Parsed command line: the command, its positional arguments and --options.
struct CommandLine {
  std::string command;
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> options;  ///< --name value, or --flag ""

  bool has(const std::string& name) const
  {
    for (const auto& o : options)
      if (o.first == name) return true;
    return false;
  }
  std::string value(const std::string& name, const std::string& fallback = "") const
  {
    for (const auto& o : options)
      if (o.first == name) return o.second;
    return fallback;
  }
};

/// Bad command-line usage: main() prints it with the usage text and exits 2.
struct UsageError {
  std::string message;
};

/// `text` read as one finite number and nothing else (no trailing junk), or none.
inline std::optional<double> finiteNumber(const std::string& text)
{
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (text.empty() || used != text.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

int runCommand(const CommandLine& cl, const ParallelSession& session);    ///< catena run DECK.xml
int accelCommand(const CommandLine& cl, const ParallelSession& session);  ///< catena accel DECK.xml
int infoCommand(const CommandLine& cl, const ParallelSession& session);   ///< catena info DECK.xml
int compareCommand(const CommandLine& cl, const ParallelSession& session);  ///< catena compare DECK.xml
int plotCommand(const CommandLine& cl);                                    ///< catena plot RESULTS.h5
int renderCommand(const CommandLine& cl);                                  ///< catena render RESULTS.h5
int xdmfCommand(const CommandLine& cl);                                    ///< catena xdmf RESULTS.h5
int importCommand(const CommandLine& cl);                                  ///< catena import ROBOT.urdf

/// Reads the deck on rank 0 and parses the same text on every rank
/// (catena::readDeckFile: Belos and Ifpack2 parameters checked too).
decks::Deck readDeckEverywhere(const std::string& file, const ParallelSession& session);

/// Throws a UsageError unless `path` names a .png, .pdf or .svg file (the
/// plots' formats; anything else could be an input by mistake).
void requireImageFile(const std::string& path, const std::string& option);

/// A helper script installed beside the driver: DIR/../share/catena/NAME,
/// DIR the folder of the running executable (the build tree has the same layout).
std::string scriptPath(const std::string& name);

}  // namespace catena::driver
