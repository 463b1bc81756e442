#pragma once
// The pieces both Pike examples share (pike_motor_crank.cpp,
// pike_split_ranks.cpp): the DC motor's circuit as a second, non-Catena
// pike::BlackBoxModelEvaluator, the data transfer of one model's response to
// another's parameter, and the coupled solve's settings and status tests.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Pike_BlackBoxModelEvaluator.hpp>
#include <Pike_DataTransfer.hpp>
#include <Pike_Solver.hpp>
#include <Pike_SolverObserver_DefaultBase.hpp>
#include <Pike_StatusTest.hpp>
#include <Pike_StatusTest_Factory.hpp>
#include <Teuchos_Assert.hpp>
#include <Teuchos_ParameterList.hpp>

namespace pike_motor {

using Teuchos::RCP;
using Teuchos::rcp;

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

inline const char* statusName(pike::SolveStatus s)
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
inline RCP<pike::StatusTest> statusTests(const Coupling& c, const std::string& catena, const std::string& motor)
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

}  // namespace pike_motor
