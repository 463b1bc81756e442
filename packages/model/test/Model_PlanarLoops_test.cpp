// Which loop joints keep only their in-plane rows (Model_PlanarLoops.hpp),
// and the rows planarLoopRows() forms, against the projections they stand for.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "Model_CutSet.hpp"
#include "Model_PlanarLoops.hpp"
#include "Spatial_Rotation.hpp"

using namespace catena;
using namespace catena::model;

namespace {

struct FourBar {
  Vec3 axis = Vec3::UnitY();       ///< every tree hinge's axis
  Vec3 rockerAxis = Vec3::UnitY();  ///< the rocker's ground hinge
  JointType close = JointType::Revolute;
  Vec3 closeAxis = Vec3::UnitY();
  Vec3 closeOffset = Vec3::Zero();  ///< added to the loop joint's frame on the rocker
  JointType crankJoint = JointType::Revolute;
  Vec3 crankAxis = Vec3::UnitY();  ///< the crank's ground joint's
  Mat3 crankFrames = Mat3::Identity();  ///< the crank's ground joint's frames (planar joints are not turned)
  Mat3 closeFrames = Mat3::Identity();  ///< the loop joint's
  bool planarRows = true;
};

// crank, coupler and rocker in the x-z plane (the dynamics tests' four-bar)
Model fourBar(const FourBar& o)
{
  ModelBuilder b;
  b.setPlanarLoopRows(o.planarRows);
  auto rod = [&](const std::string& name, double length) {
    Body body;
    body.name = name;
    body.com = Vec3(length / 2, 0.1, 0);  // off the plane of the hinges: no matter
    body.inertia = Vec3(1e-3, length * length / 12, length * length / 12).asDiagonal();
    return b.addBody(body);
  };
  const int crank = rod("crank", 1.0), coupler = rod("coupler", 3.0), rocker = rod("rocker", 2.5);
  auto joint = [&](const std::string& name, JointType type, int parent, int child, const Vec3& at, const Vec3& inChild,
                   const Vec3& axis, bool loop, const Mat3& frames = Mat3::Identity()) {
    Joint j;
    j.inParent.R = j.inChild.R = frames;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = child;
    j.inParent.p = at;
    j.inChild.p = inChild;
    if (loop) b.addLoopJoint(j, axis);
    else b.addJoint(j, axis);
  };
  joint("crank hinge", o.crankJoint, -1, crank, Vec3::Zero(), Vec3::Zero(), o.crankAxis, false, o.crankFrames);
  joint("crank-coupler", JointType::Revolute, crank, coupler, Vec3(1, 0, 0), Vec3::Zero(), o.axis, false);
  joint("rocker hinge", JointType::Revolute, -1, rocker, Vec3(3, 0, 0), Vec3::Zero(), o.rockerAxis, false);
  joint("close", o.close, coupler, rocker, Vec3(3, 0, 0), Vec3(2.5, 0, 0) + o.closeOffset, o.closeAxis, true, o.closeFrames);
  return b.build();
}

int loopRows(const FourBar& o) { return fourBar(o).loopJoints()[0].rows; }

}  // namespace

TEST(PlanarLoops, TheTreesPlaneDecidesWhichRowsAreKept)
{
  FourBar o;
  EXPECT_EQ(loopRows(o), 2);  // of 5: the turns about x and z and the slide along y repeat the hinges
  o.close = JointType::Spherical;
  EXPECT_EQ(loopRows(o), 2);  // of 3
  o.close = JointType::Weld;
  EXPECT_EQ(loopRows(o), 3);  // of 6
  o.close = JointType::Prismatic;
  o.closeAxis = Vec3::UnitX();
  EXPECT_EQ(loopRows(o), 2);  // of 5: sliding in the plane
  o.closeAxis = Vec3::UnitY();
  EXPECT_EQ(loopRows(o), 3);  // of 5: sliding along the normal, which the tree never does
  o.close = JointType::Revolute;
  o.closeAxis = Vec3::UnitX();
  EXPECT_EQ(loopRows(o), 3);  // of 5: a hinge across the plane locks the relative turn
  o.close = JointType::Universal;
  o.closeAxis = Vec3::UnitY();
  EXPECT_EQ(loopRows(o), 4);  // not decided for universal joints: every row
  o.close = JointType::Planar;  // in its frames' x-y plane, across the mechanism's x-z plane
  EXPECT_EQ(loopRows(o), 2);    // of 3: only the slide along x is free in both
  o.closeFrames = Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitX()).toRotationMatrix();  // z onto y
  EXPECT_EQ(loopRows(o), 3);  // in the mechanism's plane it constrains nothing there: every row (no empty cut)
}

TEST(PlanarLoops, EveryRowIsKeptOffThePlane)
{
  FourBar o;
  o.planarRows = false;
  EXPECT_EQ(loopRows(o), 5);
  o = FourBar{};
  o.rockerAxis = Vec3(1e-6, 1, 0).normalized();  // a hinge tilted out of the others' plane
  EXPECT_EQ(loopRows(o), 5);
  o.rockerAxis = Vec3(1e-14, 1, 0).normalized();  // rounding
  EXPECT_EQ(loopRows(o), 2);
  o = FourBar{};
  o.closeOffset = Vec3(0, 1e-6, 0);  // the loop's frames apart along the normal: a violation no planar motion mends
  EXPECT_EQ(loopRows(o), 5);
  o.closeOffset = Vec3(0, 1e-13, 0);
  EXPECT_EQ(loopRows(o), 2);
  o.closeOffset = Vec3(0.3, 0, -0.2);  // apart in the plane: the kept rows' business
  EXPECT_EQ(loopRows(o), 2);
  o = FourBar{};
  o.crankJoint = JointType::Spherical;
  EXPECT_EQ(loopRows(o), 5);
  o.crankJoint = JointType::Prismatic;  // a slide first (a slider-crank's slider)
  EXPECT_EQ(loopRows(o), 5);           // along the hinges' axis
  o.crankAxis = Vec3(1, 0, 2).normalized();
  EXPECT_EQ(loopRows(o), 2);  // across it
  o.crankAxis = Vec3::UnitY();
  o.crankJoint = JointType::Planar;  // a planar joint across the others' plane
  EXPECT_EQ(loopRows(o), 5);
  o.crankFrames = Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitX()).toRotationMatrix();  // in it
  EXPECT_EQ(loopRows(o), 2);
}

TEST(PlanarLoops, CutSetsCarryTheKeptRows)
{
  const Model m = fourBar(FourBar{});
  for (const CutSet& cuts : {CutSet::none(m), CutSet::all(m)}) {
    const CutJoint& loop = cuts.cuts()[cuts.loopCutAt(0)];
    EXPECT_EQ(loop.rows, 2);
    EXPECT_EQ(cuts.rowCount(), 2 + 5 * static_cast<int>(cuts.cuts().size() - 1));
  }
}

TEST(PlanarLoops, KeptRowsSpanThePlanesMotionsProjectedOffP)
{
  // for each reduced joint type, at turned child frames: the rows are
  // orthonormal, annihilate P, and span Pi_R A (A the plane's motions, Pi_R
  // the projector onto P's complement), built here by an SVD
  FourBar o;
  for (JointType type : {JointType::Revolute, JointType::Spherical, JointType::Weld, JointType::Cylindrical}) {
    o.close = type;
    const Model m = fourBar(o);
    const LoopJoint& l = m.loopJoints()[0];
    ASSERT_TRUE(l.planar()) << jointTypeName(type);
    const int nu = speedCount(type);
    for (double turn : {0.0, 0.7, -2.4}) {
      // the child turned about the plane's normal (world y), P as a joint about/along it at a mass center d away
      const Mat3 Rb = Eigen::AngleAxisd(turn, Vec3::UnitY()).toRotationMatrix() * m.treePose(l.joint.child).R;
      const Vec3 n = Rb * l.plane.col(0), d = Rb * Vec3(1.2, 0.1, -0.4);
      EXPECT_LT(n.cross(Vec3::UnitY()).norm(), 1e-14);
      Mat6 P = Mat6::Zero();
      if (type == JointType::Revolute || type == JointType::Cylindrical) P.col(0) << n, n.cross(d);
      if (type == JointType::Cylindrical) P.col(1) << Vec3::Zero(), n;
      if (type == JointType::Spherical)
        for (int i = 0; i < 3; ++i) P.col(i) << Vec3::Unit(i), Vec3::Unit(i).cross(d);
      Mat6 chi;
      planarLoopRows(l, Rb, P, nu, chi);
      const Eigen::MatrixXd K = chi.topRows(l.rows);
      EXPECT_LT((K * K.transpose() - Eigen::MatrixXd::Identity(l.rows, l.rows)).norm(), 1e-14);
      EXPECT_EQ(chi.bottomRows(6 - l.rows).norm(), 0.0);
      if (nu > 0) EXPECT_LT((K * P.leftCols(nu)).norm(), 1e-14);
      Eigen::Matrix<double, 6, 3> A = Eigen::Matrix<double, 6, 3>::Zero();
      A.block<3, 1>(0, 0) = Vec3::UnitY();
      A.block<3, 1>(3, 1) = Vec3::UnitX();
      A.block<3, 1>(3, 2) = Vec3::UnitZ();
      Eigen::MatrixXd proj = Eigen::MatrixXd::Identity(6, 6);
      if (nu > 0) {
        const Eigen::MatrixXd Pn = P.leftCols(nu);
        proj -= Pn * (Pn.transpose() * Pn).inverse() * Pn.transpose();
      }
      const Eigen::MatrixXd PiA = proj * A;
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(PiA, Eigen::ComputeThinU);
      const int rank = static_cast<int>((svd.singularValues().array() > 1e-10).count());
      EXPECT_EQ(rank, l.rows) << jointTypeName(type);
      const Eigen::MatrixXd U = svd.matrixU().leftCols(rank);
      EXPECT_LT((K.transpose() * K - U * U.transpose()).norm(), 1e-13) << jointTypeName(type) << " turn " << turn;
    }
  }
}
