#pragma once
/// \file Dynamics_HybridReference.hpp
/// The hybrid method of the paper's section II.C as one serial function,
/// built from the same per-subchain steps as HybridDynamics and nothing
/// else: the reference that its fast, base-frame and distributed paths are
/// tested against. It forms every subchain in world on this process, with
/// no plan, no messages, no warm start and no timing.
#include <vector>

#include "Dynamics_CutSystem.hpp"
#include "Dynamics_LoopJoint.hpp"
#include "Model_CutSet.hpp"

namespace catena::dynamics {

/// qdd (m.nv() entries) at (t, q, v) of the system cut by `cuts`, with the
/// loop joints' rows stabilized by `gains`; the cut loads F_c (rowCount()
/// entries) in `cutLoads` where given.
void hybridAccelerations(const Model& m, const model::CutSet& cuts, CutSystemSolver& solver, double t,
                         const double* q, const double* v, double* qdd, std::vector<double>* cutLoads = nullptr,
                         const BaumgarteGains& gains = {});

}  // namespace catena::dynamics
