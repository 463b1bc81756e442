/// \file Catena_PikeBlackBox.cpp
/// The Pike black-box adapter over catena::Simulation (Catena_PikeBlackBox.hpp).
#include "Catena_PikeBlackBox.hpp"

#include <sstream>

#include <cmath>
#include <exception>

#include <Teuchos_Assert.hpp>
#include <Teuchos_Comm.hpp>
#include <Teuchos_CommHelpers.hpp>

#include "Catena_Simulation.hpp"

/// Throws `exception` with the streamed message when `condition` holds:
/// one line, unlike TEUCHOS_TEST_FOR_EXCEPTION's (source path, throw number).
#define CATENA_PIKE_FAIL_IF(condition, exception, message) \
  do {                                                     \
    if (condition) {                                       \
      std::ostringstream catenaMessage;                    \
      catenaMessage << message;                            \
      throw exception(catenaMessage.str());                \
    }                                                      \
  } while (false)

namespace catena::pike {

BlackBoxModelEvaluator::BlackBoxModelEvaluator(const Teuchos::RCP<Simulation>& simulation, const std::string& name)
    : simulation_(simulation), name_(name)
{
  CATENA_PIKE_FAIL_IF(simulation_.is_null(), std::invalid_argument,
                             "catena::pike::BlackBoxModelEvaluator \"" << name << "\": null simulation");
  const model::Model& m = simulation_->model();
  // parameters: joints with speeds (model order), then every body
  for (int k = 0; k < m.nbody(); ++k)
    if (m.vNum(k) > 0) {
      parameterIndex_[jointForceParameter(m.joint(k).name)] = static_cast<int>(parameters_.size());
      parameterNames_.push_back(jointForceParameter(m.joint(k).name));
      parameters_.push_back({Parameter::Kind::JointForce, k, m.vNum(k)});
    }
  for (int k = 0; k < m.nbody(); ++k) {
    parameterIndex_[bodyForceParameter(m.body(k).name)] = static_cast<int>(parameters_.size());
    parameterNames_.push_back(bodyForceParameter(m.body(k).name));
    parameters_.push_back({Parameter::Kind::BodyForce, k, 6});
  }
  // responses: q of every joint with coordinates, v of every joint with speeds, energy, time
  auto addResponse = [this](const std::string& responseName, Response::Kind kind, int joint, int size) {
    responseIndex_[responseName] = static_cast<int>(responses_.size());
    responseNames_.push_back(responseName);
    responses_.push_back({kind, joint});
    responseValues_.emplace_back(static_cast<std::size_t>(size), 0.0);
  };
  for (int k = 0; k < m.nbody(); ++k)
    if (m.qNum(k) > 0) addResponse(coordinatesResponse(m.joint(k).name), Response::Kind::Coordinates, k, m.qNum(k));
  for (int k = 0; k < m.nbody(); ++k)
    if (m.vNum(k) > 0) addResponse(speedsResponse(m.joint(k).name), Response::Kind::Speeds, k, m.vNum(k));
  addResponse("energy", Response::Kind::Energy, -1, 3);
  addResponse("time", Response::Kind::Time, -1, 1);

  acceptedTime_ = simulation_->time();
  refreshResponses();
}

BlackBoxModelEvaluator::~BlackBoxModelEvaluator() = default;

void BlackBoxModelEvaluator::refreshResponses()
{
  Simulation& sim = *simulation_;
  const model::Model& m = sim.model();
  sim.wholeState(q_, v_);
  const dynamics::Energy e = sim.energy();
  for (std::size_t j = 0; j < responses_.size(); ++j) {
    std::vector<double>& out = responseValues_[j];
    const Response& r = responses_[j];
    switch (r.kind) {
    case Response::Kind::Coordinates:
      for (int i = 0; i < m.qNum(r.joint); ++i) out[i] = q_[m.qAdr(r.joint) + i];
      break;
    case Response::Kind::Speeds:
      for (int i = 0; i < m.vNum(r.joint); ++i) out[i] = v_[m.vAdr(r.joint) + i];
      break;
    case Response::Kind::Energy:
      out[0] = e.kinetic;
      out[1] = e.potential;
      out[2] = e.total();
      break;
    case Response::Kind::Time:
      out[0] = sim.time();
      break;
    }
  }
}

void BlackBoxModelEvaluator::solve()
{
  CATENA_PIKE_FAIL_IF(!stepSet_, std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \"" << name_
                                 << "\": solve() before a time step was set (setNextTimeStepSize)");
  Simulation& sim = *simulation_;
  if (tentative_) {
    // the same step again (a further Gauss-Seidel or Jacobi iteration, or a
    // step cut after a failure): back to its start
    sim.setState(acceptedTime_, acceptedState_);
  } else {
    // a new step: it starts from the simulation's current state
    acceptedTime_ = sim.time();
    acceptedState_ = sim.state();
  }
  tentative_ = false;

  int ok = 1;
  failure_.clear();
  try {
    if (step_ > 0.0) sim.advance(acceptedTime_ + step_);
    for (double x : sim.state())
      if (!std::isfinite(x)) {
        ok = 0;
        failure_ = "the state is not finite at t = " + std::to_string(sim.time());
        break;
      }
  } catch (const std::exception& e) {
    ok = 0;
    failure_ = e.what();
  }
  // every rank fails the step when one does, so all take the same path
  int allOk = 0;
  Teuchos::reduceAll(*sim.comm(), Teuchos::REDUCE_MIN, ok, Teuchos::outArg(allOk));
  converged_ = allOk != 0;
  if (converged_) {
    tentative_ = true;
  } else {
    if (failure_.empty()) failure_ = "the simulation failed on another rank";
    sim.setState(acceptedTime_, acceptedState_);
  }
  refreshResponses();
}

std::string BlackBoxModelEvaluator::description() const
{
  return "catena::pike::BlackBoxModelEvaluator \"" + name_ + "\": " + simulation_->description();
}

bool BlackBoxModelEvaluator::supportsParameter(const std::string& pName) const
{
  return parameterIndex_.count(pName) != 0;
}

std::string BlackBoxModelEvaluator::getParameterName(const int l) const
{
  CATENA_PIKE_FAIL_IF(l < 0 || l >= getNumberOfParameters(), std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \"" << name_ << "\": no parameter " << l << " (it has "
                                                                       << getNumberOfParameters() << ")");
  return parameterNames_[l];
}

int BlackBoxModelEvaluator::getParameterIndex(const std::string& pName) const
{
  const auto it = parameterIndex_.find(pName);
  CATENA_PIKE_FAIL_IF(it == parameterIndex_.end(), std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \""
                                 << name_ << "\": no parameter \"" << pName
                                 << "\" (its parameters are \"joint force: <joint>\" for joints with speeds and "
                                    "\"body force: <body>\")");
  return it->second;
}

void BlackBoxModelEvaluator::setParameter(const int l, const Teuchos::ArrayView<const double>& p)
{
  const std::string& pName = getParameterName(l);
  const Parameter& par = parameters_[l];
  CATENA_PIKE_FAIL_IF(static_cast<int>(p.size()) != par.size, std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \"" << name_ << "\": parameter \"" << pName
                                                                       << "\" takes " << par.size << " values, got "
                                                                       << p.size());
  if (par.kind == Parameter::Kind::JointForce) {
    simulation_->setJointForce(par.index, std::vector<double>(p.begin(), p.end()));
  } else {
    simulation_->setBodyLoad(par.index, spatial::Vec3(p[0], p[1], p[2]), spatial::Vec3(p[3], p[4], p[5]));
  }
}

bool BlackBoxModelEvaluator::supportsResponse(const std::string& rName) const
{
  return responseIndex_.count(rName) != 0;
}

std::string BlackBoxModelEvaluator::getResponseName(const int j) const
{
  CATENA_PIKE_FAIL_IF(j < 0 || j >= getNumberOfResponses(), std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \"" << name_ << "\": no response " << j << " (it has "
                                                                       << getNumberOfResponses() << ")");
  return responseNames_[j];
}

int BlackBoxModelEvaluator::getResponseIndex(const std::string& rName) const
{
  const auto it = responseIndex_.find(rName);
  CATENA_PIKE_FAIL_IF(it == responseIndex_.end(), std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \""
                                 << name_ << "\": no response \"" << rName
                                 << "\" (its responses are \"q: <joint>\", \"v: <joint>\", \"energy\" and \"time\")");
  return it->second;
}

Teuchos::ArrayView<const double> BlackBoxModelEvaluator::getResponse(const int j) const
{
  CATENA_PIKE_FAIL_IF(j < 0 || j >= getNumberOfResponses(), std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \"" << name_ << "\": no response " << j << " (it has "
                                                                       << getNumberOfResponses() << ")");
  const std::vector<double>& values = responseValues_[j];
  return Teuchos::ArrayView<const double>(values.data(), static_cast<Teuchos::Ordinal>(values.size()));
}

double BlackBoxModelEvaluator::getCurrentTime() const
{
  return tentative_ ? acceptedTime_ : simulation_->time();
}

double BlackBoxModelEvaluator::getTentativeTime() const
{
  return simulation_->time();  // the tentative step's end, or the accepted time without one
}

void BlackBoxModelEvaluator::setNextTimeStepSize(const double& dt)
{
  // 0 is allowed: pike::TransientStepper (Trilinos 13.2) takes a last step of
  // size 0 when its steps land on its End Time exactly
  CATENA_PIKE_FAIL_IF(!(dt >= 0.0) || !std::isfinite(dt), std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \"" << name_ << "\": time step " << dt
                                                                       << " is negative or not finite");
  step_ = dt;
  stepSet_ = true;
}

void BlackBoxModelEvaluator::acceptTimeStep()
{
  CATENA_PIKE_FAIL_IF(!tentative_, std::logic_error,
                             "catena::pike::BlackBoxModelEvaluator \""
                                 << name_ << "\": acceptTimeStep() without a successful solve() of the step");
  tentative_ = false;  // the simulation holds the step's end state: it is the current one
  acceptedTime_ = simulation_->time();
  acceptedState_.clear();
}

}  // namespace catena::pike
