#pragma once
/// \file Catena_Simulation.hpp
/// catena::Simulation: Catena as a component of a larger Trilinos
/// application. Built from a Teuchos::ParameterList (a deck's "Catena" list,
/// validated as decks are) and the communicator it is to run on; it
/// evaluates q-double-dot, steps in time and writes results. Every MPI call
/// goes through that communicator; nothing is initialized or finalized.
/// docs/library.md has the contract, the state layout and the rules.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Teuchos_RCP.hpp>

#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_Integrator.hpp"
#include "Model_CutSet.hpp"
#include "Model_Model.hpp"

namespace Teuchos {
class ParameterList;
template <class Ordinal>
class Comm;
}  // namespace Teuchos

namespace catena {

namespace decks {
struct Deck;
}
namespace dynamics {
class StatePartition;
}

/// Choices a program makes beside the deck.
struct SimulationOptions {
  /// "auto" (the hybrid method where the deck cuts joints, has loops or the
  /// communicator has several ranks, else the O(n) recursion), "recursive",
  /// "mass-matrix" or "hybrid".
  std::string method = "auto";
  /// Under several ranks: each rank integrates only its subchains' share of
  /// the state (false, or a deck that projects onto loop constraints: the
  /// whole state on every rank).
  bool distributeState = true;
};

class Simulation {
public:
  /// \param deck the deck's "Catena" list (docs/input-decks.md; the list's
  ///   own name is not read), validated with the same messages as a deck
  ///   file, which name `source`
  /// \param comm the ranks to run on (an MPI communicator, a sub-communicator
  ///   of the application's, or a serial one); collective over it
  /// \throws decks::DeckError (a std::runtime_error) for an invalid deck
  Simulation(const Teuchos::ParameterList& deck, Teuchos::RCP<const Teuchos::Comm<int>> comm,
             const SimulationOptions& options = {}, const std::string& source = "parameter list");
  /// A deck already read (decks::readDeck, readDeckFile()).
  Simulation(decks::Deck deck, Teuchos::RCP<const Teuchos::Comm<int>> comm, const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // --- parameters --------------------------------------------------------
  /// Every parameter a deck may hold, with defaults and doc strings,
  /// including Catena's keys of "Linear Solver" (with the default Belos
  /// solver's own) and "Preconditioner" (with Ifpack2's).
  static Teuchos::RCP<const Teuchos::ParameterList> validParameters();
  /// Teuchos::ParameterListAcceptor's shape: validParameters().
  Teuchos::RCP<const Teuchos::ParameterList> getValidParameters() const;
  /// The deck as read, with every default filled in.
  Teuchos::RCP<const Teuchos::ParameterList> getParameterList() const;

  // --- what runs where ---------------------------------------------------
  const model::Model& model() const;
  const decks::Deck& deck() const;
  const Teuchos::RCP<const Teuchos::Comm<int>>& comm() const;
  int rank() const;
  int size() const;
  /// "hybrid, Pseudo Block CG + RELAXATION, 3 cuts, 4 subchains on 2 ranks, state distributed", ...
  std::string description() const;
  /// The cut set (none cut for the sequential methods).
  const model::CutSet& cuts() const;
  /// Whether each rank holds only its share of the state.
  bool distributedState() const;
  /// This rank's share of x = [q; v]: the joints of its bodies, [q share; v
  /// share] in model order; the whole state where not distributed.
  const dynamics::StatePartition& stateLayout() const;
  /// Model-layout indices of this rank's entries of q (nq) and v (nv), in
  /// the order of the share (stateLayout()).
  std::vector<int> ownedCoordinates() const;
  std::vector<int> ownedSpeeds() const;

  // --- evaluation --------------------------------------------------------
  /// q-double-dot at the deck's initial state, in deck joint order,
  /// complete on every rank: exactly what `catena accel` prints. Collective.
  std::vector<double> initialAccelerations();
  /// q-double-dot (model order, nv) at (t, q, v) (model order, nq and nv):
  /// this rank reads its share's entries of q and v and writes its share's
  /// entries of qdd (all of them where the state is not distributed).
  /// Joints with specified motion must hold their specified q and v.
  /// Collective. The external loads set before are included.
  void accelerations(double t, const std::vector<double>& q, const std::vector<double>& v, std::vector<double>& qdd);
  /// F_c of the last evaluation: the cut joints' constraint load measure
  /// numbers (eq. 35, cuts().rowCount(), columns as cuts()), complete on
  /// every rank. Collective.
  std::vector<double> cutLoads();
  /// The rows of Gamma dropped as repeating others' constraints: first the
  /// out-of-plane rows of planar loops, never formed ("'joint'
  /// out-of-plane row i of k", Model_PlanarLoops.hpp), then those the
  /// solver drops ("'joint' row r of R", R the cut's rows in Gamma,
  /// CutJoint_Redundancy.hpp), found at the first solve; a model with loops
  /// that has not been evaluated yet is evaluated at its initial state
  /// first. The solver's part is empty with the 'Dense' solver (which
  /// solves the whole Gamma in the minimum-norm sense). Collective.
  std::vector<std::string> droppedGammaRows();
  /// Generalized forces that joints with specified motion needed in the
  /// last evaluation (model order, nv), complete on every rank. Collective.
  std::vector<double> drivingForces();

  /// What a joint transmits from its parent onto its child's subtree.
  struct JointReaction {
    spatial::Vec3 force;   ///< [N], world frame
    spatial::Vec3 torque;  ///< [N m], world frame, about the joint's point on the child
  };
  /// Every tree joint's reaction load (model joint order, nbody) at the
  /// current state, on every rank: the constraint load plus what acts along
  /// the joint's free directions (springs, dampers, joint forces, the
  /// driving force of specified motion). By Newton-Euler from the motion,
  /// the applied loads and the loop joints' constraint loads (cutLoads()),
  /// so a cut joint's reaction is what its F_c says it is. Collective (an
  /// evaluation at the current state).
  std::vector<JointReaction> jointReactions();

  /// Loads from outside the model, added at every later evaluation until
  /// changed: force and torque on a body (world frame, the force acting at
  /// the body's mass center) and generalized forces along a joint's speeds.
  /// Set them with the same values on every rank: each rank applies those
  /// of the bodies it sweeps (a cut joint's on both of its ranks).
  void setBodyLoad(int body, const spatial::Vec3& force, const spatial::Vec3& torque);
  void setJointForce(int joint, const std::vector<double>& force);  ///< model joint index, vNum entries
  void clearExternalLoads();
  const dynamics::ExternalLoads& externalLoads() const;

  // --- state and stepping ------------------------------------------------
  double time() const;
  /// This rank's share of x = [q; v] (stateLayout()).
  const std::vector<double>& state() const;
  void setState(double t, const std::vector<double>& x);
  /// The whole state in the model's layout (nq, nv), complete on every rank. Collective.
  void wholeState(std::vector<double>& q, std::vector<double>& v) const;
  /// dx/dt at (t, x) on this rank's share: [q-dot; v-dot]. Collective.
  void stateDerivative(double t, const std::vector<double>& x, std::vector<double>& dxdt);
  /// Integrates with the deck's "Time Integration" from time() to exactly
  /// tEnd (finite), projecting onto loop constraints where the deck asks;
  /// throws std::runtime_error on every rank where the state became
  /// non-finite. Collective.
  void advance(double tEnd);
  const dynamics::IntegratorStats& integratorStats() const;

  /// Energies at the current state (the same on every rank). Collective.
  dynamics::Energy energy() const;
  /// World position of each body's mass center at the current state (nbody,
  /// on every rank). Collective.
  std::vector<spatial::Vec3> bodyPositions() const;

  // --- results -----------------------------------------------------------
  /// Rank 0 creates an HDF5 results file (docs/results.md) and every later
  /// writeRow() appends the current instant; an existing file is refused
  /// unless `overwrite`. Collective; throws on every rank if rank 0 cannot.
  void openResults(const std::string& path, bool overwrite);
  /// One row at the current state (an evaluation). Returns false, on every
  /// rank, where the energy is not finite. Collective.
  bool writeRow(double wallSeconds = 0.0);
  /// The total energy of the last row written (rank 0's; 0 on the others
  /// where the state is distributed).
  double lastRowEnergy() const;
  /// Continues the run recorded in the results file `path` (written by this
  /// deck: its stored deck text must be this one's): the state, time and
  /// integrator counters of its last complete row, or of the row at
  /// `fromTime` (NaN: the last). The next openResults() then starts its file
  /// with the rows up to and including that one, copied, so the run goes on
  /// as if it had not stopped. Returns the row's index. Rank 0 reads;
  /// collective; throws (on every rank) naming the file.
  long long restartFrom(const std::string& path, double fromTime);

  /// Closes the file with a status ("complete", "failed: ..."), and writes
  /// the XDMF file beside it (results::writeXdmf) unless the deck's
  /// Output/'Poses' is false; an XDMF failure throws only for "complete".
  void closeResults(const std::string& status);
  long long rowsWritten() const;
  /// The results path, empty when none is open.
  std::string resultsPath() const;

  /// The deck's Gamma F_c = Psi solver statistics: solves and iterations so
  /// far (0 for a direct solve), the largest relative residual ("" without
  /// a Trilinos solver, or before its first solve).
  std::string solverSummary() const;

  /// Where the Gamma F_c = Psi solver's warnings go (a singular or
  /// ill-conditioned Gamma, said once): std::cerr unless set; an empty
  /// function silences them.
  void setWarningSink(std::function<void(const std::string&)> sink);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A deck file (Teuchos XML, or YAML where it ends in .yaml or .yml) read on
/// rank 0 of `comm` and parsed on every rank, so they report the same
/// errors; Belos and Ifpack2 parameters are validated too. Collective.
decks::Deck readDeckFile(const std::string& file, const Teuchos::RCP<const Teuchos::Comm<int>>& comm);

/// Checks the deck's "Linear Solver" and "Preconditioner" lists against
/// Belos' and Ifpack2's own valid parameters (names and types); throws
/// decks::DeckError naming the file, list and parameter.
void validateSolverLists(const decks::Deck& deck);

}  // namespace catena
