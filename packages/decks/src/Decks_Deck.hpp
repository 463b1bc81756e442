#pragma once
/// \file Decks_Deck.hpp
/// An input deck: a Teuchos ParameterList XML file (format in
/// docs/input-decks.md) read, validated and turned into a Model, an initial
/// state and run options. Teuchos stays behind this header.
#include <string>
#include <vector>

#include "Dynamics_Integrator.hpp"
#include "Model_Model.hpp"

namespace catena::decks {

struct OutputOptions {
  std::string file;            ///< results file; default: the deck's name with .h5
  double interval = 0.01;      ///< simulated time between output rows [s]
  int flushInterval = 50;      ///< rows between flushes to disk
  bool overwrite = false;      ///< replace an existing results file
  double progressInterval = 2.0;  ///< wall-clock seconds between progress lines (0: none)
};

struct Deck {
  std::string file;   ///< path it was read from
  std::string text;   ///< the XML text, stored with the results
  std::string title;
  model::Model model;
  std::vector<double> q0, v0;  ///< initial state, model order (nq, nv)
  dynamics::IntegratorOptions integration;
  double finalTime = 1.0;
  OutputOptions output;
};

/// Reads and checks a deck file; throws DeckError with "<file>: <path>: <what>".
Deck readDeck(const std::string& file);

/// The same for XML text already in memory; `file` names it in messages.
Deck parseDeck(const std::string& xml, const std::string& file);

}  // namespace catena::decks
