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

using Teuchos::RCP;
using Teuchos::rcp;

namespace {

// ---------------------------------------------------------------------------
// The motor, the transfers and the coupled solve: as in pike_motor_crank.cpp.

struct MotorParameters {
  double R = 2.0;    ///< armature resistance [Ohm]
  double L = 0.05;   ///< armature inductance [H]
  double Kt = 0.5;   ///< torque constant [N m / A]
  double Ke = 0.5;   ///< back-EMF constant [V s / rad]
  double V = 12.0;   ///< supply voltage [V]
};

/// The motor's armature circuit, L di/dt = V - R i - K_e omega, as a Pike
/// model. Parameters: "omega" [rad/s] (held over a step), "voltage" [V].
/// Responses: "torque" (K_t times the current averaged over the last solved
/// step; K_t i before any), "current" (at the end of that step) and "time".
/// A solve integrates the step exactly (the ODE is linear in i with omega
/// constant), from the current accepted at the step's start.
class MotorModel : public pike::BlackBoxModelEvaluator {
public:
  MotorModel(const MotorParameters& p, double t0, double i0 = 0.0, const std::string& name = "Motor")
      : p_(p), name_(name), voltage_(p.V), t_(t0), i_(i0), torque_(p.Kt * i0), current_(i0), time_(t0)
  {
    TEUCHOS_TEST_FOR_EXCEPTION(!(p.R > 0.0) || !(p.L > 0.0), std::invalid_argument,
                               "MotorModel: R and L must be positive");
  }

  std::string name() const override { return name_; }

  void solve() override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(!(dt_ >= 0.0), std::logic_error, "MotorModel: solve() before a time step was set");
    const double tau = p_.L / p_.R, x = dt_ / tau;
    const double decay = std::exp(-x), gain = -std::expm1(-x);  // e^-x, 1 - e^-x
    const double iInf = (voltage_ - p_.Ke * omega_) / p_.R;    // the current omega and V settle to
    current_ = iInf + (i_ - iInf) * decay;
    // K_t times the mean current over the step (the current itself over a
    // step of 0, which pike::TransientStepper takes last when its steps land
    // on its End Time exactly)
    torque_ = p_.Kt * (x > 0.0 ? iInf + (i_ - iInf) * gain / x : i_);
    time_ = t_ + dt_;
    tentative_ = true;
    converged_ = std::isfinite(current_) && std::isfinite(torque_);
  }
  bool isLocallyConverged() const override { return converged_; }

  bool supportsParameter(const std::string& n) const override { return n == "omega" || n == "voltage"; }
  int getNumberOfParameters() const override { return 2; }
  std::string getParameterName(const int l) const override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(l < 0 || l > 1, std::logic_error, "MotorModel: no parameter " << l);
    return l == 0 ? "omega" : "voltage";
  }
  int getParameterIndex(const std::string& n) const override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(!supportsParameter(n), std::logic_error, "MotorModel: no parameter \"" << n << "\"");
    return n == "omega" ? 0 : 1;
  }
  void setParameter(const int l, const Teuchos::ArrayView<const double>& p) override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(p.size() != 1, std::logic_error, "MotorModel: parameters take one value");
    (getParameterName(l) == "omega" ? omega_ : voltage_) = p[0];
  }

  bool supportsResponse(const std::string& n) const override
  {
    return n == "torque" || n == "current" || n == "time";
  }
  int getNumberOfResponses() const override { return 3; }
  std::string getResponseName(const int j) const override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(j < 0 || j > 2, std::logic_error, "MotorModel: no response " << j);
    return j == 0 ? "torque" : j == 1 ? "current" : "time";
  }
  int getResponseIndex(const std::string& n) const override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(!supportsResponse(n), std::logic_error, "MotorModel: no response \"" << n << "\"");
    return n == "torque" ? 0 : n == "current" ? 1 : 2;
  }
  Teuchos::ArrayView<const double> getResponse(const int j) const override
  {
    getResponseName(j);  // range check
    const double* value = j == 0 ? &torque_ : j == 1 ? &current_ : &time_;
    return Teuchos::ArrayView<const double>(value, 1);
  }

  bool isTransient() const override { return true; }
  double getCurrentTime() const override { return t_; }
  double getTentativeTime() const override { return tentative_ ? t_ + dt_ : t_; }
  bool solvedTentativeStep() const override { return tentative_; }
  double getCurrentTimeStepSize() const override { return std::max(dt_, 0.0); }
  double getDesiredTimeStepSize() const override { return std::numeric_limits<double>::max(); }
  double getMaxTimeStepSize() const override { return std::numeric_limits<double>::max(); }
  void setNextTimeStepSize(const double& dt) override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(!(dt >= 0.0), std::logic_error, "MotorModel: negative time step " << dt);
    dt_ = dt;
  }
  void acceptTimeStep() override
  {
    TEUCHOS_TEST_FOR_EXCEPTION(!tentative_, std::logic_error, "MotorModel: acceptTimeStep() without a solve()");
    t_ = time_;
    i_ = current_;
    tentative_ = false;
  }

private:
  MotorParameters p_;
  std::string name_;
  double omega_ = 0.0, voltage_;
  double t_, i_;  ///< accepted time and current
  double dt_ = -1.0;  ///< none set yet
  double torque_, current_, time_;  ///< responses
  bool tentative_ = false, converged_ = false;
};

/// Copies a response of one model to a parameter of another (they must have
/// as many values): the whole data transfer of this coupling.
class ResponseToParameter : public pike::DataTransfer {
public:
  ResponseToParameter(const std::string& name, const RCP<const pike::BlackBoxModelEvaluator>& source,
                      const std::string& response, const RCP<pike::BlackBoxModelEvaluator>& target,
                      const std::string& parameter)
      : name_(name), source_(source), target_(target), response_(source->getResponseIndex(response)),
        parameter_(target->getParameterIndex(parameter)), sources_{source->name()}, targets_{target->name()}
  {
  }
  std::string name() const override { return name_; }
  bool doTransfer(const pike::Solver&) override
  {
    target_->setParameter(parameter_, source_->getResponse(response_));
    return succeeded_ = true;
  }
  bool transferSucceeded() const override { return succeeded_; }
  const std::vector<std::string>& getSourceModelNames() const override { return sources_; }
  const std::vector<std::string>& getTargetModelNames() const override { return targets_; }

private:
  std::string name_;
  RCP<const pike::BlackBoxModelEvaluator> source_;
  RCP<pike::BlackBoxModelEvaluator> target_;
  int response_, parameter_;
  std::vector<std::string> sources_, targets_;
  bool succeeded_ = false;
};

/// Counts the coupling passes (the inner solver's steps; pike::TransientStepper
/// hands its observers to the solver it wraps).
class PassCounter : public pike::ObserverDefaultBase {
public:
  void observeEndStep(const pike::Solver&) override { ++passes; }
  long passes = 0;
};

const char* statusName(pike::SolveStatus s)
{
  return s == pike::CONVERGED ? "converged" : s == pike::FAILED ? "failed" : s == pike::UNCONVERGED ? "unconverged" : "unchecked";
}

struct Coupling {
  double dt = 0.01, begin = 0.0, end = 1.0;
  int iterations = 1;          ///< coupling passes per step at most
  double tolerance = 1e-10;    ///< on the torque's change between passes [N m] (iterations > 1)
  std::string solver = "gauss-seidel";
};

/// When a step's coupling iteration stops: converged after one pass
/// (iterations = 1), or when the motor's torque changed by less than the
/// tolerance; failed when a model's solve failed, or after `iterations`
/// passes without converging (pike::TransientStepper then halves the step).
RCP<pike::StatusTest> statusTests(const Coupling& c, const std::string& catena, const std::string& motor)
{
  RCP<Teuchos::ParameterList> p = Teuchos::parameterList("Status Tests");
  p->set("Type", "Composite OR");  // the first test that is not unconverged decides, in this order
  Teuchos::ParameterList& catenaFailed = p->sublist("Catena failed");
  catenaFailed.set("Type", "Local Model Failure");
  catenaFailed.set("Model Name", catena);
  Teuchos::ParameterList& motorFailed = p->sublist("Motor failed");
  motorFailed.set("Type", "Local Model Failure");
  motorFailed.set("Model Name", motor);
  if (c.iterations == 1) {
    Teuchos::ParameterList& done = p->sublist("One pass");
    done.set("Type", "Local Model Convergence");
    done.set("Model Name", catena);
  } else {
    Teuchos::ParameterList& converged = p->sublist("Torque converged");
    converged.set("Type", "Scalar Response Relative Tolerance");  // in fact |change| < Tolerance
    converged.set("Application Name", motor);
    converged.set("Response Name", "torque");
    converged.set("Tolerance", c.tolerance);
  }
  Teuchos::ParameterList& limit = p->sublist("Pass limit");
  limit.set("Type", "Maximum Iterations");
  limit.set("Maximum Iterations", c.iterations);
  return pike::StatusTestFactory().buildStatusTests(p);
}

/// Registers the models (motor first: Gauss-Seidel solves in this order) and
/// the transfers with a pike::TransientStepper around a Gauss-Seidel or
/// Jacobi coupling iteration and steps from c.begin to c.end with the fixed
/// step c.dt. Returns the stepper's status; `steps` the time steps taken,
/// `passes` the coupling passes over all of them.
pike::SolveStatus runCoupled(const Coupling& c, const RCP<pike::BlackBoxModelEvaluator>& motor,
                             const RCP<pike::BlackBoxModelEvaluator>& catena, const std::string& joint,
                             const RCP<const Teuchos::Comm<int>>& comm, int& steps, long& passes)
{
  using CatenaME = catena::pike::BlackBoxModelEvaluator;
  RCP<pike::DataTransfer> omegaToMotor = rcp(
      new ResponseToParameter("omega -> Motor", catena, CatenaME::speedsResponse(joint), motor, "omega"));
  RCP<pike::DataTransfer> torqueToCatena = rcp(
      new ResponseToParameter("torque -> Catena", motor, "torque", catena, CatenaME::jointForceParameter(joint)));

  // the coupling iteration within a step, silent
  RCP<Teuchos::ParameterList> iteration = Teuchos::parameterList("Coupling Iteration");
  iteration->set("Print Begin Solve Status", false);
  iteration->set("Print Step Status", false);
  iteration->set("Print End Solve Status", false);
  iteration->set("Name", c.solver);
  RCP<pike::Solver> inner;
  if (c.solver == "jacobi") {
    RCP<pike::BlockJacobi> jacobi = rcp(new pike::BlockJacobi);
    jacobi->setParameterList(iteration);
    inner = jacobi;
  } else {
    RCP<pike::BlockGaussSeidel> gaussSeidel = rcp(new pike::BlockGaussSeidel);
    gaussSeidel->setParameterList(iteration);
    inner = gaussSeidel;
  }

  // fixed steps: growth factor 1, the largest step dt (the stepper wants the
  // smallest below it); the last step is cut to land on the end time
  const int n = static_cast<int>(std::ceil((c.end - c.begin) / c.dt - 1e-9));
  RCP<Teuchos::ParameterList> stepping = Teuchos::parameterList("Transient");
  stepping->set("Internal Solver Sublist", "Coupling Iteration");  // required; the solver itself is set below
  stepping->set("Begin Time", c.begin);
  stepping->set("End Time", c.end);
  stepping->set("Initial Time Step Size", c.dt);
  stepping->set("Minimum Time Step Size", c.dt / 1024.0);
  stepping->set("Maximum Time Step Size", c.dt);
  stepping->set("Time Step Size Growth Factor", 1.0);
  stepping->set("Maximum Number of Time Steps", 4 * n + 16);
  stepping->set("Print Time Step Summary", false);
  stepping->set("Print Time Step Details", false);

  RCP<pike::TransientStepper> stepper = rcp(new pike::TransientStepper);
  stepper->setSolver(inner);  // before anything else
  stepper->setParameterList(stepping);
  stepper->registerComm(comm);
  stepper->registerModelEvaluator(motor);
  stepper->registerModelEvaluator(catena);
  stepper->registerDataTransfer(omegaToMotor);
  stepper->registerDataTransfer(torqueToCatena);
  stepper->completeRegistration();
  stepper->setStatusTests(statusTests(c, catena->name(), motor->name()));
  const RCP<PassCounter> counter = rcp(new PassCounter);
  stepper->addObserver(counter);
  stepper->initialize();
  const pike::SolveStatus status = stepper->solve();
  stepper->finalize();
  steps = stepper->getNumberOfIterations();
  passes = counter->passes;
  return status;
}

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
