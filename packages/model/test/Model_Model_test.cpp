#include <gtest/gtest.h>

#include "Model_Model.hpp"
#include "Spatial_Rotation.hpp"

using namespace catena::model;

namespace {

Body unitBody(const std::string& name)
{
  Body b;
  b.name = name;
  return b;
}

Joint joint(const std::string& name, int parent, int child, JointType t = JointType::Revolute)
{
  Joint j;
  j.name = name;
  j.parent = parent;
  j.child = child;
  j.type = t;
  return j;
}

std::string buildError(const ModelBuilder& b)
{
  try {
    b.build();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ModelBuilder, OrdersBodiesParentsFirstAndKeepsDeckOrder)
{
  ModelBuilder b;
  const int a = b.addBody(unitBody("a")), c = b.addBody(unitBody("c")), d = b.addBody(unitBody("d"));
  b.addJoint(joint("jd", c, d));                       // listed first, deepest
  b.addJoint(joint("jc", a, c, JointType::Spherical));
  b.addJoint(joint("ja", -1, a, JointType::Free));
  const Model m = b.build();
  ASSERT_EQ(m.nbody(), 3);
  for (int k = 0; k < m.nbody(); ++k) EXPECT_LT(m.parent(k), k);
  EXPECT_EQ(m.body(0).name, "a");
  EXPECT_EQ(m.joint(m.deckOrder()[0]).name, "jd");
  EXPECT_EQ(m.joint(m.deckOrder()[2]).name, "ja");
  EXPECT_EQ(m.nq(), 7 + 4 + 1);
  EXPECT_EQ(m.nv(), 6 + 3 + 1);
  EXPECT_EQ(m.depth(), 3);
}

TEST(ModelBuilder, DetectsCycles)
{
  ModelBuilder b;
  for (const char* n : {"a", "b", "c"}) b.addBody(unitBody(n));
  b.addJoint(joint("ab", 0, 1));
  b.addJoint(joint("bc", 1, 2));
  b.addJoint(joint("ca", 2, 0));
  const std::string e = buildError(b);
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("'ab'"), std::string::npos) << e;
}

TEST(ModelBuilder, NamesOnlyTheJointsOfTheCycle)
{
  // x hangs from a cycle a -> b -> a: the walk from x enters the cycle, and
  // the message names the cycle's joints, not x's
  ModelBuilder b;
  for (const char* n : {"x", "a", "b"}) b.addBody(unitBody(n));
  b.addJoint(joint("ax", 1, 0));
  b.addJoint(joint("ab", 1, 2));
  b.addJoint(joint("ba", 2, 1));
  const std::string e = buildError(b);
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("'ab'"), std::string::npos) << e;
  EXPECT_NE(e.find("'ba'"), std::string::npos) << e;
  EXPECT_EQ(e.find("'ax'"), std::string::npos) << e;
}

TEST(ModelBuilder, DetectsBodiesNotConnectedToGround)
{
  ModelBuilder b;
  b.addBody(unitBody("a"));
  b.addBody(unitBody("loose"));
  b.addJoint(joint("ja", -1, 0));
  const std::string e = buildError(b);
  EXPECT_NE(e.find("'loose' is not connected to ground"), std::string::npos) << e;
}

TEST(ModelBuilder, RejectsABodyWithTwoInboardJoints)
{
  ModelBuilder b;
  b.addBody(unitBody("a"));
  b.addBody(unitBody("b"));
  b.addJoint(joint("ja", -1, 0));
  b.addJoint(joint("jb", -1, 1));
  b.addJoint(joint("jab", 0, 1));
  const std::string e = buildError(b);
  EXPECT_NE(e.find("child of two joints"), std::string::npos) << e;
}

TEST(ModelBuilder, ChecksMassProperties)
{
  ModelBuilder b;
  Body bad = unitBody("bad");
  bad.mass = -1.0;
  EXPECT_THROW(b.addBody(bad), std::invalid_argument);
  bad.mass = 1.0;
  bad.inertia = Eigen::Vector3d(1.0, 1.0, 3.0).asDiagonal();  // 1 + 1 < 3
  try {
    b.addBody(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle inequality"), std::string::npos);
  }
  bad.inertia = Eigen::Vector3d(1.0, 1.0, -0.5).asDiagonal();
  EXPECT_THROW(b.addBody(bad), std::invalid_argument);
  bad.inertia = Mat3::Identity();
  bad.inertia(0, 1) = 0.1;  // not symmetric
  EXPECT_THROW(b.addBody(bad), std::invalid_argument);
}

TEST(ModelBuilder, AxialJointFramesTurnTheAxisOntoZ)
{
  ModelBuilder b;
  b.addBody(unitBody("a"));
  const Vec3 axis = Vec3(1.0, 2.0, -0.5).normalized();
  b.addJoint(joint("ja", -1, 0), axis);
  const Model m = b.build();
  // the joint's local z axis, seen from the parent (world), is the given axis
  EXPECT_LT((m.joint(0).inParent.R.col(2) - axis).norm(), 1e-15);
  EXPECT_LT((m.treePose(0).R.col(2) - axis).norm(), 1e-15);
}

TEST(ModelBuilder, SpecifiedMotionNeedsScalarCoordinates)
{
  ModelBuilder b;
  b.addBody(unitBody("a"));
  b.addJoint(joint("ja", -1, 0, JointType::Spherical));
  PrescribedMotion pm;
  pm.coordinate.resize(4);
  EXPECT_THROW(b.setPrescribedMotion(0, pm), std::invalid_argument);
}

TEST(TimeFunction, DerivativesMatchFiniteDifferences)
{
  TimeFunction f;
  f.polynomial = {0.5, -1.0, 0.25, 0.1};
  f.amplitude = 0.3;
  f.frequency = 1.7;
  f.phase = 0.4;
  const double t = 0.37, h = 1e-5;
  EXPECT_NEAR(f.rate(t), (f.value(t + h) - f.value(t - h)) / (2 * h), 1e-8);
  EXPECT_NEAR(f.acceleration(t), (f.rate(t + h) - f.rate(t - h)) / (2 * h), 1e-7);
}

TEST(TimeTable, InterpolatesAndHoldsEnds)
{
  TimeTable tab;
  tab.times = {0.0, 1.0, 3.0};
  tab.values = {{0.0}, {2.0}, {-2.0}};
  double x = 0.0;
  tab.addInterpolated(0.5, &x);
  EXPECT_DOUBLE_EQ(x, 1.0);
  x = 0.0;
  tab.addInterpolated(2.0, &x);
  EXPECT_DOUBLE_EQ(x, 0.0);
  x = 0.0;
  tab.addInterpolated(5.0, &x);
  EXPECT_DOUBLE_EQ(x, -2.0);
  EXPECT_TRUE(tab.crossesBreakpoint(0.9, 1.1));
  EXPECT_FALSE(tab.crossesBreakpoint(1.1, 2.9));
}
