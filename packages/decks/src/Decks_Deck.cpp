#include "Decks_Deck.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <Teuchos_Array.hpp>
#include <Teuchos_XMLParameterListHelpers.hpp>
#include <Teuchos_YamlParameterListHelpers.hpp>

#include "Decks_Compare.hpp"
#include "Decks_Sections.hpp"
#include "Decks_Urdf.hpp"
#include "Dynamics_LoopProjection.hpp"

namespace catena::decks {

using Teuchos::Array;
using Teuchos::ParameterList;

namespace {

const ParameterList& validDeck()
{
  static ParameterList pl = [] {
    ParameterList v("Catena");
    v.set("Title", std::string(""), "a one-line description");
    ParameterList& m = v.sublist("Model");
    m.set("Gravity", doubles({0.0, 0.0, -9.81}), "gravitational acceleration, world frame [m/s^2]");
    m.set("Planar Loop Rows", true,
          "a loop joint whose two bodies the tree keeps in one plane gives Gamma only the constraint rows that act "
          "in that plane (the others repeat the tree's joints); false: every row, the repeats found by rank tests");
    m.sublist("Bodies");
    m.sublist("Joints");
    m.sublist("Generators");
    m.sublist("Loop Joints");
    ParameterList& import = m.sublist("Import", false, "a robot read from another format; the deck's Bodies and Joints add to it and override it");
    import.set("URDF", std::string(""), "URDF file (relative to the deck's folder): its links and joints become bodies and joints");
    ParameterList& loads = m.sublist("Loads");
    loads.sublist("Body Loads");
    loads.sublist("Point-to-Point");

    ParameterList& ti = v.sublist("Time Integration");
    ti.set("Method", std::string("Dormand-Prince 5"), "'Dormand-Prince 5' (adaptive) or 'Runge-Kutta 4' (fixed step)");
    ti.set("Time Step", 1e-3, "RK4 step, or the first trial step of Dormand-Prince [s]");
    ti.set("Final Time", 1.0, "end of the simulation [s]");
    ti.set("Absolute Tolerance", 1e-8, "Dormand-Prince absolute error tolerance");
    ti.set("Relative Tolerance", 1e-8, "Dormand-Prince relative error tolerance");
    ti.set("Max Step", 0.0, "Dormand-Prince largest step, 0 = no limit [s]");
    ti.set("Max Steps", 100000000, "Runge-Kutta 4: the most fixed steps a run may take (Final Time / Time Step)");

    ParameterList& out = v.sublist("Output");
    out.set("File", std::string(""), "results file (default: beside the deck, its name with .h5)");
    out.set("Interval", 0.01, "simulated time between output rows [s]");
    out.set("Flush Interval", 50, "output rows between flushes to disk");
    out.set("Overwrite", false, "replace an existing results file");
    out.set("Progress Interval", 2.0, "wall seconds between progress lines, 0 = silent");
    out.set("Poses", true, "write each body's pose, the cut and loop joints' frames and a simple geometry "
            "(/poses, /visual) with an XDMF file beside the results for ParaView");
    out.set("Max Rows", 10000000, "the most output rows a run may write (Final Time / Interval + 1)");

    v.sublist("Cut Joints").setParameters(validCutJoints());

    ParameterList& cs = v.sublist("Constraint Stabilization");
    cs.set("Baumgarte Alpha", 10.0, "loop joints: damping rate alpha of C'' + 2 alpha C' + beta^2 C = 0 [1/s], 0 = none");
    cs.set("Baumgarte Beta", 10.0, "loop joints: stiffness rate beta [1/s], 0 = none");
    cs.set("Projection", std::string("None"),
           "None, or 'Positions and Velocities': after every step, project the state onto the loop constraints");
    cs.set("Projection Tolerance", 1e-10, "largest loop violation a projection leaves [m, rad; m/s, rad/s]");
    cs.set("Assemble Initial State", true, "project the initial state onto the loop constraints before the run");

    v.sublist("Linear Solver");   // Catena's keys checked in readSolverLists, the rest is Belos'
    v.sublist("Preconditioner");  // "Type" checked in readSolverLists, the rest is Ifpack2's
    v.sublist("Compare");         // checked in readCompare
    return v;
  }();
  return pl;
}

/// Beside the deck: DIR/NAME.xml (.yaml, .yml) -> DIR/NAME.h5.
std::string defaultResultsFile(const std::string& deckFile)
{
  const std::size_t slash = deckFile.find_last_of('/');
  std::string base = deckFile;
  for (const char* ext : {".xml", ".yaml", ".yml"}) {
    const std::size_t n = std::strlen(ext);
    if (base.size() > n + (slash == std::string::npos ? 0 : slash + 1) && base.compare(base.size() - n, n, ext) == 0) {
      base.resize(base.size() - n);
      break;
    }
  }
  return base + ".h5";
}

void readTimeIntegration(const ParameterList& ti, const DeckPath& where, Deck& deck)
{
  try {
    deck.integration.method = dynamics::integrationMethodFromName(ti.get<std::string>("Method"));
  } catch (const std::invalid_argument& e) {
    where.fail(std::string("'Method': ") + e.what());
  }
  deck.integration.timeStep = ti.get<double>("Time Step");
  deck.integration.absTol = ti.get<double>("Absolute Tolerance");
  deck.integration.relTol = ti.get<double>("Relative Tolerance");
  deck.integration.maxStep = ti.get<double>("Max Step");
  deck.finalTime = ti.get<double>("Final Time");
  if (!(deck.integration.timeStep > 0.0)) where.fail("'Time Step' must be positive");
  if (!(deck.finalTime >= 0.0)) where.fail("'Final Time' must be >= 0");
  if (!(deck.integration.absTol > 0.0) || !(deck.integration.relTol > 0.0))
    where.fail("'Absolute Tolerance' and 'Relative Tolerance' must be positive");
  if (deck.integration.maxStep < 0.0) where.fail("'Max Step' must be >= 0");
  // the step count in double: Final Time / Time Step can pass any integer type
  const double steps = std::ceil(deck.finalTime / deck.integration.timeStep);
  const int maxSteps = ti.get<int>("Max Steps");
  if (maxSteps < 1) where.fail("'Max Steps' must be at least 1");
  if (deck.integration.method == dynamics::IntegratorOptions::Method::RungeKutta4 && steps > maxSteps) {
    std::ostringstream os;
    os << "'Final Time' / 'Time Step' = " << deck.finalTime << " / " << deck.integration.timeStep << " = " << steps
       << " steps, more than 'Max Steps' = " << maxSteps << " (raise it to run this)";
    where.fail(os.str());
  }
}

void readOutput(const ParameterList& out, const DeckPath& where, Deck& deck)
{
  deck.output.file = out.get<std::string>("File");
  if (deck.output.file.empty()) deck.output.file = defaultResultsFile(deck.file);
  deck.output.interval = out.get<double>("Interval");
  deck.output.flushInterval = out.get<int>("Flush Interval");
  deck.output.overwrite = out.get<bool>("Overwrite");
  deck.output.progressInterval = out.get<double>("Progress Interval");
  deck.output.poses = out.get<bool>("Poses");
  if (!(deck.output.interval > 0.0)) where.fail("'Interval' must be positive");
  if (deck.output.flushInterval < 1) where.fail("'Flush Interval' must be at least 1");
  if (deck.output.progressInterval < 0.0) where.fail("'Progress Interval' must be >= 0");
  const double rows = std::ceil(deck.finalTime / deck.output.interval - 1e-9) + 1.0;  // in double: no overflow
  const int maxRows = out.get<int>("Max Rows");
  if (maxRows < 1) where.fail("'Max Rows' must be at least 1");
  if (rows > maxRows) {
    std::ostringstream os;
    os << "'Final Time' / 'Interval' = " << deck.finalTime << " / " << deck.output.interval << " makes " << rows
       << " rows, more than 'Max Rows' = " << maxRows << " (raise it, or the interval, to run this)";
    where.fail(os.str());
  }
}

// initial state in model order; neutral / zero where the deck is silent
void initialState(const ModelInput& in, Deck& deck, const DeckPath& where)
{
  const model::Model& m = deck.model;
  deck.q0 = m.neutralConfiguration();
  deck.v0.assign(m.nv(), 0.0);
  for (std::size_t j = 0; j < in.q0.size(); ++j) {
    const int k = m.deckOrder()[j];
    std::copy(in.q0[j].begin(), in.q0[j].end(), deck.q0.begin() + m.qAdr(k));
    std::copy(in.v0[j].begin(), in.v0[j].end(), deck.v0.begin() + m.vAdr(k));
    const model::JointType t = m.joint(k).type;
    if (!model::hasScalarCoordinates(t)) {
      double* quat = deck.q0.data() + m.qAdr(k) + (t == model::JointType::Free ? 3 : 0);
      const double norm = std::sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
      if (!(norm > 1e-12))
        where.sub("Model/Joints").sub(m.joint(k).name).fail("'Initial Position' has a zero quaternion");
      model::normalizeCoordinates(t, deck.q0.data() + m.qAdr(k));
    }
    // a specified joint starts on its motion
    if (m.isPrescribed(k))
      for (int i = 0; i < m.qNum(k); ++i) {
        deck.q0[m.qAdr(k) + i] = m.prescribed()[k].coordinate[i].value(0.0);
        deck.v0[m.vAdr(k) + i] = m.prescribed()[k].coordinate[i].rate(0.0);
      }
  }
}

void readConstraints(const ParameterList& cs, const DeckPath& where, Deck& deck)
{
  ConstraintOptions& c = deck.constraints;
  c.baumgarte.alpha = cs.get<double>("Baumgarte Alpha");
  c.baumgarte.beta = cs.get<double>("Baumgarte Beta");
  if (!(c.baumgarte.alpha >= 0.0) || !(c.baumgarte.beta >= 0.0))
    where.fail("'Baumgarte Alpha' and 'Baumgarte Beta' must be >= 0");
  c.project = getChoice(cs, "Projection", {"None", "Positions and Velocities"}, where) != "None";
  c.projectionTolerance = cs.get<double>("Projection Tolerance");
  if (!(c.projectionTolerance > 0.0)) where.fail("'Projection Tolerance' must be positive");
  c.assembleInitialState = cs.get<bool>("Assemble Initial State");
}

/// Moves the deck's initial state onto the loop constraints (minimum-norm
/// changes of the coordinates and speeds), so that a hand-written deck need
/// not close its loops to machine precision.
void assembleInitialState(Deck& deck, const DeckPath& where)
{
  dynamics::LoopProjector projector(deck.model);
  const double tol = deck.constraints.projectionTolerance;
  const dynamics::LoopViolation left = projector.project(deck.q0.data(), deck.v0.data(), tol, 50);
  if (!(left.position <= 10 * tol) || !(left.velocity <= 10 * tol)) {
    std::ostringstream os;
    os << "the initial state cannot be put on the loop constraints (violation left: " << left.position
       << " in position, " << left.velocity << " in velocity): can these loops close? Check the joint frames "
       << "and 'Initial Position', or set 'Constraint Stabilization/Assemble Initial State' to false";
    where.fail(os.str());
  }
}

/// Model/Import: the robot's Bodies and Joints put into the deck's, whose
/// own entries of the same names override the imported values one by one.
void importModel(ParameterList& m, const DeckPath& mp, const std::string& deckFile)
{
  if (!m.isSublist("Import")) return;
  ParameterList& import = m.sublist("Import");
  validateAndSetDefaults(import, validDeck().sublist("Model").sublist("Import"), mp.sub("Import"));
  std::string urdf = import.get<std::string>("URDF");
  if (urdf.empty()) return;
  const std::size_t slash = deckFile.find_last_of('/');
  if (urdf.front() != '/' && slash != std::string::npos) urdf = deckFile.substr(0, slash + 1) + urdf;
  std::string xml;
  try {
    xml = urdfModelXml(urdf);
  } catch (const DeckError& e) {
    mp.sub("Import").fail(std::string("'URDF': ") + e.what());
  }
  const Teuchos::RCP<ParameterList> robot = Teuchos::getParametersFromXmlString(xml);
  for (const char* section : {"Bodies", "Joints"}) {
    ParameterList merged(section);
    const ParameterList& from = robot->sublist(section);
    ParameterList& deck = m.sublist(section);
    for (auto it = from.begin(); it != from.end(); ++it) {
      ParameterList entry = from.sublist(from.name(it));
      if (deck.isSublist(from.name(it))) entry.setParameters(deck.sublist(from.name(it)));
      else if (deck.isParameter(from.name(it)))
        mp.sub(section).fail("'" + from.name(it) + "' must be a sublist (it overrides the imported one)");
      merged.set(from.name(it), entry);
    }
    for (auto it = deck.begin(); it != deck.end(); ++it)
      if (!merged.isParameter(deck.name(it))) merged.setEntry(deck.name(it), deck.entry(it));
    deck = merged;
  }
}

Deck parseList(ParameterList& top, const std::string& xml, const std::string& file)
{
  const DeckPath root{file, "Catena"};  // Teuchos names the parsed top list ANONYMOUS
  validateAndSetDefaults(top, validDeck(), root);
  Deck deck;
  deck.file = file;
  deck.text = xml;
  deck.title = top.get<std::string>("Title");

  ParameterList& m = top.sublist("Model");
  const DeckPath mp = root.sub("Model");
  importModel(m, mp, file);
  ModelInput in;
  const std::vector<double> g = getArray(m, "Gravity", 3, mp);
  in.builder.setGravity(model::Vec3(g[0], g[1], g[2]));
  in.builder.setPlanarLoopRows(m.get<bool>("Planar Loop Rows"));
  readBodies(m.sublist("Bodies"), mp.sub("Bodies"), in);
  readGenerators(m.sublist("Generators"), mp.sub("Generators"), in);
  readJoints(m.sublist("Joints"), mp.sub("Joints"), in);
  readLoopJoints(m.sublist("Loop Joints"), mp.sub("Loop Joints"), in);
  readLoads(m.sublist("Loads"), mp.sub("Loads"), in);
  try {
    deck.model = in.builder.build();
  } catch (const std::invalid_argument& e) {
    mp.fail(e.what());
  }
  initialState(in, deck, root);
  deck.visualSize.assign(deck.model.nbody(), model::Vec3::Zero());
  for (const auto& [name, size] : in.visualSize) deck.visualSize[deck.model.bodyIndex(name)] = size;
  readTimeIntegration(top.sublist("Time Integration"), root.sub("Time Integration"), deck);
  readOutput(top.sublist("Output"), root.sub("Output"), deck);
  deck.cuts = readCutOptions(top.sublist("Cut Joints"), root.sub("Cut Joints"), deck.model);
  readConstraints(top.sublist("Constraint Stabilization"), root.sub("Constraint Stabilization"), deck);
  if (!deck.model.loopJoints().empty() && deck.constraints.assembleInitialState)
    assembleInitialState(deck, mp.sub("Loop Joints"));
  const SolverLists solver =
      readSolverLists(top.sublist("Linear Solver"), top.sublist("Preconditioner"), root, defaultConvergenceTolerance(deck));
  deck.linearSolver = solver.linearSolver;
  deck.preconditioner = solver.preconditioner;
  deck.compare = std::make_shared<CompareOptions>(readCompare(top.sublist("Compare"), root.sub("Compare"), deck, top.sublist("Cut Joints")));
  return deck;
}

}  // namespace

const ParameterList& validCutJoints()
{
  static const ParameterList cut = [] {
    ParameterList c("Cut Joints");
    c.set("Method", std::string("None"), "None (sequential O(n)), All (full descriptor), List, or Balanced");
    c.set("Joints", Teuchos::Array<std::string>{}, "List: the names of the joints to cut");
    c.set("Subchains", 0, "Balanced: number of subchains, 0 = one per MPI rank");
    c.set("Handle Cost", model::CutSet::kHandleCost, "Balanced: extra work per body of a subchain with distal cuts");
    c.set("Pose Cost", 0.0,
          "Balanced with Subchains = 0 (one per MPI rank): extra work per proximal body of a floating-base subchain "
          "(0 with the state distributed; 0.06 with it on every rank)");
    c.set("Ordering", std::string("Reverse Cuthill-McKee"), "cut joint numbering: Reverse Cuthill-McKee or Natural");
    return c;
  }();
  return cut;
}

CutOptions readCutOptions(const ParameterList& cut, const DeckPath& where, const model::Model& m)
{
  const std::string method = getChoice(cut, "Method", {"None", "All", "List", "Balanced"}, where);
  CutOptions c;
  c.method = method == "None" ? CutOptions::Method::None
             : method == "All" ? CutOptions::Method::All
             : method == "List" ? CutOptions::Method::List : CutOptions::Method::Balanced;
  for (const std::string& name : cut.get<Teuchos::Array<std::string>>("Joints")) {
    const int k = m.jointIndex(name);
    if (k < 0) where.fail("'Joints' names joint '" + name + "', which the model does not have");
    if (m.isPrescribed(k)) where.fail("'Joints': joint '" + name + "' has specified motion and cannot be cut");
    c.joints.push_back(k);
  }
  if (c.method == CutOptions::Method::List && c.joints.empty())
    where.fail("'Method' = 'List' needs the joints to cut in 'Joints'");
  c.subchains = cut.get<int>("Subchains");
  if (c.subchains < 0) where.fail("'Subchains' must be >= 0");
  c.handleCost = cut.get<double>("Handle Cost");
  c.poseCost = cut.get<double>("Pose Cost");
  c.reverseCuthillMcKee =
      getChoice(cut, "Ordering", {"Reverse Cuthill-McKee", "Natural"}, where) == "Reverse Cuthill-McKee";
  return c;
}

double defaultConvergenceTolerance(const Deck& deck)
{
  constexpr double kDefault = 1e-10, kTightest = 1e-12;
  if (deck.model.loopJoints().empty() || deck.integration.method != dynamics::IntegratorOptions::Method::DormandPrince5)
    return kDefault;
  const double integrator = std::min(deck.integration.absTol, deck.integration.relTol);
  return std::clamp(1e-4 * integrator, kTightest, kDefault);
}

SolverLists readSolverLists(ParameterList ls, ParameterList pc, const DeckPath& where, double krylovTolerance)
{
  // Catena's own keys get checked types and defaults; Belos and Ifpack2
  // check the rest when the solver is built
  ParameterList own("Linear Solver");
  own.set("Solver Type", std::string("Pseudo Block CG"), "Direct, Dense, or a Belos solver: Pseudo Block CG, Block CG, GMRES, MINRES, TFQMR, BiCGStab, ...");
  own.set("Hold Order", 1, "warm start: 0, 1 or 2 (zero-, first-, second-order hold of earlier F_c)");
  own.set("Direct Solver", std::string("Sparse LDLT"), "Solver Type = Direct: Sparse LDLT (any ranks) or an Amesos2 solver such as KLU2 (one rank)");
  own.set("Convergence Tolerance", krylovTolerance, "Belos relative residual tolerance");
  own.set("Maximum Iterations", 1000, "Belos iteration limit");
  for (auto it = own.begin(); it != own.end(); ++it) {
    const std::string& name = own.name(it);
    if (ls.isParameter(name)) {
      ParameterList one;
      one.setEntry(name, ls.getEntry(name));
      ParameterList valid;
      valid.setEntry(name, own.getEntry(name));
      validateAndSetDefaults(one, valid, where.sub("Linear Solver"));
      ls.setEntry(name, one.getEntry(name));
    } else {
      ls.setEntry(name, own.getEntry(name));
    }
  }
  if (!(ls.get<double>("Convergence Tolerance") > 0.0))
    where.sub("Linear Solver").fail("'Convergence Tolerance' must be positive");
  if (ls.get<int>("Maximum Iterations") < 1) where.sub("Linear Solver").fail("'Maximum Iterations' must be at least 1");
  const int hold = ls.get<int>("Hold Order");
  if (hold < 0 || hold > 2) where.sub("Linear Solver").fail("'Hold Order' must be 0, 1 or 2, got " + std::to_string(hold));
  // no Type: Catena's RANK LDLT, or RELAXATION where the list gives Ifpack2's
  // relaxation keys, as decks did before (cutjoint::detail::preconditionerType)
  if (!pc.isParameter("Type")) pc.set("Type", std::string(pc.numParams() > 0 ? "RELAXATION" : "RANK LDLT"));
  if (!pc.isType<std::string>("Type")) where.sub("Preconditioner").fail("'Type' must be a string (CUT BLOCKS, RANK LDLT, an Ifpack2 preconditioner name or NONE)");
  return {std::make_shared<ParameterList>(ls), std::make_shared<ParameterList>(pc)};
}

model::CutSet CutOptions::cutSet(const model::Model& m, int ranks) const
{
  model::CutSet s;
  switch (method) {
    case Method::None: s = model::CutSet::none(m); break;
    case Method::All: s = model::CutSet::all(m); break;
    case Method::List: s = model::CutSet::joints(m, joints); break;
    case Method::Balanced: {
      // one subchain per rank: a floating base's rank waits for its parent's
      // state (with the state distributed: the proximal rank pays as much to
      // form it, and the balance does not move) or forms it from the path
      // (with the state on every rank); with an explicit count the cuts stay
      // the same on any rank count
      const bool perRank = subchains == 0 && ranks > 1;
      s = model::CutSet::balanced(m, perRank ? ranks : std::max(subchains, 1), handleCost, perRank ? poseCost : 0.0);
      break;
    }
  }
  if (reverseCuthillMcKee) s.orderReverseCuthillMcKee();
  return s;
}

bool isYamlDeck(const std::string& file)
{
  auto endsWith = [&](const std::string& e) {
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  return endsWith(".yaml") || endsWith(".yml");
}

const ParameterList& validDeckParameters() { return validDeck(); }

Deck parseDeck(const std::string& text, const std::string& file)
{
  checkDeckText(text, file);
  Teuchos::RCP<ParameterList> top;
  const bool yaml = isYamlDeck(file);
  try {
    top = yaml ? Teuchos::getParametersFromYamlString(text) : Teuchos::getParametersFromXmlString(text);
  } catch (const std::exception& e) {
    const std::string reason = teuchosReason(e.what());
    const std::size_t dup = reason.find("duplicate sublist \"");
    if (dup != std::string::npos) {  // Teuchos names the list, and then its policy
      const std::size_t from = dup + 19, to = reason.find('"', from);
      throw DeckError(file + ": two lists in one are both named '" + reason.substr(from, to - from) +
                      "' (two bodies, or two joints, of the same name?)");
    }
    throw DeckError(file + ": not a valid Teuchos ParameterList " + (yaml ? "YAML" : "XML") + " deck: " + reason);
  }
  if (yaml && top->name() != "Catena")
    throw DeckError(file + ": the deck's top list is named '" + top->name() + "', not 'Catena'");
  return parseList(*top, text, file);
}

Deck parseDeckList(const ParameterList& list, const std::string& source)
{
  ParameterList top(list);
  std::ostringstream xml;
  Teuchos::writeParameterListToXmlOStream(list, xml);
  return parseList(top, xml.str(), source);
}

Deck readDeck(const std::string& file)
{
  return parseDeck(readDeckText(file), file);  // YAML or XML by the file's name
}

}  // namespace catena::decks
