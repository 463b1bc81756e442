// catena plot RESULTS.h5 [-o OUT.png] [--coords a.q0,b.q0]: hands over to
// scripts/plot_results.py (Debian python3 with h5py and matplotlib).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "Driver_Commands.hpp"

namespace catena::driver {

void requireImageFile(const std::string& path, const std::string& option)
{
  for (const char* ext : {".png", ".pdf", ".svg"}) {
    const std::size_t n = std::strlen(ext);
    if (path.size() > n && path.compare(path.size() - n, n, ext) == 0) return;
  }
  throw UsageError{option + " '" + path + "': a plot is written as .png, .pdf or .svg"};
}

int plotCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"plot needs one results file"};
  if (cl.has("output")) requireImageFile(cl.value("output"), "-o");
  const std::string script = scriptPath("plot_results.py");
  std::vector<std::string> args = {CATENA_PYTHON, script, cl.args[0]};
  if (cl.has("output")) args.insert(args.end(), {"-o", cl.value("output")});
  if (cl.has("coords")) args.insert(args.end(), {"--coords", cl.value("coords")});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(CATENA_PYTHON, argv.data());
  throw std::runtime_error(std::string("cannot start ") + CATENA_PYTHON + " for " + script + ": " + std::strerror(errno));
}

}  // namespace catena::driver
