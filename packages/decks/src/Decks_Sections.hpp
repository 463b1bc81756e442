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
SolverLists readSolverLists(Teuchos::ParameterList linearSolver, Teuchos::ParameterList preconditioner,
                            const DeckPath& where);

/// "Compare" (Decks_Compare.cpp); needs the deck's model, output, cuts and
/// solver lists read, and its checked "Cut Joints" list (the Sweep's default).
CompareOptions readCompare(Teuchos::ParameterList& compare, const DeckPath& where, const Deck& deck,
                           const Teuchos::ParameterList& deckCuts);

/// Rotation matrix of a rotation vector (axis times angle [rad]).
model::Mat3 rotationFromVector(const std::vector<double>& r);

}  // namespace catena::decks
