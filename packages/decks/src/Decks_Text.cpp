// A deck's text, checked before Teuchos turns it into a ParameterList:
// what Teuchos would read wrongly or not survive (trailing junk after a
// number, a fraction given as an int, a non-finite value, nesting deep
// enough to overflow its recursion, a file that is no deck at all), each
// with the file and the parameter named.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <Teuchos_StringInputStream.hpp>
#include <Teuchos_XMLObject.hpp>
#include <Teuchos_XMLParser.hpp>

#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"
#include "Model_Text.hpp"

namespace catena::decks {

namespace {

/// The deepest nesting of XML elements, found without recursion; stops
/// counting past `limit`. Comments, processing instructions and
/// declarations do not nest.
int elementDepth(const std::string& text, int limit)
{
  int depth = 0, deepest = 0;
  for (std::size_t i = text.find('<'); i != std::string::npos; i = text.find('<', i + 1)) {
    if (text.compare(i, 4, "<!--") == 0) {
      i = text.find("-->", i + 4);
    } else if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) {
      i = text.find('>', i + 2);
    } else if (text.compare(i, 2, "</") == 0) {
      --depth;
      i = text.find('>', i + 2);
    } else {
      // a quoted '>' inside an attribute does not end the tag
      std::size_t j = i + 1;
      for (char quote = 0; j < text.size() && (quote || text[j] != '>'); ++j)
        if (text[j] == '"' || text[j] == '\'') quote = quote == text[j] ? 0 : (quote ? quote : text[j]);
      if (j >= text.size()) break;
      if (text[j - 1] != '/') deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
      i = j;
    }
    if (i == std::string::npos) break;
  }
  return deepest;
}

std::string trim(const std::string& s)
{
  const std::size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

bool isDouble(const std::string& s)
{
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(t.c_str(), &end);
  return *end == '\0' && std::isfinite(x) && errno != ERANGE;
}

bool isInt(const std::string& s)
{
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(t.c_str(), &end, 10);
  return *end == '\0' && errno != ERANGE && x >= std::numeric_limits<int>::min() &&
         x <= std::numeric_limits<int>::max();
}

bool isBool(const std::string& s)
{
  std::string t = trim(s);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t == "true" || t == "false" || t == "1" || t == "0";
}

/// "{a, b, c}" (or "{}") whose every entry passes `entry`.
template <class Entry>
bool isArray(const std::string& s, Entry entry)
{
  const std::string t = trim(s);
  if (t.size() < 2 || t.front() != '{' || t.back() != '}') return false;
  const std::string inner = trim(t.substr(1, t.size() - 2));
  if (inner.empty()) return true;
  std::istringstream is(inner);
  for (std::string item; std::getline(is, item, ',');)
    if (!entry(item)) return false;
  return inner.back() != ',';
}

/// The value checks of one Parameter element.
void checkParameter(const Teuchos::XMLObject& p, const DeckPath& where)
{
  if (!p.hasAttribute("name") || !p.hasAttribute("type") || !p.hasAttribute("value")) return;  // Teuchos says so
  const std::string& name = p.getAttribute("name");
  const std::string& type = p.getAttribute("type");
  const std::string& value = p.getAttribute("value");
  const char* expected = nullptr;
  if (type == "double" && !isDouble(value)) expected = "a finite double";
  if (type == "int" && !isInt(value)) expected = "an int (a whole number of at most 10 digits)";
  if (type == "bool" && !isBool(value)) expected = "true or false";
  if (type == "Array(double)" && !isArray(value, isDouble)) expected = "an Array(double) such as {1.0, 0, 2.5}, finite entries";
  if (type == "Array(int)" && !isArray(value, isInt)) expected = "an Array(int) such as {1, 2, 3}";
  if (expected) where.fail("'" + name + "' = '" + value + "' is not " + expected);
}

void checkElements(const Teuchos::XMLObject& list, const DeckPath& where)
{
  for (int i = 0; i < list.numChildren(); ++i) {
    const Teuchos::XMLObject& c = list.getChild(i);
    if (c.getTag() == "Parameter") {
      checkParameter(c, where);
    } else if (c.getTag() == "ParameterList") {
      checkElements(c, where.sub(c.hasAttribute("name") ? c.getAttribute("name") : "?"));
    }
  }
}

}  // namespace

std::string teuchosReason(const std::string& what) { return model::trilinosReason(what); }

void checkDeckText(const std::string& text, const std::string& file)
{
  if (text.size() > kMaxDeckBytes)
    throw DeckError(file + ": the deck is " + std::to_string(text.size()) + " bytes, more than a deck may be (" +
                    std::to_string(kMaxDeckBytes) + ")");
  if (text.find('\0') != std::string::npos) throw DeckError(file + ": not a deck: the file holds binary data");
  if (isYamlDeck(file)) return;  // Teuchos' YAML reader types the values itself
  if (elementDepth(text, kMaxDeckDepth) > kMaxDeckDepth)
    throw DeckError(file + ": the deck nests its lists more than " + std::to_string(kMaxDeckDepth) + " deep");
  Teuchos::XMLObject root;
  try {
    root = Teuchos::XMLParser(Teuchos::rcp(new Teuchos::StringInputStream(text))).parse();
  } catch (const std::exception& e) {
    throw DeckError(file + ": not a valid Teuchos ParameterList XML deck: " + teuchosReason(e.what()));
  }
  if (root.getTag() != "ParameterList")
    throw DeckError(file + ": the deck's top element is <" + root.getTag() + ">, not <ParameterList name=\"Catena\">");
  const std::string name = root.hasAttribute("name") ? root.getAttribute("name") : "";
  if (name != "Catena")
    throw DeckError(file + ": the deck's top list is named '" + name + "', not 'Catena'");
  checkElements(root, DeckPath{file, "Catena"});
}

std::string readDeckText(const std::string& file)
{
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0)
    throw DeckError(file + ": cannot open the deck file for reading: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw DeckError(file + ": not a regular file (a deck is a file of text)");
  if (static_cast<unsigned long long>(st.st_size) > kMaxDeckBytes)
    throw DeckError(file + ": the deck is " + std::to_string(st.st_size) + " bytes, more than a deck may be (" +
                    std::to_string(kMaxDeckBytes) + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DeckError(file + ": cannot open the deck file for reading");
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

}  // namespace catena::decks
