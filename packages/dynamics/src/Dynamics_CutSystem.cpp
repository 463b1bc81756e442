#include "Dynamics_CutSystem.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace catena::dynamics {

CutSystemSolver::WarningSink CutSystemSolver::defaultWarningSink()
{
  return [](const std::string& w) { std::cerr << "catena: warning: " << w << "\n"; };
}

void CutSystemSolver::reportConditioning(const CutSet& cuts, double t, const GammaConditioning& c)
{
  const bool singular = c.rank < c.rows;
  if (singular) ++singularSolves_;
  const bool ill = !singular && c.pivotRatio < kIllConditionedPivotRatio;
  const bool news = singular ? c.rank != reportedRank_ : (ill && !reportedIllConditioned_);
  if (!singular) reportedRank_ = -1;
  reportedIllConditioned_ = ill;
  if (!news || !warn_) return;
  std::ostringstream os;
  os.precision(6);
  os << "t = " << t << " s: Gamma ";
  if (singular) {
    reportedRank_ = c.rank;
    os << "is singular (rank " << c.rank << " of " << c.rows << " rows)";
  } else {
    os << "is badly conditioned (pivot ratio " << c.pivotRatio << ")";
  }
  if (!c.dependentCuts.empty()) {
    os << ": the constraints of cut joint" << (c.dependentCuts.size() > 1 ? "s " : " ");
    for (std::size_t i = 0; i < c.dependentCuts.size(); ++i)
      os << (i ? ", '" : "'") << cuts.cuts()[c.dependentCuts[i]].name << "'";
    os << (singular ? " are redundant or locked" : " are nearly dependent");
  }
  if (singular) os << "; using the minimum-norm solution (loads not unique, accelerations are)";
  warn_(os.str());
}

void assembleDense(const CutSet& cuts, const CutSystemValues& values, Eigen::MatrixXd& gamma,
                   Eigen::VectorXd& psi)
{
  const int n = cuts.rowCount();
  gamma.setZero(n, n);
  psi.setZero(n);
  for (const auto& b : values.gamma) {
    const model::CutJoint& r = cuts.cuts()[b.rowCut];
    const model::CutJoint& c = cuts.cuts()[b.colCut];
    const double* v = values.value(b);
    for (int i = 0; i < r.rows; ++i)
      for (int j = 0; j < c.rows; ++j) gamma(r.rowAdr + i, c.rowAdr + j) += *v++;
  }
  for (const auto& p : values.psi) {
    const model::CutJoint& r = cuts.cuts()[p.cut];
    psi.segment(r.rowAdr, r.rows) += p.value.head(r.rows);
  }
}

Eigen::VectorXd solveMinimumNorm(const CutSet& cuts, const Eigen::MatrixXd& gamma,
                                 const Eigen::VectorXd& psi, GammaConditioning& cond)
{
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gamma);
  const Eigen::VectorXd& lam = eig.eigenvalues();  // increasing
  const Eigen::MatrixXd& V = eig.eigenvectors();
  const int n = static_cast<int>(lam.size());
  const double top = n > 0 ? std::max(lam[n - 1], 0.0) : 0.0;
  const double cutoff = kSingularPivotRatio * top;
  cond.rows = n;
  cond.rank = 0;
  cond.pivotRatio = n > 0 && top > 0.0 ? std::max(lam[0], 0.0) / top : 0.0;
  cond.dependentCuts.clear();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd nullWeight = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (lam[i] > cutoff) {
      ++cond.rank;
      x += V.col(i) * (V.col(i).dot(psi) / lam[i]);
    } else {
      nullWeight += V.col(i).cwiseAbs2();
    }
  }
  // a cut takes part in the null space where its rows carry a fair share of a null vector
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts.cuts()[c];
    if (nullWeight.segment(cut.rowAdr, cut.rows).sum() > 1e-3) cond.dependentCuts.push_back(static_cast<int>(c));
  }
  return x;
}

void DenseCutSolver::solve(const CutSet& cuts, const CutSystemValues& values, double t, bool,
                           std::vector<double>& lambda)
{
  Eigen::MatrixXd gamma;
  Eigen::VectorXd psi;
  assembleDense(cuts, values, gamma, psi);
  Eigen::Map<Eigen::VectorXd> x(lambda.data(), lambda.size());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(gamma);
  const Eigen::VectorXd d = ldlt.vectorD().cwiseAbs();
  const double ratio = d.size() > 0 && d.maxCoeff() > 0.0 ? d.minCoeff() / d.maxCoeff() : 1.0;
  GammaConditioning cond;
  if (ratio < kIllConditionedPivotRatio) {
    // the eigendecomposition tells singular from merely ill-conditioned, and names the cuts
    x = solveMinimumNorm(cuts, gamma, psi, cond);
    if (cond.rank == cond.rows) x = ldlt.solve(psi);
  } else {
    cond.rows = cond.rank = static_cast<int>(gamma.rows());
    cond.pivotRatio = ratio;
    x = ldlt.solve(psi);
  }
  reportConditioning(cuts, t, cond);
}

}  // namespace catena::dynamics
