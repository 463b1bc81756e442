#include "Decks_Validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Teuchos_Array.hpp>

#include "Model_Text.hpp"

namespace catena::decks {

namespace {

std::string typeName(const Teuchos::ParameterEntry& e)
{
  if (e.isList()) return "sublist";
  const std::string t = e.getAny(false).typeName();
  if (t == "double") return "double";
  if (t == "int") return "int";
  if (t == "bool") return "bool";
  if (t.find("basic_string") != std::string::npos || t == "string") return "string";
  if (t.find("Array<double>") != std::string::npos) return "Array(double)";
  if (t.find("Array<int>") != std::string::npos) return "Array(int)";
  if (t.find("Array<") != std::string::npos && t.find("string") != std::string::npos)
    return "Array(string)";
  return t;
}

std::string suggestion(const std::string& name, const Teuchos::ParameterList& valid)
{
  std::string best;
  std::size_t bestDist = 4;
  for (auto it = valid.begin(); it != valid.end(); ++it) {
    const std::size_t d = model::editDistance(name, valid.name(it));
    if (d < bestDist) {
      bestDist = d;
      best = valid.name(it);
    }
  }
  if (!best.empty()) return " (did you mean '" + best + "'?)";
  std::string all;
  for (auto it = valid.begin(); it != valid.end(); ++it)
    all += (all.empty() ? "" : ", ") + std::string("'") + valid.name(it) + "'";
  return " (valid: " + all + ")";
}

/// A double a deck may hold: finite, and of a size a model can mean.
void checkValue(double x, const std::string& what, const DeckPath& where)
{
  if (std::isfinite(x) && std::abs(x) <= kLargestValue) return;
  std::ostringstream os;
  os << what << " is " << x << ": " << (std::isfinite(x) ? "out of range (|value| <= 1e15)" : "not a finite number");
  where.fail(os.str());
}

/// The double and Array(double) entries of `pl` (not its sublists) are finite and in range.
void checkValues(const Teuchos::ParameterList& pl, const DeckPath& where)
{
  for (auto it = pl.begin(); it != pl.end(); ++it) {
    const Teuchos::ParameterEntry& e = pl.entry(it);
    const std::string& name = pl.name(it);
    if (e.isType<double>()) {
      checkValue(Teuchos::getValue<double>(e), "'" + name + "'", where);
    } else if (e.isType<Teuchos::Array<double>>()) {
      const auto& a = Teuchos::getValue<Teuchos::Array<double>>(e);
      for (Teuchos::Array<double>::size_type i = 0; i < a.size(); ++i)
        checkValue(a[i], "'" + name + "' entry " + std::to_string(i + 1) + " of " + std::to_string(a.size()), where);
    }
  }
}

}  // namespace

void DeckPath::fail(const std::string& what) const { throw DeckError(file + ": " + path + ": " + what); }

void validateAndSetDefaults(Teuchos::ParameterList& given, const Teuchos::ParameterList& valid,
                            const DeckPath& where)
{
  for (auto it = given.begin(); it != given.end(); ++it) {
    const std::string& name = given.name(it);
    if (!valid.isParameter(name))
      where.fail("unknown parameter '" + name + "'" + suggestion(name, valid));
    const Teuchos::ParameterEntry& g = given.entry(it);
    const Teuchos::ParameterEntry& v = *valid.getEntryPtr(name);
    const std::string gt = typeName(g), vt = typeName(v);
    if (gt == vt) continue;
    if (vt == "double" && gt == "int") {
      given.set(name, static_cast<double>(Teuchos::getValue<int>(g)));
      continue;
    }
    if (vt == "Array(double)" && gt == "Array(int)") {
      const auto a = Teuchos::getValue<Teuchos::Array<int>>(g);
      given.set(name, Teuchos::Array<double>(a.begin(), a.end()));
      continue;
    }
    where.fail("'" + name + "' has type " + gt + ", expected " + vt +
               (v.docString().empty() ? "" : " (" + v.docString() + ")"));
  }
  checkValues(given, where);
  for (auto it = valid.begin(); it != valid.end(); ++it) {
    const std::string& name = valid.name(it);
    const Teuchos::ParameterEntry& v = valid.entry(it);
    if (v.isList()) {
      // an empty valid sublist marks user-named entries checked by the caller
      Teuchos::ParameterList& sub = given.sublist(name);
      if (valid.sublist(name).numParams() > 0)
        validateAndSetDefaults(sub, valid.sublist(name), where.sub(name));
    } else if (!given.isParameter(name)) {
      given.setEntry(name, v);
    }
  }
}

double getDouble(const Teuchos::ParameterList& pl, const std::string& name)
{
  return pl.get<double>(name);
}

std::vector<double> getArray(const Teuchos::ParameterList& pl, const std::string& name, int n,
                             const DeckPath& where)
{
  const auto a = pl.get<Teuchos::Array<double>>(name);
  if (n >= 0 && static_cast<int>(a.size()) != n)
    where.fail("'" + name + "' needs " + std::to_string(n) + " values, got " +
               std::to_string(a.size()));
  return std::vector<double>(a.begin(), a.end());
}

std::string getChoice(const Teuchos::ParameterList& pl, const std::string& name,
                      const std::vector<std::string>& choices, const DeckPath& where)
{
  const std::string value = pl.get<std::string>(name);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  std::string all;
  for (const auto& c : choices) all += (all.empty() ? "'" : ", '") + c + "'";
  where.fail("'" + name + "' = '" + value + "' is not one of " + all);
}

}  // namespace catena::decks
