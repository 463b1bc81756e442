// One deck text for every rank: rank 0 reads the file, all ranks parse it,
// so they build the same model and report the same errors.
#include <unistd.h>

#include <climits>
#include <string>

#include "Catena_Simulation.hpp"
#include "CutJoint_Parallel.hpp"
#include "Driver_Commands.hpp"

namespace catena::driver {

decks::Deck readDeckEverywhere(const std::string& file, const ParallelSession& session)
{
  return catena::readDeckFile(file, session.comm());
}

std::string scriptPath(const std::string& name)
{
  char exe[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return name;
  std::string dir(exe, static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.find_last_of('/'));
  return dir + "/../share/catena/" + name;
}

}  // namespace catena::driver
