#pragma once
/// \file CutJoint_SolverTypes.hpp
/// The Trilinos types of the Gamma F_c = Psi solver and the keys Catena
/// reads itself, shared by its two sources (CutJoint_Solver.cpp: the solves;
/// CutJoint_SolverParameters.cpp: the parameter checks). Private: Trilinos
/// headers stay out of the installed ones.
#include <string>

#include <Amesos2.hpp>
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


/// "Linear Solver" keys that are Catena's, not Belos'.
inline const char* const kOwnKeys[] = {"Solver Type", "Hold Order", "Direct Solver"};

template <class T>
T valueOr(const Teuchos::ParameterList& pl, const std::string& name, const T& fallback)
{
  return pl.isParameter(name) ? pl.get<T>(name) : fallback;
}

}  // namespace catena::cutjoint::detail
