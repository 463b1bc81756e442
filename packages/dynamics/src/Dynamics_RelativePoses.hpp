#pragma once
/// \file Dynamics_RelativePoses.hpp
/// A floating-base subchain swept in its base's frame, so that most of the
/// sweep runs before the base's own motion is known: what a process does for
/// a subchain whose proximal neighbour another process sweeps (the base's
/// world pose and twist come from there, by HybridExchange).
///
/// The base's frame at this instant is an inertial frame turned and moved by
/// a constant, so the recursion keeps its form in it: the poses, P, S, the
/// inertias and the inertia half of the triangularization are formed with
/// the base held still; once its state arrives, the twists, A_t and the force
/// half follow, and O(1) blocks turn into world. The relative twists give any
/// body's world pose and twist in O(1) (relativeToWorld()). The equations:
/// docs/hybrid.md, "The base frame".
#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

/// \param[out] rel the subchain's bodies' poses in the base's frame and their
///   twists relative to the base (model-indexed); d's arrays other than the
///   sines and cosines are untouched.
void computeRelativePoses(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& rel);

/// World pose and twist of model body k from its relative ones, the base
/// being at world position comb with orientation Rb and twist (wb, vb) in
/// base-frame components (zero: rel's twists are absolute ones in the base's
/// frame).
void relativeToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, const Vec3& wb,
                     const Vec3& vb, BodyKinematics& world);

/// World poses and twists of the subchain's bodies from the second on, from
/// their poses and absolute twists in the base's frame (rel), the base being
/// at comb with orientation Rb.
void baseFrameToWorld(const SubchainData& d, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb,
                      BodyKinematics& world);

}  // namespace catena::dynamics
