#pragma once
/// \file Catena_PikeBlackBox.hpp
/// catena::pike::BlackBoxModelEvaluator: a catena::Simulation as one physics
/// of a Pike coupled solve (Trilinos 13.2, pike::BlackBoxModelEvaluator), so
/// that pike::BlockGaussSeidel or pike::BlockJacobi, inside a
/// pike::TransientStepper, couples Catena with other codes through
/// pike::DataTransfer objects. docs/library.md ("Coupling through Pike") has
/// the rules and the examples (examples/pike_motor_crank.cpp,
/// examples/pike_split_ranks.cpp).
///
/// Transient: the model's time is the simulation's. Pike sets a step with
/// setNextTimeStepSize(dt); every solve() restarts from the state accepted at
/// the start of the step (Simulation::state(), kept by the adapter) and
/// integrates it with the deck's "Time Integration" to t + dt, to a tentative
/// state, so that a Gauss-Seidel or Jacobi iteration can solve the same step
/// again with new inputs; acceptTimeStep() makes the tentative state current.
/// The tentative state lives in the Simulation itself: between a solve() and
/// acceptTimeStep(), Simulation::time() is the tentative time and
/// getCurrentTime() the accepted one. A state the application sets on the
/// Simulation between steps (setState) is taken up by the next step's first
/// solve(); call refreshResponses() after it if responses are read before.
///
/// Parameters (setParameter, by name through getParameterIndex; values held
/// until set again, as Simulation::setJointForce and setBodyLoad hold them):
///
/// | name | values | meaning |
/// |---|---|---|
/// | `joint force: <joint>` | vNum(joint) | generalized force along the joint's speeds [N or N m], Simulation::setJointForce; one per joint with speeds |
/// | `body force: <body>` | 6 | force x, y, z [N] then torque x, y, z [N m] on the body, world frame, the force at its mass center, Simulation::setBodyLoad; one per body |
///
/// Responses (getResponse, by name through getResponseIndex), complete on
/// every rank of the simulation's communicator:
///
/// | name | values | meaning |
/// |---|---|---|
/// | `q: <joint>` | qNum(joint) | the joint's coordinates (model layout, Model::qAdr); one per joint with coordinates |
/// | `v: <joint>` | vNum(joint) | the joint's generalized speeds (Model::vAdr); one per joint with speeds |
/// | `energy` | 3 | kinetic, potential and total energy [J] (Simulation::energy) |
/// | `time` | 1 | the time of the state the responses describe [s] |
///
/// Parameters are listed joints first (model order), then bodies; responses
/// q of every joint, v of every joint, `energy`, `time`. Joint and body
/// names are the deck's (Model::joint(k).name, Model::body(k).name).
///
/// The responses describe the simulation's state after the last solve() (the
/// tentative state; the accepted one after a failed solve), or at
/// construction. They are formed once per solve() (Simulation::wholeState
/// and energy, collective) and kept: getResponse() only reads them, and
/// communicates nothing.
///
/// Collective: the simulation is collective over its communicator, so the
/// constructor, solve() and refreshResponses() must be called on every rank
/// of the simulation's communicator together, and setParameter() with the
/// same values on each of them (Pike's solvers do exactly this where every
/// rank of the communicator runs the same coupled solve). Which ranks run
/// which application is the application's choice, e.g. with
/// pike::MultiphysicsDistributor's application communicators: build the
/// Simulation on getAppComm(index) (examples/pike_split_ranks.cpp).
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <Pike_BlackBoxModelEvaluator.hpp>
#include <Teuchos_ArrayView.hpp>
#include <Teuchos_RCP.hpp>

namespace catena {

class Simulation;

namespace pike {

class BlackBoxModelEvaluator : public ::pike::BlackBoxModelEvaluator {
public:
  /// \param simulation the simulation to step (shared: the application may
  ///   keep it to write results, read the state, or set other loads)
  /// \param name the model's name in the coupled solve (status tests,
  ///   transfers and pike::Solver::getModelEvaluator find it by this name)
  /// Collective over the simulation's communicator (forms the responses).
  explicit BlackBoxModelEvaluator(const Teuchos::RCP<Simulation>& simulation, const std::string& name = "Catena");
  ~BlackBoxModelEvaluator() override;

  /// The names of the parameters and responses, as listed above.
  static std::string jointForceParameter(const std::string& joint) { return "joint force: " + joint; }
  static std::string bodyForceParameter(const std::string& body) { return "body force: " + body; }
  static std::string coordinatesResponse(const std::string& joint) { return "q: " + joint; }
  static std::string speedsResponse(const std::string& joint) { return "v: " + joint; }

  const Teuchos::RCP<Simulation>& simulation() const { return simulation_; }

  /// Re-forms the responses at the simulation's current state (after the
  /// application changed it). Collective.
  void refreshResponses();

  /// What getDesiredTimeStepSize() and getMaxTimeStepSize() answer
  /// (pike::TransientStepper takes the smallest over its models); both are
  /// unlimited (the largest double) unless set.
  void setDesiredTimeStepSize(double dt) { desiredStep_ = dt; }
  void setMaxTimeStepSize(double dt) { maxStep_ = dt; }

  /// Why the last solve() failed ("" after a successful one): the message of
  /// what the simulation threw on this rank, or that the state is not finite.
  const std::string& lastFailure() const { return failure_; }

  // --- pike::BlackBoxModelEvaluator ---------------------------------------
  std::string name() const override { return name_; }
  /// Integrates from the step's accepted state over the step set by
  /// setNextTimeStepSize() (a step of 0, which pike::TransientStepper takes
  /// last when its steps land on its End Time exactly, changes nothing). A
  /// simulation that throws (e.g. Dormand-Prince step size underflow) or
  /// reaches a state that is not finite on any rank fails the solve on every
  /// rank: the accepted state is put back and isLocallyConverged() is false.
  /// Collective. With "Runge-Kutta 4" a repeated solve of a step with the
  /// same inputs repeats it bit for bit; with "Dormand-Prince 5" it starts
  /// from the step size the previous attempt proposed, so it agrees to the
  /// integration tolerance only.
  void solve() override;
  /// Whether the last solve() succeeded (false before the first).
  bool isLocallyConverged() const override { return converged_; }
  bool isGloballyConverged() const override { return converged_; }
  std::string description() const override;

  bool supportsParameter(const std::string& pName) const override;
  int getNumberOfParameters() const override { return static_cast<int>(parameters_.size()); }
  std::string getParameterName(const int l) const override;
  /// \throws std::logic_error naming the model for a name it does not have
  int getParameterIndex(const std::string& pName) const override;
  /// \throws std::logic_error for an index out of range or a wrong number of values
  void setParameter(const int l, const Teuchos::ArrayView<const double>& p) override;

  bool supportsResponse(const std::string& rName) const override;
  int getNumberOfResponses() const override { return static_cast<int>(responses_.size()); }
  std::string getResponseName(const int j) const override;
  /// \throws std::logic_error naming the model for a name it does not have
  int getResponseIndex(const std::string& rName) const override;
  Teuchos::ArrayView<const double> getResponse(const int j) const override;

  bool isTransient() const override { return true; }
  /// The time accepted last (the simulation's time, but for a tentative step
  /// solved and not accepted yet).
  double getCurrentTime() const override;
  /// The end of the tentative step solved last; getCurrentTime() without one.
  double getTentativeTime() const override;
  bool solvedTentativeStep() const override { return tentative_; }
  double getCurrentTimeStepSize() const override { return step_; }
  double getDesiredTimeStepSize() const override { return desiredStep_; }
  double getMaxTimeStepSize() const override { return maxStep_; }
  void setNextTimeStepSize(const double& dt) override;
  /// \throws std::logic_error without a successful solve() since the last accepted step
  void acceptTimeStep() override;

private:
  struct Parameter {
    enum class Kind { JointForce, BodyForce } kind;
    int index;  ///< model joint or body
    int size;   ///< values expected
  };
  struct Response {
    enum class Kind { Coordinates, Speeds, Energy, Time } kind;
    int joint;  ///< model joint (Coordinates, Speeds)
  };

  Teuchos::RCP<Simulation> simulation_;
  std::string name_;
  std::vector<std::string> parameterNames_, responseNames_;
  std::vector<Parameter> parameters_;
  std::vector<Response> responses_;
  std::unordered_map<std::string, int> parameterIndex_, responseIndex_;
  std::vector<std::vector<double>> responseValues_;

  double step_ = 0.0;  ///< set by setNextTimeStepSize
  bool stepSet_ = false;
  double desiredStep_ = std::numeric_limits<double>::max();
  double maxStep_ = std::numeric_limits<double>::max();
  bool tentative_ = false;  ///< a step solved and not accepted: the simulation holds its end state
  bool converged_ = false;
  double acceptedTime_ = 0.0;             ///< the step's start (while a step is being solved)
  std::vector<double> acceptedState_;    ///< this rank's share at the step's start
  std::string failure_;
  std::vector<double> q_, v_;  ///< scratch for wholeState
};

}  // namespace pike
}  // namespace catena
