#include "Dynamics_LoopProjection.hpp"

#include <algorithm>

#include <Eigen/QR>

#include "Dynamics_LoopJoint.hpp"
#include "Dynamics_Recursive.hpp"

namespace catena::dynamics {

LoopProjector::LoopProjector(const Model& m) : model_(m), kin_(m.nbody())
{
  for (const model::Subchain& sc : m.subchains()) data_.emplace_back(m, sc);
  // the speeds of the joints between ground and either body of a loop joint
  std::vector<bool> moves(m.nbody(), false);
  for (const model::LoopJoint& l : m.loopJoints()) {
    rows_ += l.rows;  // a planar loop's in-plane rows only (Model_PlanarLoops.hpp)
    for (int b : {l.joint.parent, l.joint.child})
      for (int k = b; k >= 0; k = m.parent(k)) moves[k] = true;
  }
  for (int k = 0; k < m.nbody(); ++k)
    if (moves[k] && !m.isPrescribed(k))
      for (int i = 0; i < m.vNum(k); ++i) movers_.push_back(m.vAdr(k) + i);
  C_.setZero(rows_, m.nv());
}

void LoopProjector::kinematics(const double* q, const double* v)
{
  for (SubchainData& d : data_) computeKinematics(model_, q, v, d, kin_, kAllKinematics);
}

Eigen::VectorXd LoopProjector::stacked(bool positions) const
{
  Eigen::VectorXd out(rows_);
  int r = 0;
  for (std::size_t l = 0; l < model_.loopJoints().size(); ++l) {
    const CutKinematics ck = evaluateLoopJoint(model_, static_cast<int>(l), kin_);
    out.segment(r, ck.rows) = (positions ? ck.positionError : ck.velocityError).head(ck.rows);
    r += ck.rows;
  }
  return out;
}

LoopViolation LoopProjector::violation(const double* q, const double* v)
{
  kinematics(q, v);
  LoopViolation out;
  for (std::size_t l = 0; l < model_.loopJoints().size(); ++l) {
    const CutKinematics ck = evaluateLoopJoint(model_, static_cast<int>(l), kin_);
    out.position = std::max(out.position, ck.positionError.norm());
    out.velocity = std::max(out.velocity, ck.velocityError.norm());
  }
  return out;
}

const Eigen::MatrixXd& LoopProjector::jacobian(const double* q)
{
  // chi V_rel is linear in v: column i is its value at the unit speed e_i
  std::vector<double> unit(model_.nv(), 0.0);
  C_.setZero();
  for (int i : movers_) {
    unit[i] = 1.0;
    kinematics(q, unit.data());
    C_.col(i) = stacked(false);
    unit[i] = 0.0;
  }
  return C_;
}

LoopViolation LoopProjector::project(double* q, double* v, double tolerance, int maxIterations)
{
  if (rows_ == 0) return {};
  std::vector<double> qdot(7);
  auto minimumNorm = [](const Eigen::MatrixXd& C) {
    // the threshold before the decomposition: compute() uses it to pick the
    // rank and forms the Z factor for that rank only, so a threshold set
    // afterwards would make solve() read coefficients never written
    // (shared/notes: the run-to-run differences of redundant loops)
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(C.rows(), C.cols());
    cod.setThreshold(1e-10);
    cod.compute(C);
    return cod;
  };
  // coordinates: Gauss-Newton on chi e, each step a minimum-norm speed increment
  for (int it = 0; it < maxIterations; ++it) {
    kinematics(q, v);
    const Eigen::VectorXd e = stacked(true);
    if (e.lpNorm<Eigen::Infinity>() <= tolerance) break;
    const Eigen::VectorXd dv = minimumNorm(jacobian(q)).solve(-e);
    for (int k = 0; k < model_.nbody(); ++k) {
      if (model_.isPrescribed(k)) continue;
      const model::JointType type = model_.joint(k).type;
      model::coordinateRates(type, q + model_.qAdr(k), dv.data() + model_.vAdr(k), qdot.data());
      for (int i = 0; i < model_.qNum(k); ++i) q[model_.qAdr(k) + i] += qdot[i];
      model::normalizeCoordinates(type, q + model_.qAdr(k));
    }
  }
  // speeds: remove the part C v of the velocity that violates the constraints
  const Eigen::MatrixXd& C = jacobian(q);
  Eigen::Map<Eigen::VectorXd> vv(v, model_.nv());
  const Eigen::VectorXd cv = C * vv;
  if (cv.lpNorm<Eigen::Infinity>() > tolerance) vv -= minimumNorm(C).solve(cv);
  return violation(q, v);
}

}  // namespace catena::dynamics
