#pragma once
/// \file Support_Lagrange.hpp
/// An independent solution of closed-loop dynamics by Lagrange multipliers:
/// the O(n^3) mass matrix M and bias Q of the tree, loop constraint rows C
/// built from the joint frames (not from Catena's chi), their velocity-product
/// term by central differences, and [M C^T; C 0] solved by the null-space
/// method with a minimum-norm multiplier (so redundant loops are fine too).
#include <vector>

#include <Eigen/QR>

#include "Dynamics_MassMatrix.hpp"

namespace catena::test {

/// Phi(q, v) = C(q) v stacked over all loop joints.
Eigen::VectorXd loopVelocities(const model::Model& m, dynamics::MassMatrixDynamics& mm,
                               const std::vector<double>& q, const std::vector<double>& v);
/// C(q), column by column from unit speeds.
Eigen::MatrixXd loopJacobian(const model::Model& m, dynamics::MassMatrixDynamics& mm, const std::vector<double>& q);
/// Rank-revealing decomposition for minimum-norm solves (threshold 1e-10).
Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> minimumNorm(const Eigen::MatrixXd& A);
/// qdd of the closed system at time t: M qdd = Q + C^T mu, C qdd = gamma. (q, v) must satisfy the loops.
std::vector<double> lagrangeQdd(const model::Model& m, const std::vector<double>& q, const std::vector<double>& v,
                                double t = 0.2);
/// A random v with C v = 0.
std::vector<double> admissibleSpeeds(const model::Model& m, const std::vector<double>& q, unsigned seed);

}  // namespace catena::test
