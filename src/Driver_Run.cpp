// catena run DECK.xml [--output FILE] [--overwrite] [--quiet] [--method M]
//
// Simulates the deck and writes the time history to HDF5, with a progress
// line on stderr. The results file is created before the first step, so an
// existing file is refused before any work is done; on an error or an
// interrupt the rows already flushed stay readable and /status says why.
// Under mpirun every rank sweeps its subchains and integrates their share
// of the state (all of it where the deck projects onto loop constraints);
// rank 0 gathers the shares at output times and writes the file.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>

#include "CutJoint_Gather.hpp"
#include "CutJoint_Parallel.hpp"
#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"
#include "Driver_Evaluators.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_LoopProjection.hpp"
#include "Results_Writer.hpp"

namespace catena::driver {

namespace {

std::atomic<bool> g_interrupted{false};
void onSignal(int) { g_interrupted = true; }

using clock = std::chrono::steady_clock;

// ids of the standard series, defined once
struct Series {
  int time, q, v, qdd, kinetic, potential, total, linear, angular;
  int steps, rejected, stepSize, evaluations, wall, drive = -1;
  int loads = -1, iterations = -1, residual = -1, condition = -1, solves = -1, singular = -1;
  int positionViolation = -1, velocityViolation = -1;
};

Series defineSeries(results::ResultsWriter& w, const model::Model& m, const Evaluator& e)
{
  using results::Layout;
  Series s;
  s.time = w.defineSeries("time", 1, "simulated time", "s");
  s.q = w.defineSeries("q", m.nq(), "joint coordinates, model order (see /model/coordinate_names)", "m, rad, quaternion", Layout::Matrix);
  s.v = w.defineSeries("v", m.nv(), "generalized speeds, model order (see /model/speed_names)", "m/s, rad/s", Layout::Matrix);
  s.qdd = w.defineSeries("qdd", m.nv(), "generalized accelerations", "m/s^2, rad/s^2", Layout::Matrix);
  s.kinetic = w.defineSeries("energy/kinetic", 1, "kinetic energy", "J");
  s.potential = w.defineSeries("energy/potential", 1, "potential energy: gravity, joint springs, point-to-point springs and tensions", "J");
  s.total = w.defineSeries("energy/total", 1, "kinetic plus potential energy", "J");
  s.linear = w.defineSeries("momentum/linear", 3, "linear momentum, world frame", "kg m/s");
  s.angular = w.defineSeries("momentum/angular", 3, "angular momentum about the world origin", "kg m^2/s");
  s.steps = w.defineSeries("stats/steps", 1, "accepted integration steps so far", "");
  s.rejected = w.defineSeries("stats/rejected_steps", 1, "rejected trial steps so far", "");
  s.stepSize = w.defineSeries("stats/step_size", 1, "last accepted step", "s");
  s.evaluations = w.defineSeries("stats/evaluations", 1, "dynamics evaluations so far", "");
  s.wall = w.defineSeries("stats/wall_time", 1, "wall-clock time since the start", "s");
  if (m.prescribedSpeedCount() > 0)
    s.drive = w.defineSeries("joints/driving_force", m.nv(), "generalized force that specified joints need (0 elsewhere)", "N, N m", Layout::Matrix);
  if (e.hybrid && e.cuts->rowCount() > 0) {
    s.loads = w.defineSeries("cuts/loads", e.cuts->rowCount(), "F_c: constraint load measure numbers of the cut joints (eq. 35), columns as /cuts/row_names", "N, N m", Layout::Matrix);
    std::vector<std::string> rows;
    for (const model::CutJoint& c : e.cuts->cuts())
      for (int r = 0; r < c.rows; ++r) rows.push_back(c.name + ".lambda" + std::to_string(r) + (c.isLoop() ? " (loop)" : ""));
    w.writeLabels("cuts/row_names", rows, "cut joint and load measure number of each column of /cuts/loads (chi-projected, eq. 32)");
  }
  if (e.trilinos) {
    s.iterations = w.defineSeries("solver/iterations", 1, "mean iterations per Gamma F_c = Psi solve since the last row", "");
    s.residual = w.defineSeries("solver/residual", 1, "largest relative residual of the solves since the last row", "");
    s.condition = w.defineSeries("solver/condition", 1, "Belos' condition estimate of the last solve (-1: not estimated)", "");
    s.solves = w.defineSeries("solver/solves", 1, "solves so far", "");
  }
  if (e.solver && e.cuts->hasLoops())
    s.singular = w.defineSeries("solver/singular_solves", 1, "solves so far that found Gamma singular (minimum-norm solution used)", "");
  if (e.hybrid && e.cuts->hasLoops()) {
    s.positionViolation = w.defineSeries("constraints/position_violation", 1,
                                         "largest loop-joint pose violation |chi e| over the loop joints", "m, rad");
    s.velocityViolation = w.defineSeries("constraints/velocity_violation", 1,
                                         "largest loop-joint velocity violation |chi V_rel| over the loop joints", "m/s, rad/s");
  }
  return s;
}

// solver statistics between two rows
struct SolverWindow {
  long long solves = 0, iterations = 0;
};

/// The largest loop violations over every rank's loop joints.
struct LoopViolations {
  double position = 0.0, velocity = 0.0;
};

void writeSolverColumns(results::ResultsWriter& w, const Series& s, Evaluator& ev, const std::vector<double>& lambda,
                        const LoopViolations& violations, SolverWindow& window)
{
  if (s.loads >= 0) w.set(s.loads, lambda.data());
  if (ev.trilinos) {
    const cutjoint::SolveStats& st = ev.trilinos->stats();
    const long long solves = st.solves - window.solves, its = st.totalIterations - window.iterations;
    w.set(s.iterations, solves > 0 ? double(its) / double(solves) : 0.0);
    w.set(s.residual, st.residual);
    w.set(s.condition, st.condition);
    w.set(s.solves, double(st.solves));
    window.solves = st.solves;
    window.iterations = st.totalIterations;
  }
  if (s.singular >= 0) w.set(s.singular, double(ev.cutSolver->singularSolves()));
  if (s.positionViolation >= 0) {
    w.set(s.positionViolation, violations.position);
    w.set(s.velocityViolation, violations.velocity);
  }
}

/// One output row: qdd at the row's state (an evaluation on every rank),
/// gathered to rank 0 where each rank holds a share, energies and momenta
/// from every body's kinematics, and the series. Returns whether the
/// energy is finite (the same answer on every rank).
class RowWriter {
public:
  RowWriter(results::ResultsWriter* w, const Series& s, const model::Model& m, Evaluator& ev,
            const dynamics::StatePartition& share, const ParallelSession& session)
      : w_(w), s_(s), m_(m), ev_(ev), share_(share), session_(session)
  {
    x_.q.assign(m.nq(), 0.0);
    x_.v.assign(m.nv(), 0.0);
    x_.qdd.assign(m.nv(), 0.0);
    x_.drive.assign(m.nv(), 0.0);
    if (ev.hybrid) x_.lambda.assign(ev.cuts->rowCount(), 0.0);
    if (ev.distributed && session.rank() == 0) whole_ = std::make_unique<dynamics::RecursiveDynamics>(m);
  }

  bool write(double t, const std::vector<double>& x, const dynamics::IntegratorStats& st, double wall,
             double& totalEnergy)
  {
    dynamics::DynamicsEvaluator& dyn = *ev_.dynamics;
    share_.scatter(x.data(), x_.q.data(), x_.v.data());
    dyn.accelerations(t, x_.q.data(), x_.v.data(), x_.qdd.data());
    x_.drive = dyn.drivingForces();
    if (ev_.hybrid) {
      x_.lambda = ev_.hybrid->cutLoads();
      // each rank's over the loop joints its subchains touch
      violations_.position = session_.max(ev_.hybrid->positionViolation());
      violations_.velocity = session_.max(ev_.hybrid->velocityViolation());
    }
    const dynamics::BodyKinematics* kin = &dyn.kinematics();
    if (ev_.distributed) {
      cutjoint::gatherShares(session_, m_, *ev_.cuts, share_.bodies(), ev_.hybrid->ownedRowCuts(), x_);
      if (whole_) kin = &whole_->kinematicsAt(x_.q.data(), x_.v.data());
    }
    double energy = 0.0;
    if (!ev_.distributed || whole_) {
      const dynamics::Energy e = dynamics::computeEnergy(m_, x_.q.data(), *kin);
      energy = totalEnergy = e.total();
      if (w_) writeSeries(t, e, dynamics::computeMomentum(m_, *kin), st, wall);
    }
    return session_.max(std::isfinite(energy) ? 0 : 1) == 0;
  }

private:
  void writeSeries(double t, const dynamics::Energy& e, const dynamics::Momentum& p, const dynamics::IntegratorStats& st,
                   double wall)
  {
    results::ResultsWriter& w = *w_;
    w.beginRow();
    writeSolverColumns(w, s_, ev_, x_.lambda, violations_, window_);
    w.set(s_.time, t);
    w.set(s_.q, x_.q.data());
    w.set(s_.v, x_.v.data());
    w.set(s_.qdd, x_.qdd.data());
    w.set(s_.kinetic, e.kinetic);
    w.set(s_.potential, e.potential);
    w.set(s_.total, e.total());
    w.set(s_.linear, p.linear.data());
    w.set(s_.angular, p.angular.data());
    w.set(s_.steps, static_cast<double>(st.steps));
    w.set(s_.rejected, static_cast<double>(st.rejected));
    w.set(s_.stepSize, st.lastStep);
    w.set(s_.evaluations, static_cast<double>(st.evaluations));
    w.set(s_.wall, wall);
    if (s_.drive >= 0) w.set(s_.drive, x_.drive.data());
    w.endRow();
  }

  results::ResultsWriter* w_;  ///< rank 0's; null elsewhere
  const Series& s_;
  const model::Model& m_;
  Evaluator& ev_;
  const dynamics::StatePartition& share_;
  const ParallelSession& session_;
  cutjoint::SharedInstant x_;
  std::unique_ptr<dynamics::RecursiveDynamics> whole_;  ///< rank 0's kinematics of every body (distributed)
  LoopViolations violations_;
  SolverWindow window_;
};

std::string seconds(double s)
{
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

}  // namespace

int runCommand(const CommandLine& cl, const ParallelSession& session)
{
  if (cl.args.size() != 1) throw UsageError{"run needs one deck file"};
  decks::Deck deck = readDeckEverywhere(cl.args[0], session);
  const model::Model& m = deck.model;
  const bool root = session.rank() == 0;
  const bool quiet = cl.has("quiet") || deck.output.progressInterval <= 0.0 || !root;

  // the projection onto the loop constraints moves the whole state at once
  const bool projects = deck.constraints.project && !m.loopJoints().empty();
  Evaluator ev = makeEvaluator(deck, cl.value("method", "auto"), session, /*distributeState=*/!projects);

  // rank 0 creates the file first: an existing one is refused before any work
  results::ResultsWriter::Options wo;
  wo.path = cl.value("output", deck.output.file);
  wo.overwrite = deck.output.overwrite || cl.has("overwrite");
  wo.flushInterval = deck.output.flushInterval;
  std::unique_ptr<results::ResultsWriter> writer;
  std::string openError;
  if (root) {
    try {
      writer = std::make_unique<results::ResultsWriter>(wo, m, deck.text, deck.file);
    } catch (const std::exception& ex) {
      openError = ex.what();
    }
  }
  if (session.max(openError.empty() ? 0 : 1) != 0) throw std::runtime_error(openError);
  Series series{};
  if (writer) series = defineSeries(*writer, m, ev);

  // each rank integrates its share of the state (all of it unless distributed)
  const dynamics::StatePartition share =
      ev.distributed ? dynamics::StatePartition(m, ev.hybrid->ownedBodies()) : dynamics::StatePartition(m);
  std::function<double(double)> maxOverRanks;
  if (ev.distributed) maxOverRanks = [&session](double x) { return session.max(x); };
  dynamics::Integrator integ(m, *ev.dynamics, deck.integration, share, maxOverRanks);
  dynamics::LoopProjector projector(m);
  if (deck.constraints.project && !m.loopJoints().empty()) {
    if (!share.whole()) throw std::logic_error("loop projection needs the whole state on every rank");
    integ.setStepHook([&](double, std::vector<double>& xs) {
      projector.project(xs.data(), xs.data() + m.nq(), deck.constraints.projectionTolerance);
    });
  }
  std::vector<double> x(share.size());
  share.gather(deck.q0.data(), deck.v0.data(), x.data());
  RowWriter rowWriter(writer.get(), series, m, ev, share, session);
  if (root && !quiet) std::fprintf(stderr, "catena: %s: %s\n", deck.file.c_str(), ev.description.c_str());

  g_interrupted = false;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto start = clock::now();
  auto lastProgress = start;
  const bool tty = isatty(STDERR_FILENO);
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };

  double t = 0.0, e0 = 0.0, e = 0.0;
  const long rows = static_cast<long>(std::ceil(deck.finalTime / deck.output.interval - 1e-9));
  bool interrupted = false;
  try {
    rowWriter.write(t, x, integ.stats(), 0.0, e0);
    for (long i = 1; i <= rows; ++i) {
      // all ranks stop together when any of them was interrupted
      interrupted = session.max(g_interrupted ? 1 : 0) != 0;
      if (interrupted) break;
      const double tOut = std::min(deck.finalTime, i * deck.output.interval);
      integ.advance(t, x, tOut);
      if (!rowWriter.write(t, x, integ.stats(), wall(), e))
        throw std::runtime_error("the state became non-finite at t = " + std::to_string(t) + " s");
      const auto now = clock::now();
      if (!quiet && std::chrono::duration<double>(now - lastProgress).count() >= deck.output.progressInterval) {
        lastProgress = now;
        const double w = wall(), eta = t > 0 ? w * (deck.finalTime - t) / t : 0.0;
        std::fprintf(stderr, "%st = %.4g of %g s (%.0f%%), %lld steps, step %.3g s, wall %s, ETA %s%s",
                     tty ? "\r" : "", t, deck.finalTime, 100.0 * t / std::max(deck.finalTime, 1e-300),
                     static_cast<long long>(integ.stats().steps), integ.stats().lastStep,
                     seconds(w).c_str(), seconds(eta).c_str(), tty ? "   " : "\n");
      }
    }
  } catch (const std::exception& ex) {
    if (writer) writer->close(std::string("failed: ") + ex.what());
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    throw std::runtime_error(deck.file + ": simulation stopped at t = " + std::to_string(t) +
                             " s: " + ex.what() + " (rows up to there are in " + wo.path + ")");
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!quiet && tty) std::fputc('\n', stderr);
  if (interrupted) {
    if (writer) {
      writer->close("interrupted at t = " + std::to_string(t) + " s");
      std::fprintf(stderr, "catena: interrupted at t = %g s; %lld rows are in %s\n", t, writer->rowsWritten(), wo.path.c_str());
    }
    return 130;
  }
  if (!writer) return 0;
  const long long written = writer->rowsWritten();
  writer->close("complete");
  const dynamics::IntegratorStats& st = integ.stats();
  std::string solverSummary;
  if (ev.trilinos && ev.trilinos->stats().solves > 0) {
    const cutjoint::SolveStats& ss = ev.trilinos->stats();
    char buf[160];
    std::snprintf(buf, sizeof buf, "; %lld solves, %.2f iterations per solve, residual <= %.2g",
                  ss.solves, double(ss.totalIterations) / double(ss.solves), ss.maxResidual);
    solverSummary = buf;
  }
  std::fprintf(stderr,
               "catena: %s: t = %g s in %lld steps (%lld rejected, %lld evaluations), wall %s; "
               "%lld rows in %s; energy %.9g -> %.9g J%s\n",
               deck.file.c_str(), t, static_cast<long long>(st.steps), static_cast<long long>(st.rejected),
               static_cast<long long>(st.evaluations), seconds(wall()).c_str(), written, wo.path.c_str(), e0, e,
               solverSummary.c_str());
  return 0;
}

}  // namespace catena::driver
