// catena: run, inspect and time multibody input decks.
#include <cstdio>
#include <cstring>
#include <exception>

#include <catena/version.hpp>

#include "CutJoint_Parallel.hpp"
#include "Driver_Commands.hpp"

namespace {

const char* kUsage =
    "usage: catena <command> [options]\n"
    "  run DECK.xml [--output FILE] [--overwrite] [--quiet] [--method M]\n"
    "                          simulate and write the results (HDF5)\n"
    "  accel DECK.xml [--method M] [--repeat K]\n"
    "                          print qdd at the initial state (deck joint order)\n"
    "  info DECK.xml           summarize the model\n"
    "  info --valid-parameters print every deck parameter with its default and doc (XML)\n"
    "  compare DECK.xml [--out FILE.csv] [--plot FILE.png] [--no-plot] [--quiet]\n"
    "                          run the deck's Compare solver configurations on one\n"
    "                          trajectory: iterations, times, errors (table, CSV, PNG)\n"
    "  plot RESULTS.h5 [-o OUT.png] [--coords a.q0,b.q0]\n"
    "                          plot energy and coordinates to PNG\n"
    "  --version, -h, --help\n"
    "Decks are Teuchos ParameterList XML, or YAML (DECK.yaml, DECK.yml).\n"
    "methods: auto (default: hybrid when the deck cuts joints or under mpirun),\n"
    "         recursive (sequential O(n)), mass-matrix (O(n^3)), hybrid (cut joints)\n";

catena::driver::CommandLine parse(int argc, char** argv)
{
  catena::driver::CommandLine cl;
  if (argc < 2) throw catena::driver::UsageError{"no command given"};
  cl.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) == 0 || a == "-o") {
      const std::string name = a == "-o" ? "output" : a.substr(2);
      const bool flag = name == "overwrite" || name == "quiet" || name == "help" || name == "no-plot" ||
                        name == "valid-parameters" || name == "version";
      if (flag) {
        cl.options.emplace_back(name, "");
      } else {
        if (i + 1 >= argc) throw catena::driver::UsageError{"option " + a + " needs a value"};
        cl.options.emplace_back(name, argv[++i]);
      }
    } else {
      cl.args.push_back(a);
    }
  }
  return cl;
}

}  // namespace

int main(int argc, char** argv)
{
  using namespace catena::driver;
  catena::cutjoint::ParallelSession session(&argc, &argv);
  const bool printer = session.rank() == 0;
  try {
    const CommandLine cl = parse(argc, argv);
    if (cl.command == "--version" || cl.command == "version") {
      if (printer) std::printf("catena %s\n", CATENA_VERSION_STRING);
      return 0;
    }
    if (cl.command == "help" || cl.command == "--help" || cl.command == "-h" || cl.has("help")) {
      if (printer) std::fputs(kUsage, stdout);
      return 0;
    }
    if (cl.command == "run") return runCommand(cl, session);
    if (cl.command == "accel") return accelCommand(cl, session);
    if (cl.command == "info") return infoCommand(cl, session);
    if (cl.command == "compare") return compareCommand(cl, session);
    if (cl.command == "plot") return plotCommand(cl);
    throw UsageError{"unknown command '" + cl.command + "'"};
  } catch (const UsageError& e) {
    if (printer) std::fprintf(stderr, "catena: %s\n%s", e.message.c_str(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    // every rank sees the same deck and model errors; one of them says so
    if (printer) std::fprintf(stderr, "catena: %s\n", e.what());
    return 1;
  }
}
