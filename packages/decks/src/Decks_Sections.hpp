#pragma once
/// \file Decks_Sections.hpp
/// Internal to the decks package: the readers of the deck's sections.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"
#include "Model_Model.hpp"

namespace catena::decks {

/// What the Model sections produce before the builder orders the bodies.
struct ModelInput {
  model::ModelBuilder builder;
  /// Initial coordinates and speeds per builder joint; empty: neutral / zero.
  std::vector<std::vector<double>> q0, v0;
  /// "Visual Size" of the bodies that give one: body name, box edges [m]
  std::vector<std::pair<std::string, model::Vec3>> visualSize;

  int addJoint(const model::Joint& j, const model::Vec3& axis, std::vector<double> q,
               std::vector<double> v);
};

/// "Model/Bodies", "Model/Joints" and "Model/Loads".
void readBodies(Teuchos::ParameterList& bodies, const DeckPath& where, ModelInput& in);
void readJoints(Teuchos::ParameterList& joints, const DeckPath& where, ModelInput& in);
/// "Model/Loop Joints": joints that close loops (always cut; no state of their own).
void readLoopJoints(Teuchos::ParameterList& joints, const DeckPath& where, ModelInput& in);
void readLoads(Teuchos::ParameterList& loads, const DeckPath& where, ModelInput& in);
/// "Model/Generators": chains, stars and k-ary trees of identical bodies.
void readGenerators(Teuchos::ParameterList& generators, const DeckPath& where, ModelInput& in);

/// The valid "Cut Joints" list, also used by each configuration of "Compare".
const Teuchos::ParameterList& validCutJoints();
/// A "Cut Joints" list already checked against validCutJoints().
CutOptions readCutOptions(const Teuchos::ParameterList& cut, const DeckPath& where, const model::Model& m);

/// "Linear Solver" and "Preconditioner" with Catena's keys checked and
/// defaulted; `where` is the list that holds them.
struct SolverLists {
  std::shared_ptr<const Teuchos::ParameterList> linearSolver, preconditioner;
};
/// `krylovTolerance` is the `Convergence Tolerance` a list without one gets
/// (defaultConvergenceTolerance()).
SolverLists readSolverLists(Teuchos::ParameterList linearSolver, Teuchos::ParameterList preconditioner,
                            const DeckPath& where, double krylovTolerance);
/// The Krylov `Convergence Tolerance` of a deck that gives none: 1e-10, and
/// for a deck with loop joints integrated by Dormand-Prince 1e-4 times the
/// tighter of its tolerances where that is smaller, not under 1e-12. Near a
/// loop's singular position Gamma's small eigenvalues turn a residual of
/// 1e-10 |Psi| into an error in qdd that the step-size control sees as noise
/// (the four-bar ladder at 1e-10: tip error 2.2e-3 with CUT BLOCKS, 1.5e-6
/// at 1e-12, in fewer evaluations; bench/README.md).
double defaultConvergenceTolerance(const Deck& deck);

/// "Compare" (Decks_Compare.cpp); needs the deck's model, output, cuts and
/// solver lists read, and its checked "Cut Joints" list (the Sweep's default).
CompareOptions readCompare(Teuchos::ParameterList& compare, const DeckPath& where, const Deck& deck,
                           const Teuchos::ParameterList& deckCuts);

/// Rotation matrix of a rotation vector (axis times angle [rad]).
model::Mat3 rotationFromVector(const std::vector<double>& r);

}  // namespace catena::decks
