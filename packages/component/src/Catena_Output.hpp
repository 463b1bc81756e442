#pragma once
/// \file Catena_Output.hpp
/// The rows of a results file: the standard series of a run (time, q, v,
/// qdd, energies, momenta, integrator and solver statistics, F_c, loop
/// violations) defined once, and one row written at a time from every
/// rank's share of the state (gathered on rank 0, which writes).
#include <memory>
#include <vector>

#include "Catena_Evaluator.hpp"
#include "Catena_Poses.hpp"
#include "CutJoint_Gather.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_Recursive.hpp"
#include "Results_Writer.hpp"

namespace catena::component {

using cutjoint::ParallelSession;

/// ids of the standard series of a results file
struct Series {
  int time, q, v, qdd, kinetic, potential, total, linear, angular;
  int steps, rejected, stepSize, evaluations, wall, drive = -1;
  int loads = -1, iterations = -1, residual = -1, condition = -1, solves = -1, singular = -1;
  int positionViolation = -1, velocityViolation = -1;
  std::shared_ptr<PoseOutput> poses;  ///< body poses, joint frames, geometry (null: none)
};

/// Defines the standard series of a run of `m` with `e` in `w`, and the
/// poses with the geometry's box sizes `visualSize` (Catena_Poses.hpp;
/// null: no poses).
Series defineSeries(results::ResultsWriter& w, const model::Model& m, const Evaluator& e,
                    const std::vector<model::Vec3>* visualSize = nullptr);

/// solver statistics between two rows
struct SolverWindow {
  long long solves = 0, iterations = 0;
};

/// The largest loop violations over every rank's loop joints.
struct LoopViolations {
  double position = 0.0, velocity = 0.0;
};

/// One output row: qdd at the row's state (an evaluation on every rank),
/// gathered to rank 0 where each rank holds a share, energies and momenta
/// from every body's kinematics, and the series. Returns whether the
/// energy is finite (the same answer on every rank).
class RowWriter {
public:
  RowWriter(results::ResultsWriter* w, const Series& s, const model::Model& m, Evaluator& ev,
            const dynamics::StatePartition& share, const ParallelSession& session);
  /// Evaluates and writes the row at (t, x), x the share of the state.
  bool write(double t, const std::vector<double>& x, const dynamics::IntegratorStats& st, double wall,
             double& totalEnergy);
  /// The writer rows go to (rank 0's; null elsewhere or before one is set).
  void setWriter(results::ResultsWriter* w, const Series& s)
  {
    w_ = w;
    s_ = s;
  }

private:
  void writeSeries(double t, const dynamics::Energy& e, const dynamics::Momentum& p, const dynamics::BodyKinematics& kin,
                   const dynamics::IntegratorStats& st, double wall);

  results::ResultsWriter* w_;  ///< rank 0's; null elsewhere
  Series s_;
  const model::Model& m_;
  Evaluator& ev_;
  const dynamics::StatePartition& share_;
  const ParallelSession& session_;
  cutjoint::SharedInstant x_;
  std::unique_ptr<dynamics::RecursiveDynamics> whole_;  ///< rank 0's kinematics of every body (distributed)
  LoopViolations violations_;
  SolverWindow window_;
};

}  // namespace catena::component
