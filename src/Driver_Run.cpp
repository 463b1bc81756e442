// catena run DECK.xml [--output FILE] [--overwrite] [--quiet] [--method recursive|mass-matrix]
//
// Simulates the deck and writes the time history to HDF5, with a progress
// line on stderr. The results file is created before the first step, so an
// existing file is refused before any work is done; on an error or an
// interrupt the rows already flushed stay readable and /status says why.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>

#include "Decks_Deck.hpp"
#include "Driver_Commands.hpp"
#include "Driver_Evaluators.hpp"
#include "Dynamics_Integrator.hpp"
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
};

Series defineSeries(results::ResultsWriter& w, const model::Model& m)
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
  return s;
}

void writeRow(results::ResultsWriter& w, const Series& s, const model::Model& m, double t,
              const std::vector<double>& x, dynamics::DynamicsEvaluator& dyn,
              const dynamics::IntegratorStats& st, double wall, std::vector<double>& qdd,
              double& totalEnergy)
{
  dyn.accelerations(t, x.data(), x.data() + m.nq(), qdd.data());
  const dynamics::Energy e = dynamics::computeEnergy(m, x.data(), dyn.kinematics());
  const dynamics::Momentum p = dynamics::computeMomentum(m, dyn.kinematics());
  totalEnergy = e.total();
  w.beginRow();
  w.set(s.time, t);
  w.set(s.q, x.data());
  w.set(s.v, x.data() + m.nq());
  w.set(s.qdd, qdd.data());
  w.set(s.kinetic, e.kinetic);
  w.set(s.potential, e.potential);
  w.set(s.total, e.total());
  w.set(s.linear, p.linear.data());
  w.set(s.angular, p.angular.data());
  w.set(s.steps, static_cast<double>(st.steps));
  w.set(s.rejected, static_cast<double>(st.rejected));
  w.set(s.stepSize, st.lastStep);
  w.set(s.evaluations, static_cast<double>(st.evaluations));
  w.set(s.wall, wall);
  if (s.drive >= 0) w.set(s.drive, dyn.drivingForces().data());
  w.endRow();
}

std::string seconds(double s)
{
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

}  // namespace

int runCommand(const CommandLine& cl)
{
  if (cl.args.size() != 1) throw UsageError{"run needs one deck file"};
  decks::Deck deck = decks::readDeck(cl.args[0]);
  const model::Model& m = deck.model;
  const bool quiet = cl.has("quiet") || deck.output.progressInterval <= 0.0;

  results::ResultsWriter::Options wo;
  wo.path = cl.value("output", deck.output.file);
  wo.overwrite = deck.output.overwrite || cl.has("overwrite");
  wo.flushInterval = deck.output.flushInterval;
  results::ResultsWriter writer(wo, m, deck.text, deck.file);
  const Series series = defineSeries(writer, m);

  std::unique_ptr<dynamics::DynamicsEvaluator> dyn = makeEvaluator(m, cl.value("method", "recursive"));
  dynamics::Integrator integ(m, *dyn, deck.integration);
  std::vector<double> x = deck.q0, qdd(m.nv());
  x.insert(x.end(), deck.v0.begin(), deck.v0.end());

  g_interrupted = false;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto start = clock::now();
  auto lastProgress = start;
  const bool tty = isatty(STDERR_FILENO);
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };

  double t = 0.0, e0 = 0.0, e = 0.0;
  const long rows = static_cast<long>(std::ceil(deck.finalTime / deck.output.interval - 1e-9));
  try {
    writeRow(writer, series, m, t, x, *dyn, integ.stats(), 0.0, qdd, e0);
    for (long i = 1; i <= rows && !g_interrupted; ++i) {
      const double tOut = std::min(deck.finalTime, i * deck.output.interval);
      integ.advance(t, x, tOut);
      writeRow(writer, series, m, t, x, *dyn, integ.stats(), wall(), qdd, e);
      if (!std::isfinite(e))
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
    writer.close(std::string("failed: ") + ex.what());
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    throw std::runtime_error(deck.file + ": simulation stopped at t = " + std::to_string(t) +
                             " s: " + ex.what() + " (rows up to there are in " + wo.path + ")");
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!quiet && tty) std::fputc('\n', stderr);
  if (g_interrupted) {
    writer.close("interrupted at t = " + std::to_string(t) + " s");
    std::fprintf(stderr, "catena: interrupted at t = %g s; %lld rows are in %s\n", t, writer.rowsWritten(), wo.path.c_str());
    return 130;
  }
  const long long written = writer.rowsWritten();
  writer.close("complete");
  const dynamics::IntegratorStats& st = integ.stats();
  std::fprintf(stderr,
               "catena: %s: t = %g s in %lld steps (%lld rejected, %lld evaluations), wall %s; "
               "%lld rows in %s; energy %.9g -> %.9g J\n",
               deck.file.c_str(), t, static_cast<long long>(st.steps), static_cast<long long>(st.rejected),
               static_cast<long long>(st.evaluations), seconds(wall()).c_str(), written, wo.path.c_str(), e0, e);
  return 0;
}

}  // namespace catena::driver
