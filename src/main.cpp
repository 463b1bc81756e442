// catena: run, inspect and time multibody input decks.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include <catena/version.hpp>

#include "CutJoint_Parallel.hpp"
#include "Driver_Commands.hpp"
#include "Model_Text.hpp"

namespace {

const char* kUsage =
    "usage: catena <command> [options]\n"
    "  run DECK.xml [--output FILE] [--overwrite] [--quiet] [--method M]\n"
    "                          simulate and write the results (HDF5)\n"
    "  run DECK.xml --restart RESULTS.h5 [--from-time T] [--output FILE]\n"
    "                          continue a run from its last complete row (or the row at T)\n"
    "  accel DECK.xml [--method M] [--repeat K]\n"
    "                          print qdd at the initial state (deck joint order)\n"
    "  info DECK.xml           summarize the model\n"
    "  info --valid-parameters print every deck parameter with its default and doc (XML)\n"
    "  compare DECK.xml [--out FILE.csv] [--plot FILE.png] [--no-plot] [--quiet]\n"
    "                          run the deck's Compare solver configurations on one\n"
    "                          trajectory: iterations, times, errors (table, CSV, PNG)\n"
    "  plot RESULTS.h5 [-o OUT.png] [--coords a.q0,b.q0]\n"
    "                          plot energy and coordinates to PNG\n"
    "  render RESULTS.h5 [-o OUT.png|.gif|.mp4] [--time T,...] [--frames N] [--fps F] [--size WxH]\n"
    "                          draw the mechanism (camera fitted to the motion)\n"
    "  xdmf RESULTS.h5 [-o F.xdmf]  write the XDMF file for ParaView again\n"
    "  import ROBOT.urdf [-o DECK.xml] [--gravity gx,gy,gz] [--title T]\n"
    "                          write a deck for a URDF robot (stdout unless -o)\n"
    "  --version, -h, --help, --kokkos-help (Kokkos' own options, --kokkos-*)\n"
    "Decks are Teuchos ParameterList XML, or YAML (DECK.yaml, DECK.yml).\n"
    "methods: auto (default: hybrid when the deck cuts joints or under mpirun),\n"
    "         recursive (sequential O(n)), mass-matrix (O(n^3)), hybrid (cut joints)\n";

/// The options each command takes: name, and whether a value follows.
struct OptionSpec {
  const char* name;
  bool value;
};
const std::map<std::string, std::vector<OptionSpec>>& commandOptions()
{
  static const std::map<std::string, std::vector<OptionSpec>> options = {
      {"run", {{"output", true}, {"overwrite", false}, {"quiet", false}, {"method", true}, {"restart", true},
               {"from-time", true}}},
      {"accel", {{"method", true}, {"repeat", true}}},
      {"info", {{"valid-parameters", false}}},
      {"compare", {{"out", true}, {"plot", true}, {"no-plot", false}, {"quiet", false}}},
      {"plot", {{"output", true}, {"coords", true}}},
      {"render", {{"output", true}, {"time", true}, {"frames", true}, {"fps", true}, {"size", true}}},
      {"xdmf", {{"output", true}}},
      {"import", {{"output", true}, {"gravity", true}, {"title", true}}},
  };
  return options;
}

catena::driver::CommandLine parse(int argc, char** argv)
{
  using catena::driver::UsageError;
  catena::driver::CommandLine cl;
  if (argc < 2) throw UsageError{"no command given"};
  cl.command = argv[1];
  const auto& all = commandOptions();
  const auto specs = all.find(cl.command);
  if (specs == all.end()) {
    std::vector<std::string> commands;
    for (const auto& [name, options] : all) commands.push_back(name);
    throw UsageError{"unknown command '" + cl.command + "'" + catena::model::didYouMean(cl.command, commands)};
  }
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      cl.options.emplace_back("help", "");
    } else if (a.rfind("--kokkos-", 0) == 0) {
      continue;  // Kokkos' own, read by Kokkos at start-up
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      const std::string name = a == "-o" ? "output" : a.rfind("--", 0) == 0 ? a.substr(2) : a.substr(1);
      const auto spec = std::find_if(specs->second.begin(), specs->second.end(),
                                     [&](const OptionSpec& o) { return name == o.name; });
      if (spec == specs->second.end() || (a.rfind("--", 0) != 0 && a != "-o")) {
        std::vector<std::string> names;
        for (const OptionSpec& o : specs->second) names.push_back(std::string("--") + o.name);
        std::string valid;
        for (const std::string& n : names) valid += (valid.empty() ? "" : ", ") + n;
        throw UsageError{"unknown option '" + a + "' for " + cl.command + catena::model::didYouMean(a, names) +
                         (valid.empty() ? "; it takes none" : "; it takes " + valid)};
      }
      if (spec->value) {
        if (i + 1 >= argc) throw UsageError{"option " + a + " needs a value"};
        cl.options.emplace_back(name, argv[++i]);
      } else {
        cl.options.emplace_back(name, "");
      }
    } else {
      cl.args.push_back(a);
    }
  }
  return cl;
}

/// Kokkos reads the process's arguments at start-up, and answers --help
/// with its own text: it gets only its own (--kokkos-*) options.
std::vector<char*> kokkosArguments(int argc, char** argv)
{
  std::vector<char*> out{argv[0]};
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--kokkos-", 9) == 0) out.push_back(argv[i]);
  out.push_back(nullptr);
  return out;
}

}  // namespace

int main(int argc, char** argv)
{
  using namespace catena::driver;
  std::vector<char*> kokkos = kokkosArguments(argc, argv);
  int kokkosArgc = static_cast<int>(kokkos.size()) - 1;
  char** kokkosArgv = kokkos.data();
  catena::cutjoint::ParallelSession session(&kokkosArgc, &kokkosArgv);
  const bool printer = session.rank() == 0;
  const std::string first = argc > 1 ? argv[1] : "";
  if (first == "--version" || first == "version") {
    if (printer) std::printf("catena %s\n", CATENA_VERSION_STRING);
    return 0;
  }
  if (first == "help" || first == "--help" || first == "-h") {
    if (printer) std::fputs(kUsage, stdout);
    return 0;
  }
  if (first == "--kokkos-help") return 0;  // Kokkos printed its options at start-up
  try {
    const CommandLine cl = parse(argc, argv);
    if (cl.has("help")) {
      if (printer) std::fputs(kUsage, stdout);
      return 0;
    }
    if (cl.command == "run") return runCommand(cl, session);
    if (cl.command == "accel") return accelCommand(cl, session);
    if (cl.command == "info") return infoCommand(cl, session);
    if (cl.command == "compare") return compareCommand(cl, session);
    if (cl.command == "render") return renderCommand(cl);
    if (cl.command == "xdmf") return xdmfCommand(cl);
    if (cl.command == "import") return importCommand(cl);
    return plotCommand(cl);  // parse() knows no other command
  } catch (const UsageError& e) {
    if (printer) std::fprintf(stderr, "catena: %s\n  (catena --help lists the commands and their options)\n", e.message.c_str());
    return 2;
  } catch (const std::exception& e) {
    // every rank sees the same deck and model errors, and one of them says
    // so; a rank that fails alone says it and takes the others down with it,
    // rather than leave them waiting for it in a collective
    if (session.allRanksFail(5.0)) {
      if (printer) std::fprintf(stderr, "catena: %s\n", e.what());
      return 1;
    }
    std::fprintf(stderr, "catena: rank %d of %d: %s\n", session.rank(), session.size(), e.what());
    std::fflush(stderr);
    session.abort(1);
  }
}
