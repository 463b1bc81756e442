#include "Dynamics_PathState.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "Spatial_SinCos.hpp"

namespace catena::dynamics {

namespace {

using Lane = Eigen::Array<double, BodyPathState::kLanes, 1>;
constexpr int kL = BodyPathState::kLanes;
/// fields of a joint's relative motion in local_: R by rows, p, w, v
constexpr int kLocalFields = 18;

Lane load(const double* x) { return Eigen::Map<const Lane>(x); }

}  // namespace

BodyPathState::BodyPathState(const Model& m, int body, int from) : model_(m), body_(body), from_(from)
{
  for (int k = body; k != from; k = m.parent(k)) {
    if (k < 0) throw std::invalid_argument("BodyPathState: body " + std::to_string(from) + " is not an ancestor of body " + std::to_string(body));
    path_.push_back(k);
  }
  std::reverse(path_.begin(), path_.end());
  const int n = static_cast<int>(path_.size());
  steps_ = (n + kL - 1) / kL;
  for (int k : path_) allRevolute_ = allRevolute_ && m.joint(k).type == model::JointType::Revolute;
  // a padded slot is a revolute joint at rest with no offset: the identity
  treeR_.assign(steps_ * 9 * kL, 0.0);
  treeP_.assign(steps_ * 3 * kL, 0.0);
  c_.assign(steps_ * kL, 1.0);
  s_.assign(steps_ * kL, 0.0);
  rate_.assign(steps_ * kL, 0.0);
  local_.assign(allRevolute_ ? 0 : steps_ * kLocalFields * kL, 0.0);
  for (int i = 0; i < steps_; ++i)
    for (int l = 0; l < kL; ++l)
      for (int e : {0, 4, 8}) {
        treeR_[(i * 9 + e) * kL + l] = 1.0;
        if (!allRevolute_) local_[(i * kLocalFields + e) * kL + l] = 1.0;
      }
  for (int p = 0; p < n; ++p) {
    const int i = p % steps_, l = p / steps_;
    const model::Pose& tree = m.treePose(path_[p]);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) treeR_[(i * 9 + r * 3 + c) * kL + l] = tree.R(r, c);
      treeP_[(i * 3 + r) * kL + l] = tree.p[r];
    }
  }
  angle_.resize(n);
  sin_.resize(n);
  cos_.resize(n);
}

void BodyPathState::fillRevoluteLanes(const double* v)
{
  const int n = static_cast<int>(path_.size());
  for (int p = 0; p < n; ++p) {
    const int slot = (p % steps_) * kL + p / steps_;
    c_[slot] = cos_[p];
    s_[slot] = sin_[p];
    rate_[slot] = v[model_.vAdr(path_[p])];
  }
}

void BodyPathState::compute(const double* q, const double* v, BodyKinematics& kin, const SubchainData& formed)
{
  if (!allRevolute_ || !formed.sinesFormed) return compute(q, v, kin);
  if (placesOf_ != &formed) {
    placesOf_ = &formed;
    placeIn_.assign(path_.size(), -1);
    for (std::size_t p = 0; p < path_.size(); ++p) {
      const auto it = std::find(formed.body.begin(), formed.body.end(), path_[p]);
      if (it == formed.body.end()) {
        placeIn_.clear();
        break;
      }
      placeIn_[p] = static_cast<int>(it - formed.body.begin());
    }
  }
  if (placeIn_.empty()) return compute(q, v, kin);
  for (std::size_t p = 0; p < path_.size(); ++p) {
    sin_[p] = formed.sinq[placeIn_[p]];
    cos_[p] = formed.cosq[placeIn_[p]];
  }
  fillRevoluteLanes(v);
  scan<true>(kin);
}

void BodyPathState::compute(const double* q, const double* v, BodyKinematics& kin)
{
  const int n = static_cast<int>(path_.size());
  if (allRevolute_) {
    for (int p = 0; p < n; ++p) angle_[p] = q[model_.qAdr(path_[p])];
    spatial::sinCos(angle_.data(), n, sin_.data(), cos_.data());
    fillRevoluteLanes(v);
    scan<true>(kin);
    return;
  }
  // each joint's pose and twist relative to its parent's frame:
  // R = T_R J_R, p = T_p + T_R J_p, w = T_R G_ang v, v = T_R G_lin v
  model::JointKinematics jk;
  for (int p = 0; p < n; ++p) {
    const int k = path_[p];
    model::evaluateJoint(model_.joint(k).type, q + model_.qAdr(k), v + model_.vAdr(k), jk);
    const model::Pose& tree = model_.treePose(k);
    Vec3 ang = Vec3::Zero(), lin = Vec3::Zero();
    for (int i = 0; i < model_.vNum(k); ++i) {
      ang += jk.G.block<3, 1>(0, i) * v[model_.vAdr(k) + i];
      lin += jk.G.block<3, 1>(3, i) * v[model_.vAdr(k) + i];
    }
    const Mat3 R = tree.R * jk.R;
    const Vec3 x = tree.p + tree.R * jk.p, w = tree.R * ang, u = tree.R * lin;
    double* out = local_.data() + (p % steps_) * kLocalFields * kL + p / steps_;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out[(r * 3 + c) * kL] = R(r, c);
      out[(9 + r) * kL] = x[r];
      out[(12 + r) * kL] = w[r];
      out[(15 + r) * kL] = u[r];
    }
  }
  scan<false>(kin);
}

template <bool kAllRevolute>
void BodyPathState::scan(BodyKinematics& kin)
{
  // per lane: the current body's frame (R, o) in the run's start frame, and
  // the sums w = sum a_k, B = sum b_k, M = sum a_k x o_k
  Lane R[9], o[3], w[3], B[3], M[3];
  for (int e = 0; e < 9; ++e) R[e] = Lane::Constant(e % 4 == 0 ? 1.0 : 0.0);
  for (int r = 0; r < 3; ++r) o[r] = w[r] = B[r] = M[r] = Lane::Zero();
  for (int i = 0; i < steps_; ++i) {
    Lane Rl[9], pl[3], wl[3], vl[3];
    if constexpr (kAllRevolute) {
      // about the z axis of the tree frame: its columns 0 and 1 turn, 2 stays
      const double* T = treeR_.data() + i * 9 * kL;
      const Lane c = load(c_.data() + i * kL), s = load(s_.data() + i * kL), rate = load(rate_.data() + i * kL);
      for (int r = 0; r < 3; ++r) {
        const Lane t0 = load(T + (r * 3) * kL), t1 = load(T + (r * 3 + 1) * kL), t2 = load(T + (r * 3 + 2) * kL);
        Rl[r * 3] = c * t0 + s * t1;
        Rl[r * 3 + 1] = c * t1 - s * t0;
        Rl[r * 3 + 2] = t2;
        pl[r] = load(treeP_.data() + (i * 3 + r) * kL);
        wl[r] = t2 * rate;
      }
    } else {
      const double* L = local_.data() + i * kLocalFields * kL;
      for (int e = 0; e < 9; ++e) Rl[e] = load(L + e * kL);
      for (int r = 0; r < 3; ++r) {
        pl[r] = load(L + (9 + r) * kL);
        wl[r] = load(L + (12 + r) * kL);
        vl[r] = load(L + (15 + r) * kL);
      }
    }
    Lane on[3], a[3], Rn[9];
    for (int r = 0; r < 3; ++r) {
      on[r] = o[r] + R[r * 3] * pl[0] + R[r * 3 + 1] * pl[1] + R[r * 3 + 2] * pl[2];
      a[r] = R[r * 3] * wl[0] + R[r * 3 + 1] * wl[1] + R[r * 3 + 2] * wl[2];
      if constexpr (!kAllRevolute) B[r] += R[r * 3] * vl[0] + R[r * 3 + 1] * vl[1] + R[r * 3 + 2] * vl[2];
      for (int c = 0; c < 3; ++c) Rn[r * 3 + c] = R[r * 3] * Rl[c] + R[r * 3 + 1] * Rl[3 + c] + R[r * 3 + 2] * Rl[6 + c];
    }
    M[0] += a[1] * on[2] - a[2] * on[1];
    M[1] += a[2] * on[0] - a[0] * on[2];
    M[2] += a[0] * on[1] - a[1] * on[0];
    for (int r = 0; r < 3; ++r) {
      w[r] += a[r];
      o[r] = on[r];
    }
    for (int e = 0; e < 9; ++e) R[e] = Rn[e];
  }
  // the runs chained from the ground or from_: F is the frame a run starts
  // from, with its world pose (RF, xF), angular velocity and origin velocity
  Mat3 RF = Mat3::Identity();
  Vec3 xF = Vec3::Zero(), wF = Vec3::Zero(), vF = Vec3::Zero();
  if (from_ >= 0) {
    RF = kin.R[from_];
    xF = kin.o[from_];
    wF = kin.V[from_].head<3>();
    vF = kin.V[from_].tail<3>() + wF.cross(xF - kin.com[from_]);
  }
  for (int l = 0; l < kL; ++l) {
    Mat3 Rr;
    Vec3 orr, wr, vr;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Rr(r, c) = R[r * 3 + c][l];
      orr[r] = o[r][l];
      wr[r] = w[r][l];
      vr[r] = B[r][l] - M[r][l];
    }
    vr += wr.cross(orr);  // the run's end origin relative to F, F's components
    const Vec3 xE = xF + RF * orr;
    vF += wF.cross(xE - xF) + RF * vr;
    wF += RF * wr;
    RF = RF * Rr;
    xF = xE;
  }
  const Vec3 com = xF + RF * model_.comInJointFrame(body_);
  kin.R[body_] = RF;
  kin.o[body_] = xF;
  kin.com[body_] = com;
  kin.V[body_].head<3>() = wF;
  kin.V[body_].tail<3>() = vF + wF.cross(com - xF);
}

void composeBodyStates(const double* outer, const double* inner, double* out)
{
  const Eigen::Map<const Mat3> RF(outer), Ri(inner);
  const Eigen::Map<const Vec3> oF(outer + 9), comF(outer + 12), wF(outer + 15), vF(outer + 18);
  const Eigen::Map<const Vec3> oi(inner + 9), comi(inner + 12), wi(inner + 15), vi(inner + 18);
  const Mat3 R = RF * Ri;
  const Vec3 o = oF + RF * oi, com = oF + RF * comi, w = wF + RF * wi;
  const Vec3 v = vF + wF.cross(com - comF) + RF * vi;
  std::copy(R.data(), R.data() + 9, out);
  std::copy(o.data(), o.data() + 3, out + 9);
  std::copy(com.data(), com.data() + 3, out + 12);
  std::copy(w.data(), w.data() + 3, out + 15);
  std::copy(v.data(), v.data() + 3, out + 18);
}

}  // namespace catena::dynamics
