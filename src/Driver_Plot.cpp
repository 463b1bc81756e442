// catena plot RESULTS.h5 [-o OUT.png] [--coords a.q0,b.q0] and
// catena render RESULTS.h5 [-o OUT.png|.gif|.mp4] [--time T[,T2...]] [--frames N] [--fps F]:
// hand over to scripts/plot_results.py and scripts/render_results.py
// (Debian python3 with h5py and matplotlib), installed in share/catena.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "Driver_Commands.hpp"
#include "Results_Xdmf.hpp"

namespace catena::driver {

namespace {

bool endsWith(const std::string& s, const char* ext)
{
  const std::size_t n = std::strlen(ext);
  return s.size() > n && s.compare(s.size() - n, n, ext) == 0;
}

[[noreturn]] void execScript(const std::string& name, std::vector<std::string> args)
{
  const std::string script = scriptPath(name);
  args.insert(args.begin(), {CATENA_PYTHON, script});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(CATENA_PYTHON, argv.data());
  throw std::runtime_error(std::string("cannot start ") + CATENA_PYTHON + " for " + script + ": " + std::strerror(errno));
}

/// The value of a numeric option, checked: exactly a number in [lo, hi].
void requireNumber(const CommandLine& cl, const std::string& option, double lo, double hi, bool integer)
{
  if (!cl.has(option)) return;
  const std::string v = cl.value(option);
  const std::optional<double> x = finiteNumber(v);
  if (!x || *x < lo || *x > hi || (integer && *x != std::floor(*x))) {
    char range[64];
    std::snprintf(range, sizeof range, "from %g to %g", lo, hi);
    throw UsageError{"--" + option + " needs " + (integer ? "a whole number " : "a number ") + range + ", got '" + v + "'"};
  }
}

}  // namespace

void requireImageFile(const std::string& path, const std::string& option)
{
  for (const char* ext : {".png", ".pdf", ".svg"})
    if (endsWith(path, ext)) return;
  throw UsageError{option + " '" + path + "': a plot is written as .png, .pdf or .svg"};
}

int plotCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"plot needs one results file"};
  if (cl.has("output")) requireImageFile(cl.value("output"), "-o");
  std::vector<std::string> args = {cl.args[0]};
  if (cl.has("output")) args.insert(args.end(), {"-o", cl.value("output")});
  if (cl.has("coords")) args.insert(args.end(), {"--coords", cl.value("coords")});
  execScript("plot_results.py", args);
}

int renderCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"render needs one results file"};
  if (cl.has("output")) {
    const std::string out = cl.value("output");
    if (!endsWith(out, ".png") && !endsWith(out, ".gif") && !endsWith(out, ".mp4"))
      throw UsageError{"-o '" + out + "': a rendering is written as .png, .gif or .mp4"};
    if (cl.has("time") && !endsWith(out, ".png")) throw UsageError{"--time goes with a .png"};
  }
  if (cl.has("time")) {  // one time or several, comma-separated
    const std::string all = cl.value("time");
    std::size_t at = 0;
    while (true) {
      const std::size_t comma = all.find(',', at);
      CommandLine one;
      one.options.emplace_back("time", all.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      requireNumber(one, "time", -1e15, 1e15, false);
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
  }
  requireNumber(cl, "frames", 1, 10000, true);
  requireNumber(cl, "fps", 0.1, 120, false);
  std::vector<std::string> args = {cl.args[0]};
  for (const char* o : {"output", "time", "frames", "fps", "size"})
    if (cl.has(o)) args.insert(args.end(), {std::string("--") + o, cl.value(o)});
  execScript("render_results.py", args);
}

int xdmfCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"xdmf needs one results file"};
  const std::string out = cl.value("output");
  if (cl.has("output") && !endsWith(out, ".xdmf")) throw UsageError{"-o '" + out + "': an XDMF file ends in .xdmf"};
  std::printf("wrote %s\n", results::writeXdmf(cl.args[0], out).c_str());
  return 0;
}

}  // namespace catena::driver
