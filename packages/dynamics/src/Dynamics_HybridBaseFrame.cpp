/// \file Dynamics_HybridBaseFrame.cpp
/// HybridDynamics for a subchain whose base's parent another process
/// sweeps: the parent states that travel between processes (HybridExchange), and
/// the sweep in the base's frame (Dynamics_RelativePoses.hpp).
#include "Dynamics_Hybrid.hpp"
#include "Dynamics_HybridHandles.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_RelativePoses.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::dynamics {

CATENA_FLATTEN void HybridDynamics::startInBaseFrame(int s, const double* q, const double* v)
{
  // the poses relative to the base, then everything of the sweep that needs
  // no velocities: P, S, each body's inertia, and the inertia half of the
  // triangularization with the handles' V and Lambda, all in the base's
  // frame at this instant (an inertial frame turned and moved by a
  // constant: the equations keep their form in it)
  SubchainData& d = data_[s];
  computeRelativePoses(model_, q, v, d, rel_);
  const int base = d.body[0];
  for (int i = 0; i < 6; ++i) d.P[d.vAdr[0] + i] = Vec6::Unit(i);
  Mat6& I = d.Ihat[0];
  I.setZero();
  I.topLeftCorner<3, 3>() = model_.inertiaInJointFrame(base);
  I.bottomRightCorner<3, 3>() = model_.body(base).mass * Mat3::Identity();
  computeKinematics(model_, q, v, d, rel_, kGeometry, -1, 1);
  Handles& h = handles_[s];
  if (h.nh() == 1 && h.body[0] == 0) {
    triangularizeTipToBase<kInertiaHalf>(model_, 0.0, nullptr, loads_.tau.data(), d, [](int) {});
    handleStep<kInertiaHalf>(model_, 0.0, d, h, 0);
  } else {
    triangularizeTipToBase<kInertiaHalf>(model_, 0.0, nullptr, loads_.tau.data(), d,
                                         [&](int j) CATENA_LAMBDA_ALWAYS_INLINE { handleStep<kInertiaHalf>(model_, 0.0, d, h, j); });
  }
}

void HybridDynamics::motionInBaseFrame(int s, const double* q, const double* v)
{
  // the base's world motion (kin_) in its own frame, then the others' twists
  // and A_t from it, and the inertia forces that start F-hat
  SubchainData& d = data_[s];
  const int base = d.body[0];
  rel_.V[base] = spatial::turnHalves(kin_.R[base].transpose(), kin_.V[base]);
  const Vec3 wb = rel_.V[base].head<3>();
  d.At[0].setZero();  // a floating base's accelerations are its own speeds' (eq. 31)
  d.Fhat[0].head<3>() = -wb.cross(model_.inertiaInJointFrame(base) * wb);
  d.Fhat[0].tail<3>().setZero();
  computeKinematics(model_, q, v, d, rel_, kTwists | kMotion, -1, 1);
}

void HybridDynamics::rotateHandleBlocksToWorld(int s)
{
  // Lambda' and A0' in the base's frame: Lambda = Q Lambda' Q^T, A0 = Q A0',
  // Q = diag(R_b, R_b)
  Handles& h = handles_[s];
  const Mat3& Rb = kin_.R[data_[s].body[0]];
  Mat6 Q = Mat6::Zero();
  Q.topLeftCorner<3, 3>() = Rb;
  Q.bottomRightCorner<3, 3>() = Rb;
  for (Mat6& L : h.Lambda) L = Q * L * Q.transpose();
  for (Vec6& A0 : h.A0) A0 = spatial::turnHalves(Rb, A0);
}

Vec6 HybridDynamics::toWorld(int s, const Vec6& x) const
{
  return plan_.relativePoses[s] ? spatial::turnHalves(kin_.R[data_[s].body[0]], x) : x;
}

void HybridDynamics::sendBaseState(int to, int parentBody)
{
  double state[kBaseStateSize];
  kin_.getState(parentBody, state);
  exchange_->sendParentState(to, state);
}

void HybridDynamics::receiveBaseStates(const double* q, const double* v)
{
  // in subchain order, proximal first: a state received here goes on at
  // once to a subchain further out, with O(1) work
  for (int s : plan_.remoteProximal) {
    if (plan_.relativePoses[s]) {
      receiveBaseStateInBaseFrame(s, q, v);
      continue;
    }
    double state[kBaseStateSize];
    exchange_->receiveParentState(s, state);
    const int parentBody = cuts_.cuts()[cuts_.subchains()[s].baseCut].parentBody;
    kin_.setState(parentBody, state);
    // swept from the parent's path state, which rounds differently from the
    // proximal process's sweep: the base again from the state that process
    // formed, so that both form the cut's geometry from the same bits (a
    // complement chi of P is not continuous in P: eq. 32)
    computeKinematics(model_, q, v, data_[s], kin_, kAllKinematics, 1);
  }
}

void HybridDynamics::receiveBaseStateInBaseFrame(int s, const double* q, const double* v)
{
  double state[kBaseStateSize];
  exchange_->receiveParentState(s, state);
  SubchainData& d = data_[s];
  kin_.setState(cuts_.cuts()[cuts_.subchains()[s].baseCut].parentBody, state);
  // the base in world, with its cut joint's geometry
  computeKinematics(model_, q, v, d, kin_, kFormPoses | kTwists | kMotion, 1);
  const int base = d.body[0];
  const Mat3 Rb = kin_.R[base];
  const Vec3 comb = kin_.com[base];
  const Vec3 wb = Rb.transpose() * kin_.V[base].head<3>(), vb = Rb.transpose() * kin_.V[base].tail<3>();
  // the world state of the parents of its distal cuts, for their processes
  // and for the cut geometry here
  for (int c : cuts_.subchains()[s].distalCuts) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    relativeToWorld(cut.parentBody, rel_, Rb, comb, wb, vb, kin_);
    if (!plan_.isOwned[cut.distal]) sendBaseState(cut.distal, cut.parentBody);
  }
  motionInBaseFrame(s, q, v);
  for (int c : cuts_.subchains()[s].distalCuts)
    if (plan_.need[cuts_.cuts()[c].distal] & HybridPlan::kNeedBase) formDistalBase(c, q, v);
}

}  // namespace catena::dynamics
