#include "Model_PlanarLoops.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "Spatial_Rotation.hpp"

namespace catena::model {

namespace {

using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;

/// Axes closer than this to parallel (or perpendicular) are taken as such:
/// a few roundings of the frames' rotations, not a design tolerance.
constexpr double kAxisTolerance = 1e-11;
/// The plane's motions projected onto R: kept above kKeep, dropped below
/// kDrop (zero but for rounding); in between no decision is safe and the
/// loop keeps every row.
constexpr double kKeep = 1e-6, kDrop = 1e-10;
/// The largest violation along the dropped rows a loop joint may have at
/// build time (it cannot change): rad or m.
constexpr double kPlaneMisfit = 1e-10;

/// x minus its part in the span of P's first nu columns: its projection onto R.
inline Vec6 projectOntoComplement(const Mat6& P, int nu, const Vec6& x)
{
  if (nu == 0) return x;
  if (nu == 1) return x - P.col(0) * (P.col(0).dot(x) / P.col(0).squaredNorm());
  const Mat6x Pn = P.leftCols(nu);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> PtP = Pn.transpose() * Pn;
  return x - Pn * PtP.ldlt().solve(Pn.transpose() * x);
}

/// The plane's three motions in world: the turn about W.col(0) and the
/// slides along W.col(1) and W.col(2).
inline Vec6 planeMotion(const Mat3& W, int which)
{
  Vec6 a = Vec6::Zero();
  if (which == 0) a.head<3>() = W.col(0);
  else a.tail<3>() = W.col(which);
  return a;
}

/// How the tree moves a body relative to the ground: not at all (welds
/// only), by slides along one line (`v` its direction) or in one plane
/// (`v` its normal) only, in the plane of a normal (turns about `v`, slides
/// across it), or otherwise.
struct Motion {
  enum Kind : char { Fixed, Line, Slides, Planar, Other } kind = Other;
  Vec3 v = Vec3::Zero();
};

bool parallel(const Vec3& a, const Vec3& b) { return a.cross(b).norm() <= kAxisTolerance; }
bool perpendicular(const Vec3& a, const Vec3& b) { return std::abs(a.dot(b)) <= kAxisTolerance; }

/// The motion of a body whose inboard joint, of `type` with its axis (or
/// its plane's normal) `axis` in world, moves it relative to a parent that
/// moves as `from`.
Motion through(const Motion& from, JointType type, const Vec3& axis)
{
  using K = Motion::Kind;
  const Motion other;
  switch (type) {
    case JointType::Weld: return from;
    case JointType::Revolute:
    case JointType::Planar:  // a planar joint turns about its normal and slides across it
      if (from.kind == K::Fixed) return {K::Planar, axis};
      if ((from.kind == K::Planar || from.kind == K::Slides) && parallel(from.v, axis)) return {K::Planar, from.v};
      if (from.kind == K::Line && perpendicular(from.v, axis)) return {K::Planar, axis};
      return other;
    case JointType::Prismatic:
      if (from.kind == K::Fixed) return {K::Line, axis};
      if (from.kind == K::Line) return parallel(from.v, axis) ? from : Motion{K::Slides, from.v.cross(axis).normalized()};
      if ((from.kind == K::Slides || from.kind == K::Planar) && perpendicular(from.v, axis)) return from;
      return other;
    default: return other;
  }
}

/// The normal of a plane in which both bodies of a loop joint move (zero: none known).
Vec3 commonPlane(const Motion& a, const Motion& b)
{
  using K = Motion::Kind;
  if (a.kind == K::Other || b.kind == K::Other) return Vec3::Zero();
  if (a.kind == K::Fixed && b.kind == K::Fixed) return Vec3::Zero();
  if (b.kind == K::Fixed || (b.kind == K::Line && a.kind != K::Fixed && a.kind != K::Line)) return commonPlane(b, a);
  // a is the freer one or fixed: b is a plane or a line
  if (a.kind == K::Fixed) return b.kind == K::Line ? Vec3::Zero() : b.v;
  if (a.kind == K::Line && b.kind == K::Line)
    return parallel(a.v, b.v) ? Vec3::Zero() : Vec3(a.v.cross(b.v).normalized());
  if (a.kind == K::Line) return perpendicular(a.v, b.v) ? b.v : Vec3::Zero();
  return parallel(a.v, b.v) ? a.v : Vec3::Zero();
}

}  // namespace

void planarLoopRows(const LoopJoint& l, const Mat3& Rb, const Mat6& P, int nu, Mat6& chi)
{
  // the plane's motion of each kept row in world (its one column of the
  // plane turned by Rb), projected off P, orthonormalized in order
  Vec6 motion[3], rows[3];
  double along[3] = {0.0, 0.0, 0.0};  // P . motion (one free direction)
  for (int j = 0; j < l.rows; ++j) {
    const int which = l.planeMotions[j];
    const Vec3 axis = Rb * l.plane.col(which);
    motion[j].setZero();
    if (which == 0) motion[j].head<3>() = axis;
    else motion[j].tail<3>() = axis;
    if (nu == 1) along[j] = which == 0 ? P.col(0).head<3>().dot(axis) : P.col(0).tail<3>().dot(axis);
  }
  if (nu == 1 && l.rows == 2) {
    // one free direction p, two rows (a revolute loop joint): the motions
    // are orthonormal, so the projections k_i = m_i - (a_i / p.p) p have
    // the Gram matrix g_ij = delta_ij - a_i a_j / p.p, and Gram-Schmidt is
    // r_1 = k_1 / sqrt(g_11), r_2 = (k_2 - (g_21 / g_11) k_1) / sqrt(g_22 -
    // g_21^2 / g_11): its square roots side by side, not one after the other
    // (this function's time was their chain)
    const Vec6& p = P.col(0);
    const double sp = 1.0 / p.squaredNorm();
    const double g11 = 1.0 - along[0] * along[0] * sp, g21 = -along[0] * along[1] * sp,
                 g22 = 1.0 - along[1] * along[1] * sp;
    const double ratio = g21 / g11;
    const Vec6 k1 = motion[0] - (along[0] * sp) * p, k2 = motion[1] - (along[1] * sp) * p;
    rows[0] = k1 * (1.0 / std::sqrt(g11));
    rows[1] = (k2 - ratio * k1) * (1.0 / std::sqrt(g22 - g21 * ratio));
  } else {
    for (int j = 0; j < l.rows; ++j) {
      Vec6 k = nu == 1 ? Vec6(motion[j] - (along[j] / P.col(0).squaredNorm()) * P.col(0))
                       : projectOntoComplement(P, nu, motion[j]);
      for (int i = 0; i < j; ++i) k -= rows[i].dot(k) * rows[i];
      rows[j] = k * (1.0 / std::sqrt(k.squaredNorm()));
    }
  }
  // chi column by column, zero past the rows (a setZero() of the whole
  // compiles to a string store, whose start-up was a sixth of this function)
  for (int c = 0; c < 6; ++c)
    chi.col(c) << rows[0][c], l.rows > 1 ? rows[1][c] : 0.0, l.rows > 2 ? rows[2][c] : 0.0, 0.0, 0.0, 0.0;
}

void ModelBuilder::formPlanarLoops(Model& m)
{
  if (m.loop_joints_.empty()) return;
  const int nb = m.nbody();
  // every body's pose at the neutral configuration (Jc = Jp there) and how
  // the tree moves it; parents come first
  std::vector<Pose> pose(nb);
  std::vector<Motion> motion(nb);
  for (int k = 0; k < nb; ++k) {
    const int p = m.parent(k);
    const Pose up = p >= 0 ? pose[p] : Pose{};
    pose[k].R = up.R * m.tree_pose_[k].R;
    pose[k].p = up.p + up.R * m.tree_pose_[k].p;
    // axial and planar joints act along Jp's z
    motion[k] = through(p >= 0 ? motion[p] : Motion{Motion::Fixed, Vec3::Zero()}, m.joints_[k].type, pose[k].R.col(2));
  }

  for (LoopJoint& l : m.loop_joints_) {
    const JointType type = l.joint.type;
    const int nu = speedCount(type);
    if (type == JointType::Universal || type == JointType::Free) continue;
    const int a = l.joint.parent, b = l.joint.child;
    const Vec3 n = commonPlane(a >= 0 ? motion[a] : Motion{Motion::Fixed, Vec3::Zero()}, motion[b]);
    if (n.isZero()) continue;

    // the loop joint at the neutral configuration, as evaluateLoopJoint() forms it
    const Pose pa = a >= 0 ? pose[a] : Pose{}, pb = pose[b];
    const Pose Jp{pa.R * l.parentFrame.R, pa.p + pa.R * l.parentFrame.p};
    const Pose Jc{pb.R * l.childFrame.R, pb.p + pb.R * l.childFrame.p};
    double q[7];
    fitCoordinates(type, Jp.R.transpose() * Jc.R, Jp.R.transpose() * (Jc.p - Jp.p), q);
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    JointKinematics jk;
    evaluateJoint(type, q, zero, jk);
    const Vec3 dk = pb.p + pb.R * m.com_jc_[b] - Jc.p;
    Mat6 P = Mat6::Zero();
    for (int i = 0; i < nu; ++i) {
      const Vec3 ang = Jp.R * jk.G.block<3, 1>(0, i), lin = Jp.R * jk.G.block<3, 1>(3, i);
      P.col(i) << ang, lin + ang.cross(dk);
    }

    // the plane's motions projected onto R, pivoted Gram-Schmidt
    Mat3 W;
    W.col(0) = n.normalized();
    W.col(1) = W.col(0).unitOrthogonal();
    W.col(2) = W.col(0).cross(W.col(1));
    Vec6 cand[3];
    for (int i = 0; i < 3; ++i) cand[i] = projectOntoComplement(P, nu, planeMotion(W, i));
    bool used[3] = {false, false, false}, decided = true;
    int rows = 0;
    signed char order[3] = {0, 1, 2};
    Mat6 K = Mat6::Zero();
    for (int step = 0; step < 3; ++step) {
      int best = -1;
      double bestNorm = 0.0;
      for (int i = 0; i < 3; ++i) {
        if (used[i]) continue;
        Vec6 r = cand[i];
        for (int j = 0; j < rows; ++j) r -= K.row(j).dot(r) * K.row(j).transpose();
        if (r.norm() > bestNorm) {
          bestNorm = r.norm();
          best = i;
        }
      }
      if (best < 0 || bestNorm < kDrop) break;
      if (bestNorm < kKeep) {
        decided = false;
        break;
      }
      used[best] = true;
      order[rows] = static_cast<signed char>(best);
      Vec6 r = cand[best];
      for (int j = 0; j < rows; ++j) r -= K.row(j).dot(r) * K.row(j).transpose();
      K.row(rows++) = r.transpose() / r.norm();
    }
    if (!decided || rows == 0 || rows >= 6 - nu) continue;

    // the violation along the dropped rows: chi e's part outside K
    const Vec6 e = jointMisfit(Jp.R, Jp.p, Jc.R, Jc.p, jk, dk);
    const auto chi = spatial::orthogonalComplement(Mat6x(P.leftCols(nu)));
    const Vec6 inR = chi.transpose() * (chi * e);
    const Vec6 inK = K.topRows(rows).transpose() * (K.topRows(rows) * e);
    if ((inR - inK).norm() > kPlaneMisfit + 1e-12 * e.norm()) continue;

    l.rows = rows;
    l.plane = pb.R.transpose() * W;
    for (int i = 0; i < 3; ++i) l.planeMotions[i] = order[i];
  }
}

}  // namespace catena::model
