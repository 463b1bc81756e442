#pragma once
/// \file Driver_Evaluators.hpp
/// The formulations a user can pick with --method.
#include <memory>
#include <string>

#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::driver {

/// "recursive" (the O(n) sweep) or "mass-matrix" (the O(n^3) reference).
inline std::unique_ptr<dynamics::DynamicsEvaluator> makeEvaluator(const model::Model& m,
                                                                  const std::string& method)
{
  if (method == "recursive") return std::make_unique<dynamics::RecursiveDynamics>(m);
  if (method == "mass-matrix") return std::make_unique<dynamics::MassMatrixDynamics>(m);
  throw std::invalid_argument("--method '" + method + "' is not one of 'recursive', 'mass-matrix'");
}

}  // namespace catena::driver
