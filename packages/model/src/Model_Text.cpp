#include "Model_Text.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace catena::model {

std::size_t editDistance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string didYouMean(const std::string& given, const std::vector<std::string>& names)
{
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(3, given.size() / 3) + 1;
  for (const std::string& n : names)
    if (const std::size_t d = editDistance(given, n); d < bestDistance) {
      best = n;
      bestDistance = d;
    }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string trilinosReason(const std::string& what)
{
  std::istringstream is(what);
  std::vector<std::string> lines;
  for (std::string line; std::getline(is, line);) {
    const std::size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
    if (a != std::string::npos) lines.push_back(line.substr(a, b - a + 1));
  }
  for (std::size_t i = 0; i + 1 < lines.size(); ++i)
    if (lines[i].rfind("Throw test that evaluated to true", 0) == 0) {
      std::string reason;
      for (std::size_t j = i + 1; j < lines.size(); ++j) reason += (reason.empty() ? "" : " ") + lines[j];
      return reason;
    }
  return lines.empty() ? what : lines.front();
}

std::string xmlEscaped(const std::string& s)
{
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace catena::model
