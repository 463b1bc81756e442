// catena compare DECK.xml [--out FILE.csv] [--plot FILE.png] [--no-plot] [--quiet]
//
// Compares the deck's solver configurations ("Compare", docs/input-decks.md)
// on one trajectory, so every configuration sees the same states: the deck's
// time integration is run once with the reference (the hybrid method on the
// deck's cut set with a sparse direct solve of Gamma, or the uncut O(n)
// recursion), recording the state of every dynamics evaluation, stages and
// rejected trial steps included; then each configuration evaluates the
// hybrid method at those states, in order, so its warm starts see the
// history they would see in a run. Iterations, times, residuals and the
// q-double-dot error against the reference go to a table on stdout, a CSV
// file and a PNG. A configuration that does not
// converge is reported as failed and the others still run; a parameter error
// in one stops the command with its deck path.
//
// Under mpirun every rank integrates the reference (collectively, or each
// the same recursion) and evaluates each configuration collectively; rank 0
// prints and writes. A configuration whose cut set has fewer subchains than
// ranks is skipped.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <Teuchos_ParameterListExceptions.hpp>

#include "CutJoint_Parallel.hpp"
#include "Decks_Compare.hpp"
#include "Decks_Validation.hpp"
#include "Driver_Commands.hpp"
#include "Driver_Compare.hpp"
#include "Catena_Evaluator.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::driver {

using component::Evaluator;
using component::makeEvaluator;
using component::makeHybridEvaluator;

namespace {

using clock = std::chrono::steady_clock;
using decks::SolverConfiguration;

double since(clock::time_point start) { return std::chrono::duration<double>(clock::now() - start).count(); }

/// The states of every evaluation along the reference trajectory.
struct ReferenceTrajectory {
  int nq = 0, nv = 0;
  std::vector<double> t;    ///< (evaluations)
  std::vector<double> x;    ///< (evaluations x (nq + nv)): q, then v
  std::vector<double> qdd;  ///< (evaluations x nv)
  double maxQdd = 0.0;      ///< max |qdd| over the trajectory: the scale of the errors
  double seconds = 0.0;     ///< wall time of the reference's evaluations
  dynamics::IntegratorStats stats;

  std::size_t size() const { return t.size(); }
  const double* q(std::size_t i) const { return x.data() + i * (nq + nv); }
  const double* v(std::size_t i) const { return q(i) + nq; }
  const double* accelerations(std::size_t i) const { return qdd.data() + i * nv; }
};

/// Another evaluator, recording every state it is asked about.
class RecordingDynamics : public dynamics::DynamicsEvaluator {
public:
  RecordingDynamics(const model::Model& m, dynamics::DynamicsEvaluator& inner, ReferenceTrajectory& record)
      : inner_(inner), record_(record)
  {
    record_.nq = m.nq();
    record_.nv = m.nv();
  }
  void accelerations(double t, const double* q, const double* v, double* qdd) override
  {
    // a reference that does not fit in memory should say so, not swap
    constexpr double kMaxBytes = 4.0 * (1ull << 30);
    const double bytes = double(record_.size() + 1) * double(2 * record_.nv + record_.nq + 1) * sizeof(double);
    if (bytes > kMaxBytes)
      throw std::runtime_error("the reference trajectory needs more than 4 GiB after " + std::to_string(record_.size()) +
                               " evaluations; shorten Compare/'Final Time'");
    const auto start = clock::now();
    inner_.accelerations(t, q, v, qdd);
    record_.seconds += since(start);
    record_.t.push_back(t);
    record_.x.insert(record_.x.end(), q, q + record_.nq);
    record_.x.insert(record_.x.end(), v, v + record_.nv);
    record_.qdd.insert(record_.qdd.end(), qdd, qdd + record_.nv);
    for (int i = 0; i < record_.nv; ++i) record_.maxQdd = std::max(record_.maxQdd, std::abs(qdd[i]));
  }
  const dynamics::BodyKinematics& kinematics() const override { return inner_.kinematics(); }
  const std::vector<double>& drivingForces() const override { return inner_.drivingForces(); }

private:
  dynamics::DynamicsEvaluator& inner_;
  ReferenceTrajectory& record_;
};

/// A progress line on stderr every `interval` wall seconds (rank 0, unless quiet).
class Progress {
public:
  Progress(bool enabled, double interval)
      : enabled_(enabled && interval > 0.0), interval_(interval), tty_(isatty(STDERR_FILENO)), last_(clock::now())
  {
  }
  template <class Line>
  void update(Line line)
  {
    if (!enabled_ || since(last_) < interval_) return;
    last_ = clock::now();
    std::fprintf(stderr, "%scatena compare: %s%s", tty_ ? "\r" : "", line().c_str(), tty_ ? "   " : "\n");
    shown_ = true;
  }
  /// ends a \r line before other output
  void finish()
  {
    if (shown_ && tty_) std::fputc('\n', stderr);
    shown_ = false;
  }

private:
  bool enabled_;
  double interval_;
  bool tty_, shown_ = false;
  clock::time_point last_;
};

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0)
{
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

bool tooFewSubchains(const Evaluator& ev, const ParallelSession& session)
{
  return static_cast<int>(ev.cuts->subchains().size()) < session.size();
}

Evaluator referenceEvaluator(const decks::Deck& deck, const ParallelSession& session)
{
  const decks::CompareOptions& o = *deck.compare;
  if (o.recursiveReference) {
    Evaluator e;
    e.dynamics = std::make_unique<dynamics::RecursiveDynamics>(deck.model);
    e.description = "the uncut O(n) recursion";
    return e;
  }
  Evaluator e = makeHybridEvaluator(deck.model, o.reference.cuts, *o.reference.linearSolver, *o.reference.preconditioner,
                                    deck.constraints, session);
  if (tooFewSubchains(e, session))
    throw decks::DeckError(deck.file + ": " + o.reference.path + ": the reference, the deck's Cut Joints with a direct "
                           "solve, has " + std::to_string(e.cuts->subchains().size()) + " subchains for " +
                           std::to_string(session.size()) + " ranks; give Cut Joints more 'Subchains' or set "
                           "'Reference' to 'Recursive'");
  e.description = "the hybrid method on the deck's cuts (" + std::to_string(e.cuts->cuts().size()) + " cuts, " +
                  std::to_string(e.cuts->subchains().size()) + " subchains) with a sparse direct solve";
  return e;
}

ReferenceTrajectory integrateReference(const decks::Deck& deck, Evaluator& reference, double finalTime,
                                       Progress& progress)
{
  ReferenceTrajectory ref;
  RecordingDynamics recorder(deck.model, *reference.dynamics, ref);
  dynamics::Integrator integ(deck.model, recorder, deck.integration);
  std::vector<double> x = deck.q0;
  x.insert(x.end(), deck.v0.begin(), deck.v0.end());
  double t = 0.0;
  // advance in output intervals, for the progress line
  const long slices = std::max(1L, static_cast<long>(std::ceil(finalTime / deck.output.interval - 1e-9)));
  for (long i = 1; i <= slices; ++i) {
    integ.advance(t, x, std::min(finalTime, i * deck.output.interval));
    progress.update([&] {
      return format("reference: t = %.4g of %g s (%.0f%%), %.0f evaluations", t, finalTime,
                    100.0 * t / std::max(finalTime, 1e-300), double(ref.size()));
    });
  }
  ref.stats = integ.stats();
  return ref;
}

// Parameter errors (names, types, values that Catena, Belos or Ifpack2
// reject) are the user's to fix: they stop the command. Anything else a
// configuration throws is a numerical failure, reported in its row.
bool isParameterError(const std::exception& e)
{
  return dynamic_cast<const std::invalid_argument*>(&e) || dynamic_cast<const Teuchos::Exceptions::InvalidParameter*>(&e);
}

// Teuchos' messages run over many lines, starting with a source location
std::string oneLine(const std::string& what)
{
  std::istringstream in(what);
  std::string line, out;
  while (std::getline(in, line)) {
    const std::size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos) continue;
    line = line.substr(a);
    if (line.rfind("/", 0) == 0 || line.rfind("Throw number", 0) == 0 || line.rfind("Throw test", 0) == 0) continue;
    out += (out.empty() ? "" : " ") + line;
  }
  return out.empty() ? what : out;
}

[[noreturn]] void failConfiguration(const decks::Deck& deck, const SolverConfiguration& c, const std::exception& e)
{
  throw decks::DeckError(deck.file + ": " + c.path + ": " + oneLine(e.what()));
}

// builds every configuration and evaluates it once at the initial state,
// so a misspelled Belos or Ifpack2 parameter stops the command before the
// reference is integrated
void checkConfigurations(const decks::Deck& deck, const ParallelSession& session)
{
  std::vector<double> qdd(deck.model.nv());
  for (const SolverConfiguration& c : deck.compare->configurations) {
    try {
      Evaluator ev = makeHybridEvaluator(deck.model, c.cuts, *c.linearSolver, *c.preconditioner, deck.constraints, session);
      if (tooFewSubchains(ev, session)) continue;
      ev.dynamics->accelerations(0.0, deck.q0.data(), deck.v0.data(), qdd.data());
    } catch (const std::exception& e) {
      if (isParameterError(e)) failConfiguration(deck, c, e);
    }
  }
}

ConfigurationResult replay(const decks::Deck& deck, const SolverConfiguration& c, const ReferenceTrajectory& ref,
                           const ParallelSession& session, Progress& progress, const std::string& tag)
{
  ConfigurationResult r;
  r.config = &c;
  Evaluator ev;
  try {
    ev = makeHybridEvaluator(deck.model, c.cuts, *c.linearSolver, *c.preconditioner, deck.constraints, session);
  } catch (const std::exception& e) {
    failConfiguration(deck, c, e);  // checkConfigurations built it already: only parameter errors come here
  }
  r.subchains = static_cast<int>(ev.cuts->subchains().size());
  r.rows = ev.cuts->rowCount();
  if (tooFewSubchains(ev, session)) {
    r.status = ConfigurationResult::Status::Skipped;
    r.message = std::to_string(r.subchains) + " subchain" + (r.subchains == 1 ? "" : "s") + " for " +
                std::to_string(session.size()) + " ranks: every rank needs one";
    return r;
  }
  std::vector<double> qdd(deck.model.nv());
  const double scale = ref.maxQdd > 0.0 ? ref.maxQdd : 1.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const auto start = clock::now();
    try {
      ev.dynamics->accelerations(ref.t[i], ref.q(i), ref.v(i), qdd.data());
    } catch (const std::exception& e) {
      if (isParameterError(e)) failConfiguration(deck, c, e);
      r.status = ConfigurationResult::Status::Failed;
      r.message = "at evaluation " + std::to_string(i + 1) + " of " + std::to_string(ref.size()) + " (t = " +
                  format("%.6g", ref.t[i]) + " s): " + oneLine(e.what());
      break;
    }
    const double seconds = since(start);
    if (i == 0) {
      r.setupSeconds = seconds;
    } else {
      r.evaluationSeconds += seconds;
      r.solveSeconds += ev.solver->lastSeconds();
    }
    ++r.evaluations;
    const double* want = ref.accelerations(i);
    for (int j = 0; j < deck.model.nv(); ++j) r.maxQddError = std::max(r.maxQddError, std::abs(qdd[j] - want[j]) / scale);
    if (ev.trilinos) r.maxIterations = std::max(r.maxIterations, ev.trilinos->stats().iterations);
    progress.update([&] {
      return tag + " " + c.name + ": " + format("%.0f of %.0f evaluations (%.0f%%)", double(i + 1), double(ref.size()),
                                                100.0 * double(i + 1) / double(ref.size()));
    });
  }
  if (ev.trilinos) {
    const cutjoint::SolveStats& st = ev.trilinos->stats();
    r.solves = st.solves;
    r.totalIterations = st.totalIterations;
    r.maxResidual = st.solves > 0 ? st.maxResidual : -1.0;
  } else if (r.rows > 0) {
    r.solves = r.evaluations;  // the dense LDL^T: one exact solve per evaluation, residual not measured
  }
  return r;
}

}  // namespace

int compareCommand(const CommandLine& cl, const ParallelSession& session)
{
  if (cl.args.size() != 1) throw UsageError{"compare needs one deck file"};
  const decks::Deck deck = readDeckEverywhere(cl.args[0], session);
  const decks::CompareOptions& options = *deck.compare;
  if (options.configurations.empty())
    throw decks::DeckError(deck.file + ": Catena/Compare: no solver configurations to compare (give "
                           "'Configurations' or a 'Sweep'; see docs/input-decks.md)");
  const bool root = session.rank() == 0;
  const bool quiet = cl.has("quiet") || !root;
  const std::string csv = cl.value("out", options.file);
  // --out moves the plot along with the table unless --plot names it
  const bool csvSuffix = csv.size() > 4 && csv.compare(csv.size() - 4, 4, ".csv") == 0;
  const std::string pngFile = cl.has("plot") ? cl.value("plot")
                              : cl.has("out") ? (csvSuffix ? csv.substr(0, csv.size() - 4) : csv) + ".png"
                                              : options.plotFile;
  const bool plot = options.plot && !cl.has("no-plot");
  if (plot) requireImageFile(pngFile, cl.has("plot") ? "--plot" : "the plot");
  if (csv == deck.file) throw UsageError{"--out '" + csv + "' is the deck itself"};
  const double finalTime = options.finalTime > 0.0 ? options.finalTime : deck.finalTime;
  Progress progress(!quiet, deck.output.progressInterval);

  // rank 0 opens the table first: an unwritable path is refused before any work
  std::ofstream table;
  std::string openError;
  if (root) {
    table.open(csv);
    if (!table) openError = csv + ": cannot open the comparison table for writing";
  }
  if (session.max(openError.empty() ? 0 : 1) != 0) throw std::runtime_error(openError);

  checkConfigurations(deck, session);
  const auto start = clock::now();
  Evaluator reference = referenceEvaluator(deck, session);
  const ReferenceTrajectory ref = integrateReference(deck, reference, finalTime, progress);
  progress.finish();
  if (root) {
    const char* stepper = deck.integration.method == dynamics::IntegratorOptions::Method::RungeKutta4
                              ? "Runge-Kutta 4" : "Dormand-Prince 5";
    std::printf("%s: %d bodies, %d dof; %zu solver configurations on %d rank%s\n", deck.file.c_str(),
                deck.model.nbody(), deck.model.nv(), options.configurations.size(), session.size(),
                session.size() == 1 ? "" : "s");
    std::printf("reference: %s to t = %g s, %lld steps (%lld rejected), %zu evaluations with %s (%.3g us each); "
                "max |qdd| = %.4g\n\n",
                stepper, finalTime, static_cast<long long>(ref.stats.steps), static_cast<long long>(ref.stats.rejected),
                ref.size(), reference.description.c_str(), 1e6 * ref.seconds / std::max<std::size_t>(1, ref.size()),
                ref.maxQdd);
  }

  std::vector<ConfigurationResult> results;
  const std::size_t n = options.configurations.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::string tag = "[" + std::to_string(k + 1) + "/" + std::to_string(n) + "]";
    results.push_back(replay(deck, options.configurations[k], ref, session, progress, tag));
  }
  progress.finish();
  if (!root) return 0;

  printTable(stdout, results);
  writeCsv(table, csv, results);
  table.close();
  std::fflush(stdout);
  if (plot) plotCsv(csv, pngFile);
  std::printf("\ntable in %s%s", csv.c_str(), plot ? (", plot in " + pngFile).c_str() : "");
  const auto count = [&](ConfigurationResult::Status s) {
    return std::count_if(results.begin(), results.end(), [&](const ConfigurationResult& r) { return r.status == s; });
  };
  std::printf("; %zu ok, %zu failed, %zu skipped; wall %.1f s\n", static_cast<std::size_t>(count(ConfigurationResult::Status::Ok)),
              static_cast<std::size_t>(count(ConfigurationResult::Status::Failed)),
              static_cast<std::size_t>(count(ConfigurationResult::Status::Skipped)), since(start));
  return 0;
}

}  // namespace catena::driver
