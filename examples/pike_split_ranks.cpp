// Catena and a second physics on different MPI ranks, coupled through
// Trilinos' Pike: the DC motor of examples/pike_motor_crank.cpp drives the
// shoulder of the two-link arm of examples/motor_crank.xml, Catena running on
// world ranks 0-1 and the motor on the last rank.
//
//   mpirun -np 3 ./build/examples/pike_split_ranks --deck=examples/motor_crank.xml --dt=0.01
//   mpirun -np 3 ./build/examples/pike_split_ranks --deck=examples/motor_crank.xml --dt=0.01 --reference=12.363683787215
//   mpirun -np 3 ./build/examples/pike_split_ranks --deck=examples/motor_crank.xml --dt=0.01 --iterations=20 --coupling-tol=1e-10
//
// The application splits its ranks with pike::MultiphysicsDistributor:
// "Catena" on world ranks 0 .. P-2 (--catena-ranks, default P-1: ranks 0-1
// under -np 3), "Motor" on rank P-1. Catena's Simulation is built on the
// distributor's application communicator (readDeckFile(path, appComm) and the
// Simulation constructor taking the decks::Deck); the deck cuts the elbow into
// two balanced subchains, so each of the two Catena ranks sweeps one link and
// integrates its share of the state.
//
// Pike's solvers call every registered model, and every transfer, on every
// process of the coupled solve, in the same order (the distributor's rule:
// register every application and transfer on every process; they need not
// run there). So every process registers both models, each wrapped in a
// MirroredModel: where its application runs, the mirror forwards to the real
// model; after every solve() it broadcasts the solve's outcome and all the
// model's responses from the application's first rank over the distributor's
// global communicator (as Pike's own Van der Pol test does), so that the data
// transfers, the status tests and the stepper read the same numbers on every
// process and take the same path. The transfers are then the local copies of
// pike_motor_crank.cpp ("v: shoulder" -> the motor's "omega", the motor's
// "torque" -> "joint force: shoulder"): each value crosses from one
// application's ranks to the other's in the source model's broadcast, and the
// target model sets it where it runs. (The distributor also builds a
// communicator for each transfer, the union of its applications' ranks; a
// transfer of fields between two codes would send its data there. Here each
// transfer moves one number that the status tests need everywhere anyway.)
//
// World rank 0 then runs the same coupled problem on one process alone (a
// serial communicator: Catena with both subchains, and the motor), unless
// --reference gives the angle to compare with (e.g. pike_motor_crank's
// "coupled" line for the same --dt and --iterations). It prints both final
// shoulder angles and their difference, last as `difference <value>`; every
// rank exits nonzero when |difference| > --tol (1e-10), or the coupled solve
// fails. The two runs differ only in rounding (the same cut set and direct
// solve of Gamma F_c = Psi on two ranks and on one).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Pike_BlackBoxModelEvaluator.hpp>
#include <Pike_DataTransfer.hpp>
#include <Pike_MultiphysicsDistributor.hpp>
#include <Pike_Solver.hpp>
#include <Pike_Solver_BlockGaussSeidel.hpp>
#include <Pike_Solver_BlockJacobi.hpp>
#include <Pike_Solver_TransientStepper.hpp>
#include <Pike_SolverObserver_DefaultBase.hpp>
#include <Pike_StatusTest.hpp>
#include <Pike_StatusTest_Factory.hpp>
#include <Teuchos_Assert.hpp>
#include <Teuchos_CommHelpers.hpp>
#include <Teuchos_CommandLineProcessor.hpp>
#include <Teuchos_DefaultSerialComm.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Tpetra_Core.hpp>

#include <catena/Catena_PikeBlackBox.hpp>
#include <catena/Catena_Simulation.hpp>
#include <catena/Decks_Deck.hpp>

#include "pike_motor.hpp"

using Teuchos::RCP;
using Teuchos::rcp;

namespace {

using namespace pike_motor;  // the motor, the transfers, the coupled solve

// ---------------------------------------------------------------------------
// One application's model on every process of the coupled solve.

/// Broadcasts `values` (the same size on every process) from `root`.
void broadcastValues(const Teuchos::Comm<int>& comm, int root, std::vector<double>& values)
{
  if (!values.empty()) Teuchos::broadcast<int, double>(comm, root, static_cast<int>(values.size()), values.data());
}

/// Broadcasts a list of strings from `root` (sizes unknown elsewhere).
std::vector<std::string> broadcastNames(const Teuchos::Comm<int>& comm, int root, const std::vector<std::string>& names)
{
  std::vector<int> sizes;
  std::string packed;
  for (const std::string& n : names) {
    sizes.push_back(static_cast<int>(n.size()));
    packed += n;
  }
  int count = static_cast<int>(sizes.size()), total = static_cast<int>(packed.size());
  Teuchos::broadcast<int, int>(comm, root, 1, &count);
  Teuchos::broadcast<int, int>(comm, root, 1, &total);
  sizes.resize(count);
  packed.resize(total);
  if (count > 0) Teuchos::broadcast<int, int>(comm, root, count, sizes.data());
  if (total > 0) Teuchos::broadcast<int, char>(comm, root, total, &packed[0]);
  std::vector<std::string> out;
  std::size_t at = 0;
  for (int size : sizes) {
    out.push_back(packed.substr(at, size));
    at += size;
  }
  return out;
}

/// A model of the coupled solve on every process of the distributor's global
/// communicator: where its application runs (`local` non-null) it forwards
/// to the application's model; elsewhere it stands for it. Its names, its
/// transient settings and, after every solve() and acceptTimeStep(), the
/// solve's outcome, times and all responses come from the application's
/// first rank by broadcast over the global communicator, so every process
/// sees the same numbers. Parameters are set where the application runs and
/// ignored elsewhere. Collective over the global communicator: the
/// constructor, solve() and acceptTimeStep() (Pike's solvers call them on
/// every process in the same order).
class MirroredModel : public pike::BlackBoxModelEvaluator {
public:
  MirroredModel(const RCP<const pike::MultiphysicsDistributor>& dist,
                pike::MultiphysicsDistributor::ApplicationIndex app, const RCP<pike::BlackBoxModelEvaluator>& local)
      : local_(local), comm_(dist->getGlobalComm()), root_(dist->getPrintRank(app))
  {
    TEUCHOS_TEST_FOR_EXCEPTION(dist->appExistsOnProcess(app) != Teuchos::nonnull(local), std::logic_error,
                               "MirroredModel: a model where application '" << dist->getApplicationName(app)
                                                                           << "' runs, and only there");
    const bool root = comm_->getRank() == root_;
    std::vector<std::string> names;
    if (root) {
      names.push_back(local_->name());
      names.push_back(std::to_string(local_->getNumberOfParameters()));
      for (int l = 0; l < local_->getNumberOfParameters(); ++l) names.push_back(local_->getParameterName(l));
      for (int j = 0; j < local_->getNumberOfResponses(); ++j) names.push_back(local_->getResponseName(j));
    }
    names = broadcastNames(*comm_, root_, names);
    name_ = names[0];
    const int np = std::stoi(names[1]);
    parameterNames_.assign(names.begin() + 2, names.begin() + 2 + np);
    responseNames_.assign(names.begin() + 2 + np, names.end());

    // the responses' sizes and the transient settings
    const int nr = static_cast<int>(responseNames_.size());
    std::vector<double> info(static_cast<std::size_t>(nr) + 1, 0.0);
    if (root) {
      for (int j = 0; j < nr; ++j) info[j] = static_cast<double>(local_->getResponse(j).size());
      info[nr] = local_->isTransient() ? 1.0 : 0.0;
    }
    broadcastValues(*comm_, root_, info);
    responses_.resize(nr);
    for (int j = 0; j < nr; ++j) responses_[j].assign(static_cast<std::size_t>(info[j]), 0.0);
    transient_ = info[nr] != 0.0;
    mirrorTimes();
    mirrorResponses(false);
  }

  std::string name() const override { return name_; }
  void solve() override
  {
    if (Teuchos::nonnull(local_)) local_->solve();
    mirrorResponses(true);
  }
  bool isLocallyConverged() const override { return converged_; }
  bool isGloballyConverged() const override { return converged_; }

  bool supportsParameter(const std::string& n) const override { return indexOf(parameterNames_, n) >= 0; }
  int getNumberOfParameters() const override { return static_cast<int>(parameterNames_.size()); }
  std::string getParameterName(const int l) const override { return parameterNames_.at(l); }
  int getParameterIndex(const std::string& n) const override
  {
    const int l = indexOf(parameterNames_, n);
    TEUCHOS_TEST_FOR_EXCEPTION(l < 0, std::logic_error, name_ << ": no parameter \"" << n << "\"");
    return l;
  }
  void setParameter(const int l, const Teuchos::ArrayView<const double>& p) override
  {
    if (Teuchos::nonnull(local_)) local_->setParameter(l, p);
  }

  bool supportsResponse(const std::string& n) const override { return indexOf(responseNames_, n) >= 0; }
  int getNumberOfResponses() const override { return static_cast<int>(responseNames_.size()); }
  std::string getResponseName(const int j) const override { return responseNames_.at(j); }
  int getResponseIndex(const std::string& n) const override
  {
    const int j = indexOf(responseNames_, n);
    TEUCHOS_TEST_FOR_EXCEPTION(j < 0, std::logic_error, name_ << ": no response \"" << n << "\"");
    return j;
  }
  Teuchos::ArrayView<const double> getResponse(const int j) const override
  {
    const std::vector<double>& r = responses_.at(j);
    return Teuchos::ArrayView<const double>(r.data(), static_cast<Teuchos::Ordinal>(r.size()));
  }

  bool isTransient() const override { return transient_; }
  double getCurrentTime() const override { return currentTime_; }
  double getTentativeTime() const override { return tentative_ ? tentativeTime_ : currentTime_; }
  bool solvedTentativeStep() const override { return tentative_; }
  double getCurrentTimeStepSize() const override { return dt_; }
  double getDesiredTimeStepSize() const override { return desiredStep_; }
  double getMaxTimeStepSize() const override { return maxStep_; }
  void setNextTimeStepSize(const double& dt) override
  {
    dt_ = dt;
    if (Teuchos::nonnull(local_)) local_->setNextTimeStepSize(dt);
  }
  void acceptTimeStep() override
  {
    if (Teuchos::nonnull(local_)) local_->acceptTimeStep();
    tentative_ = false;
    mirrorTimes();
  }

private:
  static int indexOf(const std::vector<std::string>& names, const std::string& n)
  {
    const auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }

  /// The current time and the step sizes the application wants (transient only).
  void mirrorTimes()
  {
    if (!transient_) return;
    std::vector<double> times(3, 0.0);
    if (Teuchos::nonnull(local_)) {
      times[0] = local_->getCurrentTime();
      times[1] = local_->getDesiredTimeStepSize();
      times[2] = local_->getMaxTimeStepSize();
    }
    broadcastValues(*comm_, root_, times);
    currentTime_ = times[0];
    desiredStep_ = times[1];
    maxStep_ = times[2];
  }

  /// The last solve's outcome, its tentative time and every response.
  void mirrorResponses(bool solved)
  {
    std::vector<double> values(2, 0.0);
    for (const std::vector<double>& r : responses_) values.resize(values.size() + r.size(), 0.0);
    if (Teuchos::nonnull(local_)) {
      values[0] = solved && local_->isLocallyConverged() ? 1.0 : 0.0;
      values[1] = solved && transient_ ? local_->getTentativeTime() : 0.0;
      std::size_t at = 2;
      for (std::size_t j = 0; j < responses_.size(); ++j) {
        const Teuchos::ArrayView<const double> r = local_->getResponse(static_cast<int>(j));
        TEUCHOS_TEST_FOR_EXCEPTION(r.size() != static_cast<Teuchos::Ordinal>(responses_[j].size()), std::logic_error,
                                   name_ << ": response \"" << responseNames_[j] << "\" changed its size");
        std::copy(r.begin(), r.end(), values.begin() + at);
        at += responses_[j].size();
      }
    }
    broadcastValues(*comm_, root_, values);
    converged_ = values[0] != 0.0;
    tentative_ = solved && converged_ && transient_;
    tentativeTime_ = values[1];
    std::size_t at = 2;
    for (std::vector<double>& r : responses_) {
      std::copy(values.begin() + at, values.begin() + at + r.size(), r.begin());
      at += r.size();
    }
  }

  RCP<pike::BlackBoxModelEvaluator> local_;
  RCP<const Teuchos::Comm<int>> comm_;
  int root_;
  std::string name_;
  std::vector<std::string> parameterNames_, responseNames_;
  std::vector<std::vector<double>> responses_;
  bool transient_ = false, converged_ = false, tentative_ = false;
  double currentTime_ = 0.0, tentativeTime_ = 0.0, dt_ = 0.0;
  double desiredStep_ = std::numeric_limits<double>::max(), maxStep_ = std::numeric_limits<double>::max();
};

/// Whether every process of `comm` got here without an error (collective);
/// rank 0 prints the first process's message.
bool everyProcessOk(const Teuchos::Comm<int>& comm, const std::string& error)
{
  int ok = error.empty() ? 1 : 0, all = 0;
  Teuchos::reduceAll<int, int>(comm, Teuchos::REDUCE_MIN, ok, Teuchos::outArg(all));
  if (all) return true;
  // the lowest failing rank's message, to rank 0
  int failing = ok ? comm.getSize() : comm.getRank(), first = 0;
  Teuchos::reduceAll<int, int>(comm, Teuchos::REDUCE_MIN, failing, Teuchos::outArg(first));
  std::vector<std::string> message = broadcastNames(comm, first, {error});
  if (comm.getRank() == 0)
    std::fprintf(stderr, "pike_split_ranks: rank %d: %s\n", first, message.empty() ? "" : message[0].c_str());
  return false;
}

}  // namespace

int main(int argc, char** argv)
{
  Tpetra::ScopeGuard scope(&argc, &argv);  // MPI and Kokkos, for Catena's Trilinos solvers
  const RCP<const Teuchos::Comm<int>> world = Tpetra::getDefaultComm();
  const int P = world->getSize(), me = world->getRank();

  std::string deckFile = "motor_crank.xml", joint = "shoulder", solver = "gauss-seidel";
  Coupling c;
  int catenaRanks = 0;
  double tol = 1e-10, reference = std::numeric_limits<double>::quiet_NaN();
  MotorParameters motor;
  Teuchos::CommandLineProcessor clp(false);
  clp.setDocString("Catena on the first ranks, a DC motor's circuit on the last, coupled through Pike; the final "
                   "angle is compared with the same coupled run on one process. Run with mpirun -np 3.");
  clp.setOption("deck", &deckFile, "Catena deck (examples/motor_crank.xml)");
  clp.setOption("joint", &joint, "the joint the motor drives");
  clp.setOption("dt", &c.dt, "coupling time step [s]");
  clp.setOption("end", &c.end, "end time [s]");
  clp.setOption("iterations", &c.iterations, "coupling passes per step: 1 (staggered) or at most N (converged)");
  clp.setOption("coupling-tol", &c.tolerance, "iterations > 1: change in torque between passes [N m]");
  clp.setOption("solver", &solver, "coupling iteration: gauss-seidel or jacobi");
  clp.setOption("catena-ranks", &catenaRanks, "world ranks Catena runs on, from 0 (default: all but the last)");
  clp.setOption("tol", &tol, "largest accepted |split - reference| angle at the end [rad]");
  clp.setOption("reference", &reference, "the angle to compare with (default: the same run on one process)");
  clp.setOption("voltage", &motor.V, "motor supply voltage [V]");
  clp.setOption("resistance", &motor.R, "armature resistance [Ohm]");
  clp.setOption("inductance", &motor.L, "armature inductance [H]");
  clp.setOption("kt", &motor.Kt, "torque constant [N m/A]");
  clp.setOption("ke", &motor.Ke, "back-EMF constant [V s/rad]");
  const auto parsed = clp.parse(argc, argv);  // the same arguments, so the same outcome, on every rank
  if (parsed == Teuchos::CommandLineProcessor::PARSE_HELP_PRINTED) return 0;
  if (parsed != Teuchos::CommandLineProcessor::PARSE_SUCCESSFUL) return 2;
  if (catenaRanks <= 0) catenaRanks = P - 1;
  if (P < 2 || catenaRanks > P - 1 || !(c.dt > 0.0) || !(c.end > 0.0) || c.iterations < 1 ||
      (solver != "gauss-seidel" && solver != "jacobi")) {
    if (me == 0)
      std::fprintf(stderr, "pike_split_ranks: needs at least 2 ranks (mpirun -np 3), catena-ranks below the rank "
                           "count, dt > 0, end > 0, iterations >= 1 and solver gauss-seidel or jacobi\n");
    return 2;
  }
  c.solver = solver;

  // the ranks of each application, and of each transfer (the union of its two)
  const RCP<pike::MultiphysicsDistributor> dist = rcp(new pike::MultiphysicsDistributor("pike_split_ranks"));
  const auto catenaApp = dist->addApplication("Catena", 0, catenaRanks - 1);
  const auto motorApp = dist->addApplication("Motor", P - 1, P - 1);
  dist->addTransfer("omega -> Motor", catenaApp, motorApp);
  dist->addTransfer("torque -> Catena", motorApp, catenaApp);
  dist->setup(world, false);

  // each application on its own ranks: Catena on its sub-communicator
  RCP<catena::Simulation> sim;
  RCP<pike::BlackBoxModelEvaluator> catenaLocal, motorLocal;
  std::string error;
  try {
    if (dist->appExistsOnProcess(catenaApp)) {
      const RCP<const Teuchos::Comm<int>> appComm = dist->getAppComm(catenaApp);
      sim = rcp(new catena::Simulation(catena::readDeckFile(deckFile, appComm), appComm));
      const int k = sim->model().jointIndex(joint);
      if (k < 0 || sim->model().vNum(k) != 1)
        throw std::invalid_argument(deckFile + ": no joint '" + joint + "' with one speed for the motor to drive");
      if (sim->time() != 0.0) throw std::invalid_argument(deckFile + ": the simulation does not start at t = 0");
      catenaLocal = rcp(new catena::pike::BlackBoxModelEvaluator(sim, "Catena"));
    }
    if (dist->appExistsOnProcess(motorApp)) motorLocal = rcp(new MotorModel(motor, 0.0));
  } catch (const std::exception& e) {
    error = e.what();
    if (error.empty()) error = "exception";
  }
  if (!everyProcessOk(*world, error)) return 1;

  // both models on every process; the coupled solve on every process
  const RCP<pike::BlackBoxModelEvaluator> catenaModel = rcp(new MirroredModel(dist, catenaApp, catenaLocal));
  const RCP<pike::BlackBoxModelEvaluator> motorModel = rcp(new MirroredModel(dist, motorApp, motorLocal));
  const std::string angleName = catena::pike::BlackBoxModelEvaluator::coordinatesResponse(joint);
  if (me == 0) {
    std::printf("pike_split_ranks: %d ranks: Catena on ranks 0-%d (%s), the motor on rank %d\n", P, catenaRanks - 1,
                sim->description().c_str(), P - 1);
    std::printf("coupling: %s, %s, dt = %g s, t = 0 to %g s\n",
                c.solver == "jacobi" ? "Block Jacobi" : "Block Gauss-Seidel (motor, then Catena)",
                c.iterations == 1 ? "one pass per step" : "passes to convergence", c.dt, c.end);
  }
  int steps = 0;
  long passes = 0;
  c.begin = catenaModel->getCurrentTime();
  const pike::SolveStatus status = runCoupled(c, motorModel, catenaModel, joint, dist->getGlobalComm(), steps, passes);
  const double split = catenaModel->getResponse(catenaModel->getResponseIndex(angleName))[0];
  const double splitTime = catenaModel->getResponse(catenaModel->getResponseIndex("time"))[0];
  if (me == 0)
    std::printf("split:       %s angle %.12f rad at t = %.12g s (%d steps, %.2f passes per step, %s)\n", joint.c_str(),
                split, splitTime, steps, static_cast<double>(passes) / std::max(steps, 1), statusName(status));

  // the same coupled run on one process: world rank 0 alone
  const bool given = !std::isnan(reference);
  if (!given) {
    error.clear();
    if (me == 0) {
      try {
        const RCP<const Teuchos::Comm<int>> self = rcp(new Teuchos::SerialComm<int>());
        const RCP<catena::Simulation> alone =
            rcp(new catena::Simulation(catena::readDeckFile(deckFile, self), self));
        const RCP<catena::pike::BlackBoxModelEvaluator> catena1 =
            rcp(new catena::pike::BlackBoxModelEvaluator(alone, "Catena"));
        const RCP<MotorModel> motor1 = rcp(new MotorModel(motor, 0.0));
        int steps1 = 0;
        long passes1 = 0;
        const pike::SolveStatus status1 = runCoupled(c, motor1, catena1, joint, self, steps1, passes1);
        if (status1 != pike::CONVERGED)
          throw std::runtime_error(std::string("the coupled run on one process ") + statusName(status1));
        reference = catena1->getResponse(catena1->getResponseIndex(angleName))[0];
        std::printf("one process: %s angle %.12f rad (%s)\n", joint.c_str(), reference, alone->description().c_str());
      } catch (const std::exception& e) {
        error = e.what();
        if (error.empty()) error = "exception";
      }
    }
    if (!everyProcessOk(*world, error)) return 1;
    Teuchos::broadcast<int, double>(*world, 0, &reference);
  } else if (me == 0) {
    std::printf("reference:   %s angle %.12f rad (given)\n", joint.c_str(), reference);
  }

  const double difference = split - reference;
  const bool ok = status == pike::CONVERGED && std::abs(splitTime - c.end) <= 1e-9 * std::max(1.0, c.end) &&
                  std::isfinite(difference) && std::abs(difference) <= tol;
  if (me == 0) {
    std::printf("|difference| %.3e rad (tolerance %.3e): %s\n", std::abs(difference), tol, ok ? "ok" : "FAILED");
    std::printf("difference %.9e\n", difference);
  }
  return ok ? 0 : 1;
}
