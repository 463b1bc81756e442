#pragma once
/// \file CutJoint_SolverTypes.hpp
/// The Trilinos types of the Gamma F_c = Psi solver and the keys Catena
/// reads itself, shared by its two sources (CutJoint_Solver.cpp: the solves;
/// CutJoint_SolverParameters.cpp: the parameter checks). Private: Trilinos
/// headers stay out of the installed ones.
#include <string>

#include <Amesos2.hpp>
#include <BelosSolverFactory.hpp>
#ifdef __clang__
#include <BelosSolverFactory_Generic.hpp>
#endif
#include <BelosSolverManager.hpp>
#include <BelosTpetraAdapter.hpp>
#include <Ifpack2_Preconditioner.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Tpetra_CrsMatrix.hpp>
#include <Tpetra_MultiVector.hpp>

namespace catena::cutjoint::detail {

// the Tpetra types, declared once
using SC = double;
using map_type = Tpetra::Map<>;
using LO = map_type::local_ordinal_type;
using GO = map_type::global_ordinal_type;
using graph_type = Tpetra::CrsGraph<>;
using crs_type = Tpetra::CrsMatrix<SC>;
using row_matrix_type = Tpetra::RowMatrix<SC>;
using mv_type = Tpetra::MultiVector<SC>;
using op_type = Tpetra::Operator<SC>;
using prec_type = Ifpack2::Preconditioner<SC>;
using problem_type = Belos::LinearProblem<SC, mv_type, op_type>;
using belos_type = Belos::SolverManager<SC, mv_type, op_type>;
using amesos_type = Amesos2::Solver<crs_type, mv_type>;


/// Catena's own preconditioners (CutJoint_Operators.hpp), beside Ifpack2's.
inline const char* const kOwnPreconditioners[] = {"CUT BLOCKS", "RANK LDLT"};
/// The preconditioner of a deck that names none: RANK LDLT, which took
/// fewer CG iterations and less time than CUT BLOCKS in every case measured
/// (the Fig. 4 chain hybrid and descriptor on 1, 2 and 4 ranks, the four-bar
/// ladder: 1 iteration a solve against 51; bench/README.md)
inline const char* const kDefaultPreconditioner = "RANK LDLT";
inline bool isOwnPreconditioner(const std::string& type)
{
  for (const char* own : kOwnPreconditioners)
    if (type == own) return true;
  return false;
}
/// A Preconditioner list's Type: the one it names; with none, RELAXATION
/// where it sets other (Ifpack2 relaxation) keys, as decks did before
/// Catena's own preconditioners were the default, and kDefaultPreconditioner
/// where it sets nothing.
inline std::string preconditionerType(const Teuchos::ParameterList& pc)
{
  if (pc.isType<std::string>("Type")) return pc.get<std::string>("Type");
  for (auto it = pc.begin(); it != pc.end(); ++it)
    if (pc.name(it) != "Type") return "RELAXATION";
  return kDefaultPreconditioner;
}

/// "Linear Solver" keys that are Catena's, not Belos'.
inline const char* const kOwnKeys[] = {"Solver Type", "Hold Order", "Direct Solver"};

using belos_factory_type = Belos::SolverFactory<SC, mv_type, op_type>;

/// Belos' solver factory, with its solvers registered where this code looks.
/// Belos keeps the registry in a function-local static of a class template
/// (Impl::SolverFactoryParent::get_solverManagers); clang mangles its name
/// with an ABI tag that GCC leaves out, so code built by clang (the sanitizer
/// build, docs/reliability.md) has its own, empty registry, not the one
/// Debian's GCC-built libtrilinos_belostpetra fills. Belos' generic factory
/// registers its solvers in the registry it sees; built by GCC nothing changes.
inline belos_factory_type belosFactory()
{
#ifdef __clang__
  static const Belos::GenericSolverFactory<SC, mv_type, op_type> registerInThisRegistry;
#endif
  return belos_factory_type();
}

template <class T>
T valueOr(const Teuchos::ParameterList& pl, const std::string& name, const T& fallback)
{
  return pl.isParameter(name) ? pl.get<T>(name) : fallback;
}

}  // namespace catena::cutjoint::detail
