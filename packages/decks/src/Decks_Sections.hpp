#pragma once
/// \file Decks_Sections.hpp
/// Internal to the decks package: the readers of the deck's Model sections.
#include <vector>

#include "Decks_Validation.hpp"
#include "Model_Model.hpp"

namespace catena::decks {

/// What the Model sections produce before the builder orders the bodies.
struct ModelInput {
  model::ModelBuilder builder;
  /// Initial coordinates and speeds per builder joint; empty: neutral / zero.
  std::vector<std::vector<double>> q0, v0;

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

/// Rotation matrix of a rotation vector (axis times angle [rad]).
model::Mat3 rotationFromVector(const std::vector<double>& r);

}  // namespace catena::decks
