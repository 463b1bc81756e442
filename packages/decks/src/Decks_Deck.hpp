#pragma once
/// \file Decks_Deck.hpp
/// An input deck: a Teuchos ParameterList XML file (format in
/// docs/input-decks.md) read, validated and turned into a Model, an initial
/// state and run options. Teuchos stays behind this header.
#include <memory>
#include <string>
#include <vector>

#include "Dynamics_Integrator.hpp"
#include "Dynamics_LoopJoint.hpp"
#include "Model_CutSet.hpp"
#include "Model_Model.hpp"

namespace Teuchos {
class ParameterList;
}

namespace catena::decks {

/// How the deck cuts the system ("Cut Joints").
struct CutOptions {
  enum class Method { None, All, List, Balanced };
  Method method = Method::None;
  std::vector<int> joints;  ///< model joint indices (List)
  int subchains = 0;        ///< Balanced: subchains wanted, 0 = one per MPI rank
  double handleCost = model::CutSet::kHandleCost;  ///< Balanced: extra work per body of a subchain with distal cuts
  double poseCost = 0.0;  ///< Balanced, a rank per subchain: extra work per proximal body of a floating base (docs/input-decks.md)
  bool reverseCuthillMcKee = true;

  /// The cut set for this model; `ranks` stands in for Subchains = 0.
  model::CutSet cutSet(const model::Model& m, int ranks) const;
};

/// How the loop-closing joints' constraints are kept ("Constraint Stabilization").
struct ConstraintOptions {
  dynamics::BaumgarteGains baumgarte{10.0, 10.0};
  bool project = false;               ///< project q, v onto the constraints after every step
  double projectionTolerance = 1e-10;
  bool assembleInitialState = true;   ///< project the initial state before the run
};

struct OutputOptions {
  std::string file;            ///< results file; default: beside the deck, its name with .h5
  double interval = 0.01;      ///< simulated time between output rows [s]
  int flushInterval = 50;      ///< rows between flushes to disk
  bool overwrite = false;      ///< replace an existing results file
  double progressInterval = 2.0;  ///< wall-clock seconds between progress lines (0: none)
  bool poses = true;           ///< body poses, joint frames and the geometry (and the XDMF file) in the results
};

struct CompareOptions;  // Decks_Compare.hpp

struct Deck {
  std::string file;   ///< path it was read from
  std::string text;   ///< the XML text, stored with the results
  std::string title;
  model::Model model;
  std::vector<double> q0, v0;  ///< initial state, model order (nq, nv)
  /// box edges drawn at each body's mass center (Body/'Visual Size'), body axes [m],
  /// model order (nbody); zero where the deck gives none (the results choose a size)
  std::vector<model::Vec3> visualSize;
  dynamics::IntegratorOptions integration;
  double finalTime = 1.0;
  OutputOptions output;
  CutOptions cuts;
  ConstraintOptions constraints;
  /// "Linear Solver" and "Preconditioner", validated for Catena's own keys;
  /// the rest goes to Belos and Ifpack2 unchanged.
  std::shared_ptr<const Teuchos::ParameterList> linearSolver, preconditioner;
  /// "Compare": the solver configurations of `catena compare` (none when the deck has no such list).
  std::shared_ptr<const CompareOptions> compare;
};

/// Reads and checks a deck file (Teuchos XML; YAML where the name ends in
/// .yaml or .yml); throws DeckError with "<file>: <path>: <what>".
Deck readDeck(const std::string& file);

/// The same for text already in memory; `file` names it in messages (and
/// says by its ending whether the text is YAML).
Deck parseDeck(const std::string& text, const std::string& file);

/// The same for a ParameterList a program already holds (the deck's
/// "Catena" list; its own name is not read); `source` names it in messages.
/// Deck::text gets the list written as XML.
Deck parseDeckList(const Teuchos::ParameterList& list, const std::string& source);

/// Whether a deck file name says YAML (.yaml, .yml).
bool isYamlDeck(const std::string& file);

/// The most a deck may be: bytes of text, and lists nested in lists.
inline constexpr std::size_t kMaxDeckBytes = std::size_t(16) << 20;
inline constexpr int kMaxDeckDepth = 64;

/// A deck file's text: a regular file of at most kMaxDeckBytes (a device,
/// a FIFO or a huge file is refused before anything is read); throws DeckError.
std::string readDeckText(const std::string& file);

/// The checks of a deck's text before Teuchos reads it (parseDeck() runs
/// them): its size, no binary data, nesting at most kMaxDeckDepth, the top
/// list named "Catena", and every double, int, bool and array value exactly
/// of its type (no trailing junk, no fraction in an int, no NaN or Inf).
/// Throws DeckError naming the file and the parameter.
void checkDeckText(const std::string& text, const std::string& file);

/// The reason in a Teuchos exception's message (which starts with a source
/// file and line and a "Throw number"): its last lines, joined.
std::string teuchosReason(const std::string& what);

/// Every parameter of a deck with its default and doc string; the lists
/// whose content other code checks ("Bodies", "Joints", ..., "Compare",
/// "Linear Solver", "Preconditioner") are empty here (docs/input-decks.md).
const Teuchos::ParameterList& validDeckParameters();

}  // namespace catena::decks
