#pragma once
/// \file Dynamics_RelativePoses.hpp
/// The poses of a floating-base subchain relative to its base, formed before
/// the base's own pose is known. What a process does for a subchain whose
/// proximal neighbour another process sweeps: the base's world pose and
/// twist come from there (HybridDynamics' BaseLink), so meanwhile it forms
/// its bodies' poses in the base's frame (axes of the base's computational
/// frame, origin at its mass center) with the base held still: the sines,
/// cosines and rotation products, about half of the kinematics. Once the
/// base's state arrives, each body's world pose is one product away,
///     R = R_b R_rel,  x = c_b + R_b x_rel,
/// and its world twist (for a parent state sent on) one more: in a frame
/// turning with the base's angular velocity w_b,
///     w = w_b + w_rel,  v = v_b + w_b x r + v_rel,
/// r the mass center relative to the base's. The rest of the sweep then
/// runs in world from those poses (computeKinematicsGivenPoses()).
#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

/// \param[out] rel the subchain's bodies' poses in the base's frame and their
///   twists relative to the base (model-indexed); d's arrays are untouched.
void computeRelativePoses(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& rel);

/// World pose and twist of model body k from its relative ones, the base
/// being at world position comb with orientation Rb and twist (wb, vb) in
/// base-frame components.
void relativeToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, const Vec3& wb,
                     const Vec3& vb, BodyKinematics& world);

/// World poses alone (R, o, com) of the subchain's bodies from the second on.
void relativePosesToWorld(const SubchainData& d, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb,
                          BodyKinematics& world);

}  // namespace catena::dynamics
