#pragma once
/// \file Driver_Commands.hpp
/// The `catena` sub-commands. Each returns the process exit code and throws
/// on errors, which main() prints as one line.
#include <string>
#include <vector>

namespace catena::driver {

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

int runCommand(const CommandLine& cl);      ///< catena run DECK.xml
int accelCommand(const CommandLine& cl);    ///< catena accel DECK.xml
int infoCommand(const CommandLine& cl);     ///< catena info DECK.xml
int plotCommand(const CommandLine& cl);     ///< catena plot RESULTS.h5

}  // namespace catena::driver
