#pragma once
/// \file Model_Text.hpp
/// Words for messages, shared by every package that reads what a user
/// typed: the closest of a list of names (did-you-mean), and the reason in a
/// Trilinos exception's text, on one line; text escaped for XML.
#include <string>
#include <vector>

namespace catena::model {

/// Levenshtein distance, letters compared without case.
std::size_t editDistance(const std::string& a, const std::string& b);

/// " (did you mean 'NAME'?)" for the name of `names` closest to `given`
/// (within a third of its length, at least 3 edits), or "".
std::string didYouMean(const std::string& given, const std::vector<std::string>& names);

/// The reason in a Trilinos exception's message ("FILE:LINE:", a "Throw
/// number", "Throw test that evaluated to true: TEST", then the reason): the
/// reason's lines joined in one; for any other text, its first line.
std::string trilinosReason(const std::string& what);

/// `s` with & < > " ' escaped, for XML text and attribute values.
std::string xmlEscaped(const std::string& s);

}  // namespace catena::model
