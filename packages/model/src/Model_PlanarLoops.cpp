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
/// only), in the plane of a normal, or otherwise.
enum class Motion : char { Fixed, Planar, Other };

}  // namespace

void planarLoopRows(const LoopJoint& l, const Mat3& Rb, const Mat6& P, int nu, Mat6& chi)
{
  const Mat3 W = Rb * l.plane;
  chi.setZero();
  for (int j = 0; j < l.rows; ++j) {
    Vec6 k = projectOntoComplement(P, nu, planeMotion(W, l.planeMotions[j]));
    for (int i = 0; i < j; ++i) k -= chi.row(i).dot(k) * chi.row(i).transpose();
    chi.row(j) = k.transpose() / k.norm();
  }
}

void ModelBuilder::formPlanarLoops(Model& m)
{
  if (m.loop_joints_.empty()) return;
  const int nb = m.nbody();
  // every body's pose at the neutral configuration (Jc = Jp there) and how
  // the tree moves it; parents come first
  std::vector<Pose> pose(nb);
  std::vector<Motion> motion(nb, Motion::Other);
  std::vector<Vec3> normal(nb, Vec3::Zero());
  for (int k = 0; k < nb; ++k) {
    const int p = m.parent(k);
    const Pose up = p >= 0 ? pose[p] : Pose{};
    pose[k].R = up.R * m.tree_pose_[k].R;
    pose[k].p = up.p + up.R * m.tree_pose_[k].p;
    const Motion from = p >= 0 ? motion[p] : Motion::Fixed;
    const Vec3 n = p >= 0 ? normal[p] : Vec3::Zero();
    const Vec3 axis = pose[k].R.col(2);  // axial and planar joints act along Jp's z
    motion[k] = Motion::Other;
    normal[k] = n;
    switch (m.joints_[k].type) {
      case JointType::Weld: motion[k] = from; break;
      case JointType::Revolute:
      case JointType::Planar:
        if (from == Motion::Fixed) {
          motion[k] = Motion::Planar;
          normal[k] = axis;
        } else if (from == Motion::Planar && n.cross(axis).norm() <= kAxisTolerance) {
          motion[k] = Motion::Planar;
        }
        break;
      case JointType::Prismatic:
        // a slide before any turn leaves the plane undecided: not reduced
        if (from == Motion::Planar && std::abs(n.dot(axis)) <= kAxisTolerance) motion[k] = Motion::Planar;
        break;
      default: break;
    }
  }

  for (LoopJoint& l : m.loop_joints_) {
    const JointType type = l.joint.type;
    const int nu = speedCount(type);
    if (type == JointType::Universal || type == JointType::Free) continue;
    const int a = l.joint.parent, b = l.joint.child;
    const Motion ma = a >= 0 ? motion[a] : Motion::Fixed, mb = motion[b];
    if (ma == Motion::Other || mb == Motion::Other || (ma == Motion::Fixed && mb == Motion::Fixed)) continue;
    const Vec3 n = mb == Motion::Planar ? normal[b] : normal[a];
    if (ma == Motion::Planar && mb == Motion::Planar && normal[a].cross(normal[b]).norm() > kAxisTolerance) continue;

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
    const Mat3 reach = Jp.R * jk.R;
    const Eigen::AngleAxisd turn(Jc.R * reach.transpose());
    const Vec3 theta = turn.angle() * turn.axis();
    const Vec3 offset = Jc.p - (Jp.p + Jp.R * jk.p);
    Vec6 e;
    e << theta, offset + theta.cross(dk);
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
