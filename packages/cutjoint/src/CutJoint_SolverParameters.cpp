// The checks of the "Linear Solver" and "Preconditioner" lists against
// Belos' and Ifpack2's own (TrilinosCutSolver::validate), and the valid
// lists a deck may hold (TrilinosCutSolver::validParameters).
#include <algorithm>
#include <stdexcept>
#include <vector>

#include <BelosSolverFactory.hpp>
#include <Ifpack2_Factory.hpp>
#include <Ifpack2_Parameters.hpp>
#include <Ifpack2_Relaxation.hpp>
#include <Teuchos_DefaultSerialComm.hpp>

#include "CutJoint_Solver.hpp"
#include "CutJoint_SolverTypes.hpp"
#include "Model_Text.hpp"

namespace catena::cutjoint {

using namespace detail;

namespace {

/// A 1 x 1 identity on this process alone: what a preconditioner is tried on
/// when its parameters are checked.
Teuchos::RCP<crs_type> tinyMatrix()
{
  auto comm = Teuchos::rcp(new Teuchos::SerialComm<int>());
  auto map = Teuchos::rcp(new map_type(1, 0, comm));
  auto A = Teuchos::rcp(new crs_type(map, 1));
  const GO col = 0;
  const SC one = 1.0;
  A->insertGlobalValues(0, Teuchos::ArrayView<const GO>(&col, 1), Teuchos::ArrayView<const SC>(&one, 1));
  A->fillComplete();
  return A;
}

/// Whether a parameter can stand in a deck (XML or YAML): the valid lists
/// of Belos hold a few that cannot, such as an output stream.
bool deckType(const Teuchos::ParameterEntry& e)
{
  return e.isList() || e.isType<int>() || e.isType<double>() || e.isType<bool>() || e.isType<std::string>();
}

/// A valid parameter's value and doc string without its validator (Ifpack2's
/// and Belos' validators have no XML form, so a list holding them cannot be
/// written as a deck).
Teuchos::ParameterEntry plainEntry(const Teuchos::ParameterEntry& e)
{
  return Teuchos::ParameterEntry(e.getAny(false), /*isDefault=*/false, /*isList=*/false, e.docString());
}

std::vector<std::string> namesOf(const Teuchos::ParameterList& pl)
{
  std::vector<std::string> names;
  for (auto it = pl.begin(); it != pl.end(); ++it) names.push_back(pl.name(it));
  return names;
}

[[noreturn]] void unknownKey(const std::string& list, const std::string& key, const std::string& whose,
                             const Teuchos::ParameterList& valid)
{
  throw std::invalid_argument(list + ": '" + key + "' is not a parameter of " + whose +
                              model::didYouMean(key, namesOf(valid)));
}

bool isOwnKey(const std::string& key)
{
  return std::find(std::begin(kOwnKeys), std::end(kOwnKeys), key) != std::end(kOwnKeys);
}

Teuchos::RCP<const Teuchos::ParameterList> belosValidParameters(const std::string& type)
{
  belos_factory_type factory = belosFactory();
  return factory.create(type, Teuchos::null)->getValidParameters();
}

/// An Ifpack2 preconditioner's keys and values (NONE: any key is Ifpack2's).
void validateIfpack2(const std::string& prec, const Teuchos::ParameterList& pc)
{
  Teuchos::ParameterList ifpack2;
  // Ifpack2's keys, and those Relaxation knows beyond them
  Ifpack2::getValidParameters(ifpack2);
  if (prec == "RELAXATION") {
    const Ifpack2::Relaxation<row_matrix_type> relaxation(tinyMatrix());
    const Teuchos::RCP<const Teuchos::ParameterList> own = relaxation.getValidParameters();
    for (auto it = own->begin(); it != own->end(); ++it)
      if (!ifpack2.isParameter(own->name(it))) ifpack2.setEntry(own->name(it), plainEntry(own->entry(it)));
  }
  for (auto it = pc.begin(); it != pc.end(); ++it) {
    const std::string& key = pc.name(it);
    if (key != "Type" && !ifpack2.isParameter(key)) unknownKey("Preconditioner", key, "Ifpack2", ifpack2);
  }
  // the values as the solvers will take them: each tried on a 1 x 1 system
  if (prec != "NONE") {
    Teuchos::ParameterList p = pc;
    p.remove("Type", false);
    try {
      auto tried = Ifpack2::Factory().create<row_matrix_type>(prec, tinyMatrix());
      tried->setParameters(p);
    } catch (const std::exception& e) {
      throw std::invalid_argument("Preconditioner: Ifpack2's " + prec + " refuses these parameters: " +
                                  model::trilinosReason(e.what()));
    }
  }
}

}  // namespace

void TrilinosCutSolver::validate(const Teuchos::ParameterList& ls, const Teuchos::ParameterList& pc)
{
  const std::string type = valueOr<std::string>(ls, "Solver Type", "Pseudo Block CG");
  if (type != "Direct" && type != "Dense") {
    belos_factory_type factory = belosFactory();
    if (!factory.isSupported(type)) {
      Teuchos::Array<std::string> names = factory.supportedSolverNames();
      throw std::invalid_argument("Linear Solver: 'Solver Type' = '" + type + "' is not Direct, Dense or a Belos solver" +
                                  model::didYouMean(type, std::vector<std::string>(names.begin(), names.end())));
    }
    const Teuchos::RCP<const Teuchos::ParameterList> valid = belosValidParameters(type);
    for (auto it = ls.begin(); it != ls.end(); ++it) {
      const std::string& key = ls.name(it);
      if (isOwnKey(key)) continue;
      if (!valid->isParameter(key)) unknownKey("Linear Solver", key, "Catena or Belos' " + type, *valid);
      const Teuchos::ParameterEntry& given = ls.entry(it);
      const Teuchos::ParameterEntry& expected = *valid->getEntryPtr(key);
      const bool intForDouble = expected.isType<double>() && given.isType<int>();
      if (given.getAny(false).type() != expected.getAny(false).type() && !intForDouble)
        throw std::invalid_argument("Linear Solver: '" + key + "' must be of type " +
                                    expected.getAny(false).typeName() + " for Belos' " + type + ", got " +
                                    given.getAny(false).typeName());
    }
  }
  if (pc.isParameter("Type")) {
    if (!pc.isType<std::string>("Type")) throw std::invalid_argument("Preconditioner: 'Type' must be a string");
    const std::string prec = pc.get<std::string>("Type");
    if (prec != "NONE" && !isOwnPreconditioner(prec) && !Ifpack2::Factory::isSupported<crs_type>(prec))
      throw std::invalid_argument("Preconditioner: 'Type' = '" + prec + "' is neither Catena's (CUT BLOCKS, RANK LDLT) "
                                  "nor an Ifpack2 preconditioner (RELAXATION, BLOCK_RELAXATION, ILUT, RILUK, CHEBYSHEV, "
                                  "SCHWARZ, ...) nor NONE");
  }
  const std::string prec = preconditionerType(pc);
  if (isOwnPreconditioner(prec)) {
    // Catena's own take no parameters
    for (auto it = pc.begin(); it != pc.end(); ++it)
      if (pc.name(it) != "Type")
        throw std::invalid_argument("Preconditioner: '" + pc.name(it) + "' is not a parameter of Catena's " + prec +
                                    " (it takes none; Ifpack2's keys go with an Ifpack2 'Type')");
  } else {
    validateIfpack2(prec, pc);
  }
  if (type != "Direct" && type != "Dense") {
    auto p = Teuchos::rcp(new Teuchos::ParameterList(ls));
    for (const char* k : kOwnKeys) p->remove(k, false);
    try {
      belosFactory().create(type, p);
    } catch (const std::exception& e) {
      throw std::invalid_argument("Linear Solver: Belos' " + type + " refuses these parameters: " + model::trilinosReason(e.what()));
    }
  }
}

void TrilinosCutSolver::validParameters(Teuchos::ParameterList& ls, Teuchos::ParameterList& pc,
                                        const std::string& belosSolver)
{
  ls.set("Solver Type", std::string("Pseudo Block CG"),
         "Direct, Dense, or a Belos solver: Pseudo Block CG, Block CG, GMRES, MINRES, TFQMR, BiCGStab, ...");
  ls.set("Hold Order", 1, "warm start: 0, 1 or 2 (zero-, first-, second-order hold of earlier F_c)");
  ls.set("Direct Solver", std::string("Sparse LDLT"),
         "Solver Type = Direct: Sparse LDLT (any ranks; eliminated over the ranks where their cuts join neighbours "
         "only, without loops, else summed on every rank), Summed LDLT (always summed), or an Amesos2 solver such as "
         "KLU2 (one rank)");
  const Teuchos::RCP<const Teuchos::ParameterList> belos = belosValidParameters(belosSolver);
  for (auto it = belos->begin(); it != belos->end(); ++it)
    if (!ls.isParameter(belos->name(it)) && deckType(belos->entry(it)) && !belos->entry(it).isList())
      ls.setEntry(belos->name(it), plainEntry(belos->entry(it)));
  ls.set("Convergence Tolerance", 1e-10, "Belos relative residual tolerance (Catena's default)");
  ls.set("Maximum Iterations", 1000, "Belos iteration limit (Catena's default)");
  pc.set("Type", std::string(kDefaultPreconditioner),
         "Catena's RANK LDLT (each rank's rows factored) or CUT BLOCKS (block Jacobi, a block per cut joint), an "
         "Ifpack2 preconditioner (RELAXATION, BLOCK_RELAXATION, ILUT, RILUK, CHEBYSHEV, SCHWARZ), or NONE; with no "
         "Type, a list of Ifpack2 relaxation keys means RELAXATION");
  // RELAXATION's parameters (Ifpack2), with their defaults: for Type = RELAXATION
  const Ifpack2::Relaxation<row_matrix_type> relaxation(tinyMatrix());
  const Teuchos::RCP<const Teuchos::ParameterList> own = relaxation.getValidParameters();
  for (auto it = own->begin(); it != own->end(); ++it)
    if (!pc.isParameter(own->name(it)) && deckType(own->entry(it)) && !own->entry(it).isList())
      pc.setEntry(own->name(it), plainEntry(own->entry(it)));
}

}  // namespace catena::cutjoint
