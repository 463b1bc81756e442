#include "Catena_Output.hpp"

#include <cmath>

namespace catena::component {

Series defineSeries(results::ResultsWriter& w, const model::Model& m, const Evaluator& e,
                    const std::vector<model::Vec3>* visualSize)
{
  using results::Layout;
  Series s;
  s.time = w.defineSeries("time", 1, "simulated time", "s");
  s.q = w.defineSeries("q", m.nq(), "joint coordinates, model order (see /model/coordinate_names)", "m, rad, quaternion", Layout::Matrix);
  s.v = w.defineSeries("v", m.nv(), "generalized speeds, model order (see /model/speed_names)", "m/s, rad/s", Layout::Matrix);
  s.qdd = w.defineSeries("qdd", m.nv(), "generalized accelerations", "m/s^2, rad/s^2", Layout::Matrix);
  s.kinetic = w.defineSeries("energy/kinetic", 1, "kinetic energy", "J");
  s.potential = w.defineSeries("energy/potential", 1, "potential energy: gravity, joint springs, point-to-point springs and tensions", "J");
  s.total = w.defineSeries("energy/total", 1, "kinetic plus potential energy", "J");
  s.linear = w.defineSeries("momentum/linear", 3, "linear momentum, world frame", "kg m/s");
  s.angular = w.defineSeries("momentum/angular", 3, "angular momentum about the world origin", "kg m^2/s");
  s.steps = w.defineSeries("stats/steps", 1, "accepted integration steps so far", "");
  s.rejected = w.defineSeries("stats/rejected_steps", 1, "rejected trial steps so far", "");
  s.stepSize = w.defineSeries("stats/step_size", 1, "last accepted step", "s");
  s.evaluations = w.defineSeries("stats/evaluations", 1, "dynamics evaluations so far", "");
  s.wall = w.defineSeries("stats/wall_time", 1, "wall-clock time since the start", "s");
  if (m.prescribedSpeedCount() > 0)
    s.drive = w.defineSeries("joints/driving_force", m.nv(), "generalized force that specified joints need (0 elsewhere)", "N, N m", Layout::Matrix);
  if (e.hybrid && e.cuts->rowCount() > 0) {
    s.loads = w.defineSeries("cuts/loads", e.cuts->rowCount(), "F_c: constraint load measure numbers of the cut joints (eq. 35), columns as /cuts/row_names", "N, N m", Layout::Matrix);
    std::vector<std::string> rows;
    for (const model::CutJoint& c : e.cuts->cuts())
      for (int r = 0; r < c.rows; ++r) rows.push_back(c.name + ".lambda" + std::to_string(r) + (c.isLoop() ? " (loop)" : ""));
    w.writeLabels("cuts/row_names", rows, "cut joint and load measure number of each column of /cuts/loads (chi-projected, eq. 32)");
  }
  if (e.trilinos) {
    s.iterations = w.defineSeries("solver/iterations", 1, "mean iterations per Gamma F_c = Psi solve since the last row", "");
    s.residual = w.defineSeries("solver/residual", 1, "largest relative residual of the solves since the last row", "");
    s.condition = w.defineSeries("solver/condition", 1, "Belos' condition estimate of the last solve (-1: not estimated)", "");
    s.solves = w.defineSeries("solver/solves", 1, "solves so far", "");
  }
  if (e.solver && e.cuts->hasLoops())
    s.singular = w.defineSeries("solver/singular_solves", 1, "solves so far that found Gamma singular (minimum-norm solution used)", "");
  if (e.hybrid && e.cuts->hasLoops()) {
    s.positionViolation = w.defineSeries("constraints/position_violation", 1,
                                         "largest loop-joint pose violation |chi e| over the loop joints", "m, rad");
    s.velocityViolation = w.defineSeries("constraints/velocity_violation", 1,
                                         "largest loop-joint velocity violation |chi V_rel| over the loop joints", "m/s, rad/s");
  }
  if (visualSize) {
    s.poses = std::make_shared<PoseOutput>(m, e.hybrid ? e.cuts.get() : nullptr, *visualSize);
    s.poses->define(w);
  }
  return s;
}

namespace {

void writeSolverColumns(results::ResultsWriter& w, const Series& s, Evaluator& ev, const std::vector<double>& lambda,
                        const LoopViolations& violations, SolverWindow& window)
{
  if (s.loads >= 0) w.set(s.loads, lambda.data());
  if (ev.trilinos) {
    const cutjoint::SolveStats& st = ev.trilinos->stats();
    const long long solves = st.solves - window.solves, its = st.totalIterations - window.iterations;
    w.set(s.iterations, solves > 0 ? double(its) / double(solves) : 0.0);
    w.set(s.residual, st.residual);
    w.set(s.condition, st.condition);
    w.set(s.solves, double(st.solves));
    window.solves = st.solves;
    window.iterations = st.totalIterations;
  }
  if (s.singular >= 0) w.set(s.singular, double(ev.cutSolver->singularSolves()));
  if (s.positionViolation >= 0) {
    w.set(s.positionViolation, violations.position);
    w.set(s.velocityViolation, violations.velocity);
  }
}

}  // namespace

RowWriter::RowWriter(results::ResultsWriter* w, const Series& s, const model::Model& m, Evaluator& ev,
                     const dynamics::StatePartition& share, const ParallelSession& session)
    : w_(w), s_(s), m_(m), ev_(ev), share_(share), session_(session)
{
  x_.q.assign(m.nq(), 0.0);
  x_.v.assign(m.nv(), 0.0);
  x_.qdd.assign(m.nv(), 0.0);
  x_.drive.assign(m.nv(), 0.0);
  if (ev.hybrid) x_.lambda.assign(ev.cuts->rowCount(), 0.0);
  if (ev.distributed && session.rank() == 0) whole_ = std::make_unique<dynamics::RecursiveDynamics>(m);
}

bool RowWriter::write(double t, const std::vector<double>& x, const dynamics::IntegratorStats& st, double wall,
                      double& totalEnergy)
{
  dynamics::DynamicsEvaluator& dyn = *ev_.dynamics;
  share_.scatter(x.data(), x_.q.data(), x_.v.data());
  dyn.accelerations(t, x_.q.data(), x_.v.data(), x_.qdd.data());
  x_.drive = dyn.drivingForces();
  if (ev_.hybrid) {
    x_.lambda = ev_.hybrid->cutLoads();
    // each rank's over the loop joints its subchains touch
    violations_.position = session_.max(ev_.hybrid->positionViolation());
    violations_.velocity = session_.max(ev_.hybrid->velocityViolation());
  }
  const dynamics::BodyKinematics* kin = &dyn.kinematics();
  if (ev_.distributed) {
    cutjoint::gatherShares(session_, m_, *ev_.cuts, share_.bodies(), ev_.hybrid->ownedRowCuts(), x_);
    if (whole_) kin = &whole_->kinematicsAt(x_.q.data(), x_.v.data());
  }
  double energy = 0.0;
  if (!ev_.distributed || whole_) {
    const dynamics::Energy e = dynamics::computeEnergy(m_, x_.q.data(), *kin);
    energy = totalEnergy = e.total();
    if (w_) writeSeries(t, e, dynamics::computeMomentum(m_, *kin), *kin, st, wall);
  }
  return session_.max(std::isfinite(energy) ? 0 : 1) == 0;
}

void RowWriter::writeSeries(double t, const dynamics::Energy& e, const dynamics::Momentum& p,
                            const dynamics::BodyKinematics& kin, const dynamics::IntegratorStats& st, double wall)
{
  results::ResultsWriter& w = *w_;
  w.beginRow();
  writeSolverColumns(w, s_, ev_, x_.lambda, violations_, window_);
  w.set(s_.time, t);
  w.set(s_.q, x_.q.data());
  w.set(s_.v, x_.v.data());
  w.set(s_.qdd, x_.qdd.data());
  w.set(s_.kinetic, e.kinetic);
  w.set(s_.potential, e.potential);
  w.set(s_.total, e.total());
  w.set(s_.linear, p.linear.data());
  w.set(s_.angular, p.angular.data());
  w.set(s_.steps, static_cast<double>(st.steps));
  w.set(s_.rejected, static_cast<double>(st.rejected));
  w.set(s_.stepSize, st.lastStep);
  w.set(s_.evaluations, static_cast<double>(st.evaluations));
  w.set(s_.wall, wall);
  if (s_.drive >= 0) w.set(s_.drive, x_.drive.data());
  if (s_.poses) s_.poses->set(w, kin);
  w.endRow();
}

}  // namespace catena::component
