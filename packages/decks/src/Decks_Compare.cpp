// "Compare": explicit solver configurations and a cartesian-product sweep.
#include "Decks_Compare.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include <Teuchos_Array.hpp>
#include <Teuchos_ParameterList.hpp>

#include "Decks_Sections.hpp"

namespace catena::decks {

using Teuchos::Array;
using Teuchos::ParameterList;

namespace {

const ParameterList& validCompare()
{
  static const ParameterList v = [] {
    ParameterList c("Compare");
    c.set("File", std::string(""), "CSV table (default: the results file with -compare.csv); catena compare --out overrides it");
    c.set("Plot File", std::string(""), "PNG of iterations and times (default: the CSV file with .png)");
    c.set("Plot", true, "write the PNG (needs /usr/bin/python3 with matplotlib)");
    c.set("Final Time", 0.0, "end of the reference trajectory, 0 = the deck's Final Time [s]");
    c.set("Reference", std::string("Direct"), "what the trajectory is integrated with and errors are measured against: Direct (the deck's Cut Joints, sparse direct solve) or Recursive (the uncut O(n) recursion)");
    c.sublist("Configurations");  // user-named configurations, checked in readConfiguration
    c.sublist("Sweep");           // checked in readSweep
    return c;
  }();
  return v;
}

// a configuration's lists are each optional (left out: the deck's own), so
// they are checked by hand rather than defaulted here
const ParameterList& validConfiguration()
{
  static const ParameterList v = [] {
    ParameterList c("configuration");
    c.sublist("Linear Solver");
    c.sublist("Preconditioner");
    c.sublist("Cut Joints");
    return c;
  }();
  return v;
}

const ParameterList& validSweep()
{
  static const ParameterList v = [] {
    ParameterList s("Sweep");
    s.set("Solver Types", Array<std::string>{}, "Belos solvers (Pseudo Block CG, GMRES, MINRES, BiCGStab, ...), Direct or Dense");
    s.set("Preconditioner Types", Array<std::string>{}, "Jacobi, Gauss-Seidel, Symmetric Gauss-Seidel, Catena's CUT BLOCKS or RANK LDLT, or an Ifpack2 type (ILUT, RILUK, CHEBYSHEV, BLOCK_RELAXATION, NONE); default: the deck's Preconditioner");
    s.set("Hold Orders", Array<int>{}, "warm-start hold orders 0, 1, 2; default: the Sweep's Linear Solver 'Hold Order'");
    s.set("Cut Methods", Array<std::string>{}, "None, All, List, Balanced; default: the method of the Sweep's Cut Joints");
    s.sublist("Linear Solver");    // the base list of every swept solver
    s.sublist("Preconditioners");  // extra Ifpack2 parameters per entry of Preconditioner Types
    s.sublist("Cut Joints");       // the base cut options (default: the deck's)
    return s;
  }();
  return v;
}

bool isDirect(const std::string& solverType) { return solverType == "Direct" || solverType == "Dense"; }

std::string upper(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::string cutLabel(const CutOptions& c)
{
  switch (c.method) {
    case CutOptions::Method::None: return "None";
    case CutOptions::Method::All: return "All";
    case CutOptions::Method::List: return "List (" + std::to_string(c.joints.size()) + ")";
    case CutOptions::Method::Balanced: return c.subchains > 0 ? "Balanced (" + std::to_string(c.subchains) + ")" : "Balanced";
  }
  return "";
}

// the table's labels, from the checked lists
void label(SolverConfiguration& c)
{
  const ParameterList& ls = *c.linearSolver;
  const ParameterList& pc = *c.preconditioner;
  const std::string type = ls.get<std::string>("Solver Type");
  c.solver = type == "Direct" ? "Direct (" + ls.get<std::string>("Direct Solver") + ")" : type;
  c.holdOrder = isDirect(type) ? -1 : ls.get<int>("Hold Order");
  const std::string pt = pc.get<std::string>("Type");
  if (isDirect(type)) c.preconditionerName = "-";
  else if (upper(pt) == "RELAXATION")
    c.preconditionerName = pc.isType<std::string>("relaxation: type") ? pc.get<std::string>("relaxation: type") : "Jacobi";
  else c.preconditionerName = pt;
  c.cutMethod = cutLabel(c.cuts);
}

// an entry of "Preconditioner Types" as an Ifpack2 list: the relaxation
// names stand for RELAXATION with that "relaxation: type"
ParameterList preconditionerOf(const std::string& entry, const ParameterList& extra)
{
  ParameterList pc("Preconditioner");
  if (entry == "Jacobi" || entry == "Gauss-Seidel" || entry == "Symmetric Gauss-Seidel") {
    pc.set("Type", std::string("RELAXATION"));
    pc.set("relaxation: type", entry);
  } else {
    pc.set("Type", upper(entry));  // Catena's solver compares the Ifpack2 names in capitals
  }
  pc.setParameters(extra);
  return pc;
}

SolverConfiguration readConfiguration(ParameterList& c, const std::string& name, const DeckPath& where,
                                      const Deck& deck)
{
  const bool ownSolver = c.isSublist("Linear Solver"), ownPrec = c.isSublist("Preconditioner"),
             ownCuts = c.isSublist("Cut Joints");
  validateAndSetDefaults(c, validConfiguration(), where);
  SolverConfiguration s;
  s.name = name;
  s.path = where.path;
  if (ownCuts) {
    ParameterList& cuts = c.sublist("Cut Joints");
    validateAndSetDefaults(cuts, validCutJoints(), where.sub("Cut Joints"));
    s.cuts = readCutOptions(cuts, where.sub("Cut Joints"), deck.model);
  } else {
    s.cuts = deck.cuts;
  }
  const SolverLists lists = readSolverLists(ownSolver ? c.sublist("Linear Solver") : *deck.linearSolver,
                                            ownPrec ? c.sublist("Preconditioner") : *deck.preconditioner, where,
                                            defaultConvergenceTolerance(deck));
  s.linearSolver = lists.linearSolver;
  s.preconditioner = lists.preconditioner;
  label(s);
  return s;
}

void readSweep(ParameterList& sw, const DeckPath& where, const Deck& deck, const ParameterList& deckCuts,
               std::vector<SolverConfiguration>& out)
{
  const bool ownCuts = sw.isSublist("Cut Joints");
  validateAndSetDefaults(sw, validSweep(), where);
  const auto solverTypes = sw.get<Array<std::string>>("Solver Types");
  const auto precTypes = sw.get<Array<std::string>>("Preconditioner Types");
  const auto holds = sw.get<Array<int>>("Hold Orders");
  auto cutMethods = sw.get<Array<std::string>>("Cut Methods");
  if (solverTypes.empty()) where.fail("'Solver Types' lists no solver (e.g. {Pseudo Block CG, GMRES, Direct})");

  // the base lists that the swept values go into
  const ParameterList& baseSolver = sw.sublist("Linear Solver");
  if (baseSolver.isParameter("Solver Type"))
    where.sub("Linear Solver").fail("'Solver Type' is set by the Sweep's 'Solver Types'");
  if (!holds.empty() && baseSolver.isParameter("Hold Order"))
    where.sub("Linear Solver").fail("'Hold Order' is set by the Sweep's 'Hold Orders'");
  ParameterList baseCuts = deckCuts;
  if (ownCuts) {
    baseCuts = sw.sublist("Cut Joints");
    validateAndSetDefaults(baseCuts, validCutJoints(), where.sub("Cut Joints"));
  }
  if (cutMethods.empty()) cutMethods.push_back(baseCuts.get<std::string>("Method"));
  const ParameterList& extras = sw.sublist("Preconditioners");
  for (auto it = extras.begin(); it != extras.end(); ++it) {
    const std::string& entry = extras.name(it);
    if (!extras.isSublist(entry))
      where.sub("Preconditioners").fail("'" + entry + "' must be a sublist of Ifpack2 parameters");
    if (std::find(precTypes.begin(), precTypes.end(), entry) == precTypes.end())
      where.sub("Preconditioners").fail("'" + entry + "' is not an entry of 'Preconditioner Types'");
  }

  for (const std::string& method : cutMethods) {
    ParameterList cutList = baseCuts;
    cutList.set("Method", method);
    const CutOptions cuts = readCutOptions(cutList, where.sub("Cut Joints"), deck.model);
    for (const std::string& type : solverTypes) {
      const bool direct = isDirect(type);
      // a direct solve has neither preconditioner nor warm start: one configuration per cut set
      const std::vector<std::string> precs =
          direct || precTypes.empty() ? std::vector<std::string>{""} : std::vector<std::string>(precTypes.begin(), precTypes.end());
      const std::vector<int> holdList = direct || holds.empty() ? std::vector<int>{-1} : std::vector<int>(holds.begin(), holds.end());
      for (const std::string& prec : precs)
        for (const int hold : holdList) {
          ParameterList ls = baseSolver;
          ls.set("Solver Type", type);
          if (hold >= 0) ls.set("Hold Order", hold);
          const ParameterList pc = prec.empty() ? *deck.preconditioner
                                   : preconditionerOf(prec, extras.isSublist(prec) ? extras.sublist(prec) : ParameterList());
          SolverConfiguration s;
          s.cuts = cuts;
          const SolverLists lists = readSolverLists(ls, pc, where, defaultConvergenceTolerance(deck));
          s.linearSolver = lists.linearSolver;
          s.preconditioner = lists.preconditioner;
          label(s);
          s.name = type + (direct ? "" : "/" + s.preconditionerName + "/h" + std::to_string(s.holdOrder)) + "/" + method;
          s.path = where.path + " (" + s.name + ")";
          out.push_back(std::move(s));
        }
    }
  }
}

std::string replaceSuffix(const std::string& file, const std::string& suffix, const std::string& with)
{
  const bool has = file.size() >= suffix.size() && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0;
  return (has ? file.substr(0, file.size() - suffix.size()) : file) + with;
}

}  // namespace

CompareOptions readCompare(ParameterList& compare, const DeckPath& where, const Deck& deck,
                           const ParameterList& deckCuts)
{
  validateAndSetDefaults(compare, validCompare(), where);
  CompareOptions o;
  o.file = compare.get<std::string>("File");
  if (o.file.empty()) o.file = replaceSuffix(deck.output.file, ".h5", "-compare.csv");
  o.plotFile = compare.get<std::string>("Plot File");
  if (o.plotFile.empty()) o.plotFile = replaceSuffix(o.file, ".csv", ".png");
  o.plot = compare.get<bool>("Plot");
  o.finalTime = compare.get<double>("Final Time");
  if (!(o.finalTime >= 0.0)) where.fail("'Final Time' must be >= 0");

  const std::string reference = getChoice(compare, "Reference", {"Direct", "Recursive"}, where);
  // closed loops need the hybrid method; otherwise an uncut deck is compared with the recursion
  const bool loops = !deck.model.loopJoints().empty();
  if (loops && reference == "Recursive")
    where.fail("'Reference' = 'Recursive': the model has loop-closing joints, which only the hybrid method "
               "handles; use 'Direct'");
  o.recursiveReference = !loops && (reference == "Recursive" || deck.cuts.method == CutOptions::Method::None);
  {
    ParameterList direct("Linear Solver");
    direct.set("Solver Type", std::string("Direct"));
    direct.set("Direct Solver", std::string("Sparse LDLT"));
    o.reference.name = "reference";
    o.reference.path = where.path;
    o.reference.cuts = deck.cuts;
    const SolverLists lists = readSolverLists(direct, *deck.preconditioner, where, defaultConvergenceTolerance(deck));
    o.reference.linearSolver = lists.linearSolver;
    o.reference.preconditioner = lists.preconditioner;
    label(o.reference);
  }

  ParameterList& configs = compare.sublist("Configurations");
  for (auto it = configs.begin(); it != configs.end(); ++it) {
    const std::string& name = configs.name(it);
    if (!configs.isSublist(name))
      where.sub("Configurations").fail("'" + name + "' must be a sublist (a configuration with 'Linear Solver', 'Preconditioner' and 'Cut Joints')");
    o.configurations.push_back(readConfiguration(configs.sublist(name), name, where.sub("Configurations").sub(name), deck));
  }
  ParameterList& sweep = compare.sublist("Sweep");
  if (sweep.numParams() > 0) readSweep(sweep, where.sub("Sweep"), deck, deckCuts, o.configurations);

  std::set<std::string> names;
  for (const SolverConfiguration& c : o.configurations)
    if (!names.insert(c.name).second) where.fail("two configurations are named '" + c.name + "'");
  return o;
}

}  // namespace catena::decks
