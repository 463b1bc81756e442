#pragma once
/// \file catena.hpp
/// Catena's umbrella header for applications: the facade catena::Simulation
/// and the deck reader, with the version. The Thyra ModelEvaluator
/// (<catena/Catena_ThyraModelEvaluator.hpp>) and the Pike adapter
/// (<catena/Catena_PikeBlackBox.hpp>) have headers of their own, so a
/// program that needs neither does not compile Thyra's or Pike's headers.
/// docs/library.md is the guide.
#include <catena/version.hpp>

#include "Catena_Simulation.hpp"
#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"
#include "Dynamics_StatePartition.hpp"
#include "Model_Model.hpp"
