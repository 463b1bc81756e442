/// \file CutJoint_SolverKrylov.cpp
/// TrilinosCutSolver's iterative path: the preconditioner (Catena's, or
/// Ifpack2's) and the Belos solver made at the first solve, Belos' CG
/// iteration kept across solves, and a Krylov solve with its hand-over to the
/// sparse solve at a singular position of a loop.
#include "CutJoint_SolverImpl.hpp"

namespace catena::cutjoint {

using namespace detail;

std::vector<std::pair<LO, int>> TrilinosCutSolver::Impl::cutBlocks(const model::CutSet& cuts) const
{
  // the owned rows are the owned cuts' rows, cut by cut (initialize())
  std::vector<std::pair<LO, int>> blocks;
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c)
    if (owner[c] == comm->getRank() && cuts.cuts()[c].rows > 0)
      blocks.emplace_back(ownedMap->getLocalElement(cuts.cuts()[c].rowAdr), cuts.cuts()[c].rows);
  return blocks;
}

void TrilinosCutSolver::Impl::setupSolvers(const model::CutSet& cuts)
{
  if (sparseDirect()) {
    // nothing to build: the pattern was laid out in initialize()
  } else if (solverType == "Direct") {
    if (comm->getSize() > 1)
      throw std::invalid_argument("Linear Solver: 'Direct Solver' = '" + directName +
                                  "' returned wrong solutions on several ranks in Catena's tests with Debian's Trilinos 13.2; use 'Sparse LDLT'");
    if (!Amesos2::query(directName))
      throw std::invalid_argument("Linear Solver: 'Direct Solver' = '" + directName +
                                  "' is not an Amesos2 solver in this Trilinos (try KLU2)");
    direct = Amesos2::create<crs_type, mv_type>(directName, gamma, x, psi);
  } else {
    if (precType == "BLOCK_RELAXATION") {
      // Ifpack2's block relaxation hangs the run when a rank holds no cut rows
      // (its collectives then differ): such runs get point Jacobi instead
      const int mine = ownedMap->getNodeNumElements() > 0 ? 1 : 0;
      int all = 0;
      Teuchos::reduceAll(*comm, Teuchos::REDUCE_MIN, mine, Teuchos::outArg(all));
      if (all == 0) {
        precType = "RELAXATION";
        precond = Teuchos::ParameterList();
        precond.set("relaxation: type", std::string("Jacobi"));
        note = " (BLOCK_RELAXATION replaced: a rank holds no cut rows)";
      }
    }
    if (precType == "CUT BLOCKS") {
      ownPrec = Teuchos::rcp(new CutBlocks(gamma, cutBlocks(cuts)));
    } else if (precType == "RANK LDLT") {
      ownPrec = Teuchos::rcp(new RankLdlt(gamma));
    } else if (precType != "NONE") {
      Ifpack2::Factory factory;
      try {
        prec = factory.create<row_matrix_type>(precType, gamma);
      } catch (const std::exception&) {
        prec = Teuchos::null;
      }
      if (prec.is_null())
        throw std::invalid_argument("Preconditioner: 'Type' = '" + precType +
                                    "' is not an Ifpack2 preconditioner (e.g. RELAXATION, BLOCK_RELAXATION, "
                                    "ILUT, RILUK, CHEBYSHEV, SCHWARZ, NONE)");
      Teuchos::ParameterList p = precond;
      if (precType == "BLOCK_RELAXATION" && !p.isParameter("partitioner: type")) {
        // one block per cut joint: its 6 - nu rows
        const auto blocks = cutBlocks(cuts);
        Teuchos::ArrayRCP<LO> part(ownedMap->getNodeNumElements());
        for (std::size_t b = 0; b < blocks.size(); ++b)
          for (int i = 0; i < blocks[b].second; ++i) part[blocks[b].first + i] = static_cast<LO>(b);
        p.set("partitioner: type", std::string("user"));
        // a rank without cut rows still names one (empty) part, as every rank must
        p.set("partitioner: local parts", static_cast<LO>(std::max<std::size_t>(1, blocks.size())));
        p.set("partitioner: map", part);
      }
      try {
        prec->setParameters(p);
        prec->initialize();
      } catch (const std::exception& e) {
        throw std::invalid_argument("Preconditioner: Ifpack2's " + precType + ": " + model::trilinosReason(e.what()));
      }
    }
    problem = Teuchos::rcp(new problem_type(gammaOp, x, psi));
    const Teuchos::RCP<const op_type> precOp =
        !ownPrec.is_null() ? Teuchos::rcp_implicit_cast<const op_type>(ownPrec) : Teuchos::rcp_implicit_cast<const op_type>(prec);
    if (!precOp.is_null()) {
      // CG and MINRES keep a symmetric operator with a left preconditioner;
      // BiCGStab takes only a right one, which GMRES and TFQMR also accept
      const bool symmetric = (solverType.find("CG") != std::string::npos && solverType.find("BiCG") == std::string::npos) ||
                             solverType.find("MINRES") != std::string::npos;
      if (symmetric) problem->setLeftPrec(precOp);
      else problem->setRightPrec(precOp);
    }
    belos_factory_type factory = belosFactory();
    try {
      belos = factory.create(solverType, Teuchos::parameterList());
    } catch (const std::exception& e) {
      throw std::invalid_argument("Linear Solver: 'Solver Type' = '" + solverType +
                                  "' is not a Belos solver (e.g. 'Pseudo Block CG', 'GMRES', 'MINRES', 'TFQMR', 'BiCGStab')");
    }
    // the deck's keys must be ones this Belos solver knows
    const Teuchos::RCP<const Teuchos::ParameterList> valid = belos->getValidParameters();
    auto params = Teuchos::rcp(new Teuchos::ParameterList(linear));
    for (auto it = params->begin(); it != params->end(); ++it)
      if (!valid->isParameter(params->name(it)))
        throw std::invalid_argument("Linear Solver: Belos '" + solverType + "' has no parameter '" +
                                    params->name(it) + "'");
    if (!params->isParameter("Convergence Tolerance")) params->set("Convergence Tolerance", 1e-10);
    krylovTolerance = params->get<double>("Convergence Tolerance");
    // converge relative to |Psi|, not to the first residual: a warm start then saves iterations
    for (const char* scaling : {"Implicit Residual Scaling", "Explicit Residual Scaling"})
      if (valid->isParameter(scaling) && !params->isParameter(scaling))
        params->set(scaling, std::string("Norm of RHS"));
    try {
      belos->setParameters(params);
    } catch (const std::exception& e) {
      throw std::invalid_argument("Linear Solver: Belos' " + solverType + ": " + model::trilinosReason(e.what()));
    }
    makeKeptCg(*params);
  }
}

bool TrilinosCutSolver::Impl::makeKeptCg(const Teuchos::ParameterList& params)
{
  if (solverType != "Pseudo Block CG" && solverType != "Block CG" && solverType != "CG") return false;
  // the keys the kept iteration honours (anything else: the solver manager)
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string& key = params.name(it);
    if (key == "Convergence Tolerance" || key == "Maximum Iterations" || key == "Assert Positive Definiteness") continue;
    if ((key == "Implicit Residual Scaling" || key == "Explicit Residual Scaling") &&
        params.get<std::string>(key) == "Norm of RHS")
      continue;
    if (key == "Block Size" && params.get<int>(key) == 1) continue;
    if (key == "Estimate Condition Number" && !params.get<bool>(key)) continue;
    return false;
  }
  using test_type = Belos::StatusTest<SC, mv_type, op_type>;
  cgTolerance = valueOr<double>(params, "Convergence Tolerance", 1e-10);
  cgConverged = Teuchos::rcp(new Belos::StatusTestGenResNorm<SC, mv_type, op_type>(cgTolerance));
  cgConverged->defineResForm(Belos::StatusTestGenResNorm<SC, mv_type, op_type>::Implicit, Belos::TwoNorm);
  cgConverged->defineScaleForm(Belos::NormOfRHS, Belos::TwoNorm);
  const Teuchos::RCP<test_type> maxIters =
      Teuchos::rcp(new Belos::StatusTestMaxIters<SC, mv_type, op_type>(valueOr<int>(params, "Maximum Iterations", 1000)));
  cgStop = Teuchos::rcp(new Belos::StatusTestCombo<SC, mv_type, op_type>(
      Belos::StatusTestCombo<SC, mv_type, op_type>::OR, maxIters, Teuchos::rcp_implicit_cast<test_type>(cgConverged)));
  Teuchos::ParameterList iterParams;
  iterParams.set("Assert Positive Definiteness", valueOr<bool>(params, "Assert Positive Definiteness", true));
  const auto printer = Teuchos::rcp(new Belos::OutputManager<SC>(Belos::Errors));
  cg = Teuchos::rcp(new Belos::CGIter<SC, mv_type, op_type>(problem, printer, cgStop, cgConverged, iterParams));
  return true;
}

bool TrilinosCutSolver::Impl::solveKeptCg(std::string& breakdown)
{
  // what Belos::BlockCGSolMgr::solve() does for one right-hand side, less
  // making the iteration and its tests, and less LinearProblem::setProblem()
  // (x and Psi are the same vectors at every solve; it would precondition
  // the start's residual, which the iteration's start does again)
  if (!cgProblemSet) {
    problem->setProblem(x, psi);
    problem->setLSIndex(std::vector<int>{0});  // the current system is x itself, for good
    cgProblemSet = true;
  }
  double sums[2];  // |Psi - Gamma x|^2 and |Psi|^2 on the local rows
  localResidual(sums);
  if (comm->getSize() == 1) {
    // Belos' first test, as Belos makes it (the implicit residual, here the
    // start's own, over |Psi|; absolute where Psi is zero): an exact warm
    // start converges without the iteration's setup (its copies and norms).
    // (On several ranks it would cost a sum over the ranks of its own.)
    const double rn = std::sqrt(sums[0]), bn = std::sqrt(sums[1]);
    if (rn <= cgTolerance * (bn != 0.0 ? bn : 1.0)) {
      stats.iterations = 0;
      measuredResidual = std::make_pair(rn, bn);
      return true;
    }
  }
  cgStop->reset();
  cg->resetNumIters();
  Belos::CGIterationState<SC, mv_type> start;
  start.R = residual;
  try {
    cg->initializeCG(start);
    cg->iterate();
  } catch (const std::exception& e) {
    breakdown = e.what();
  }
  stats.iterations = cg->getNumIters();
  if (breakdown.empty() && stats.iterations == 0) {
    // x did not move: the start's residual, formed above from Gamma x, is
    // the explicit one (as CG is collective, every rank is here or none)
    double global[2] = {sums[0], sums[1]};
    if (comm->getSize() > 1) Teuchos::reduceAll(*comm, Teuchos::REDUCE_SUM, 2, sums, global);
    measuredResidual = std::make_pair(std::sqrt(global[0]), std::sqrt(global[1]));
  }
  return breakdown.empty() && cgConverged->getStatus() == Belos::Passed;
}

void TrilinosCutSolver::sparseSolveIntoSolution(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                                double t)
{
  // a singular position: the sparse regularized solve until the kept rows'
  // Gamma is regular again (a Krylov solver would only stall again)
  Impl& d = *impl_;
  dynamics::GammaConditioning cond;
  Eigen::VectorXd& x = d.sparseX;
  d.solveSparse(cuts, values, cond, x);
  d.singular = d.lastSingular;
  reportConditioning(cuts, t, cond);
  d.unturn(cuts, x);
  auto xv = d.x->getDataNonConst(0);
  for (std::size_t i = 0; i < d.ownedGlobal.size(); ++i) xv[i] = x[d.ownedGlobal[i]];
  d.stats.iterations = 0;
}

bool TrilinosCutSolver::preconditionerFails(const model::CutSet& cuts, double t)
{
  // the preconditioner's own factorizations can fail at a singular
  // position (a block LU of BLOCK_RELAXATION finding its block singular):
  // with loops that is handed to the sparse solve too, on every rank alike
  Impl& d = *impl_;
  std::string precFailure;
  try {
    if (!d.ownPrec.is_null()) d.ownPrec->compute();
    else d.prec->compute();
  } catch (const std::exception& e) {
    precFailure = e.what();
  }
  int failedHere = precFailure.empty() ? 0 : 1, failedAny = failedHere;
  if (d.comm->getSize() > 1) Teuchos::reduceAll(*d.comm, Teuchos::REDUCE_MAX, 1, &failedHere, &failedAny);
  if (failedAny && !cuts.hasLoops())
    throw std::runtime_error("Linear Solver: the preconditioner could not be computed at t = " + std::to_string(t) +
                             (precFailure.empty() ? std::string(" (on another rank)") : ": " + precFailure));
  return failedAny != 0;
}

void TrilinosCutSolver::solveKrylov(const model::CutSet& cuts, const dynamics::CutSystemValues& values, double t)
{
  Impl& d = *impl_;
  SolveStats& st = d.stats;
  if (!d.singular && (!d.prec.is_null() || !d.ownPrec.is_null()) && preconditionerFails(cuts, t)) d.singular = true;
  if (d.singular) {
    sparseSolveIntoSolution(cuts, values, t);
    return;
  }
  // Belos throws on a breakdown (NaN in the residual, as CG on a singular Gamma can give)
  Belos::ReturnType ret = Belos::Unconverged;
  std::string breakdown;
  if (!d.cg.is_null()) {
    ret = d.solveKeptCg(breakdown) ? Belos::Converged : Belos::Unconverged;
    st.condition = -1.0;
  } else {
    d.problem->setProblem(d.x, d.psi);
    d.belos->setProblem(d.problem);
    try {
      ret = d.belos->solve();
    } catch (const std::exception& e) {
      breakdown = e.what();
    }
    st.iterations = d.belos->getNumIters();
    auto cg = Teuchos::rcp_dynamic_cast<Belos::PseudoBlockCGSolMgr<SC, mv_type, op_type>>(d.belos);
    st.condition = (!cg.is_null() && valueOr<bool>(d.linear, "Estimate Condition Number", false))
                       ? cg->getConditionEstimate() : -1.0;
  }
  // a singular position can leave CG's recurrence "converged" while the
  // true residual is not: the explicit residual decides
  if (ret == Belos::Converged && cuts.hasLoops()) {
    if (!d.measuredResidual) d.measuredResidual = d.residualNorms();
    const auto [rn, bn] = *d.measuredResidual;
    if (rn > 10.0 * d.krylovTolerance * std::max(bn, 1e-300)) ret = Belos::Unconverged;
  }
  if (ret == Belos::Converged) return;
  d.measuredResidual.reset();
  // a singular position of a loop (or a badly conditioned Gamma) stalls
  // Krylov solvers: the sparse direct solve takes over (until Gamma is
  // regular again)
  if (cuts.hasLoops()) {
    sparseSolveIntoSolution(cuts, values, t);
    return;
  }
  std::ostringstream os;
  const auto [rn, bn] = d.residualNorms();
  os << "Linear Solver: " << d.solverType << " did not converge at t = " << t << " after " << st.iterations
     << " iterations (relative residual " << (bn > 0.0 ? rn / bn : rn) << ")";
  if (!breakdown.empty()) os << ": it broke down (" << model::trilinosReason(breakdown) << ")";
  os << "; raise 'Maximum Iterations', loosen 'Convergence Tolerance' or use a better 'Preconditioner'";
  throw std::runtime_error(os.str());
}

}  // namespace catena::cutjoint
