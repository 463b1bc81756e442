#pragma once
/// \file Decks_Validation.hpp
/// Checking a user's ParameterList against a list of valid parameters, with
/// one-line messages that name the deck file, the sublist path and what was
/// expected. Teuchos' own validator messages run over many lines; users read
/// ours.
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <Teuchos_Array.hpp>
#include <Teuchos_ParameterList.hpp>

namespace catena::decks {

/// An Array(double) default value: Teuchos 13.2 has no initializer-list constructor.
inline Teuchos::Array<double> doubles(std::initializer_list<double> values)
{
  return Teuchos::Array<double>(values.begin(), values.end());
}

/// A bad deck: the message is "<file>: <Sublist/Path>: <what>".
class DeckError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Where in the deck a list sits, for messages.
struct DeckPath {
  std::string file;
  std::string path;  ///< e.g. "Catena/Model/Joints/elbow"

  DeckPath sub(const std::string& name) const { return {file, path + "/" + name}; }
  [[noreturn]] void fail(const std::string& what) const;
};

/// The largest magnitude a double of a deck may have: a value beyond it
/// (1e308, say) means a mistake, not a model.
inline constexpr double kLargestValue = 1e15;

/// Every parameter of `given` must exist in `valid` with a compatible type
/// (an int may stand for a double), and every double, and every entry of an
/// Array(double), must be finite and at most kLargestValue in magnitude;
/// sublists are checked recursively where `valid` has a non-empty sublist
/// (an empty one, like "Bodies", holds user-named entries that the caller
/// checks). Missing parameters then take their defaults.
void validateAndSetDefaults(Teuchos::ParameterList& given, const Teuchos::ParameterList& valid,
                            const DeckPath& where);

/// Reads a parameter that validateAndSetDefaults() has checked; converts int to double.
double getDouble(const Teuchos::ParameterList& pl, const std::string& name);

/// Reads an Array(double) parameter of exactly n entries (n < 0: any length).
std::vector<double> getArray(const Teuchos::ParameterList& pl, const std::string& name, int n,
                             const DeckPath& where);

/// A required string naming a choice among `choices`.
std::string getChoice(const Teuchos::ParameterList& pl, const std::string& name,
                      const std::vector<std::string>& choices, const DeckPath& where);

}  // namespace catena::decks
