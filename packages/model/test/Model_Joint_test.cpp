#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "Model_Joint.hpp"

using namespace catena::model;

namespace {

const JointType kAllTypes[] = {JointType::Revolute,  JointType::Prismatic, JointType::Cylindrical,
                               JointType::Universal, JointType::Spherical, JointType::Planar,
                               JointType::Free,      JointType::Weld};

struct Sample {
  std::vector<double> q, v;
};

Sample randomSample(JointType t, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sample s;
  s.q.resize(coordinateCount(t));
  s.v.resize(speedCount(t));
  for (double& x : s.q) x = u(rng);
  for (double& x : s.v) x = u(rng);
  normalizeCoordinates(t, s.q.data());
  return s;
}

// q moved by h along qdot(q, v), then renormalized
std::vector<double> advanced(JointType t, const Sample& s, double h)
{
  std::vector<double> qdot(s.q.size()), q = s.q;
  coordinateRates(t, s.q.data(), s.v.data(), qdot.data());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] += h * qdot[i];
  normalizeCoordinates(t, q.data());
  return q;
}

Vec3 unskew(const Mat3& W) { return Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) * 0.5; }

class EveryJoint : public ::testing::TestWithParam<JointType> {};

}  // namespace

TEST_P(EveryJoint, ComplementAnnihilatesPartialVelocities)
{
  const JointType t = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Sample s = randomSample(t, seed);
    const auto P = partialVelocities(t, s.q.data());
    const auto chi = orthogonalComplement(t, s.q.data());
    ASSERT_EQ(P.cols(), speedCount(t));
    ASSERT_EQ(chi.rows(), 6 - speedCount(t));
    // chi P = 0 (eq. 32)
    EXPECT_LT((chi * P).norm(), 1e-14) << jointTypeName(t);  // norm: empty for Free
    // orthonormal rows
    const Eigen::MatrixXd gram = chi * chi.transpose();
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(chi.rows(), chi.rows())).norm(), 1e-14);
    // chi and P^T together span the whole space
    Eigen::Matrix<double, 6, 6> full;
    full << P.transpose(), chi;
    EXPECT_GT(std::abs(full.determinant()), 1e-8);
  }
}

TEST_P(EveryJoint, VelocityMatchesFiniteDifferenceOfPose)
{
  const JointType t = GetParam();
  const double h = 1e-6;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Sample s = randomSample(t, seed);
    JointKinematics k0, kp, km;
    evaluateJoint(t, s.q.data(), s.v.data(), k0);
    const std::vector<double> qp = advanced(t, s, h), qm = advanced(t, s, -h);
    evaluateJoint(t, qp.data(), s.v.data(), kp);
    evaluateJoint(t, qm.data(), s.v.data(), km);
    // relative angular velocity in Jp: Rdot R^T = skew(w)
    const Vec3 w_fd = unskew((kp.R - km.R) / (2 * h) * k0.R.transpose());
    const Vec3 pdot_fd = (kp.p - km.p) / (2 * h);
    Vec6 twist = Vec6::Zero();
    for (int i = 0; i < speedCount(t); ++i) twist += k0.G.col(i) * s.v[i];
    EXPECT_LT((twist.head<3>() - w_fd).norm(), 1e-8) << jointTypeName(t);
    EXPECT_LT((twist.tail<3>() - pdot_fd).norm(), 1e-8) << jointTypeName(t);
  }
}

TEST_P(EveryJoint, AccelerationTermMatchesFiniteDifferenceOfTwist)
{
  // with constant speeds (vdot = 0) the twist G(q) v changes at the rate c
  const JointType t = GetParam();
  const double h = 1e-6;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Sample s = randomSample(t, seed);
    JointKinematics k0, kp, km;
    evaluateJoint(t, s.q.data(), s.v.data(), k0);
    const std::vector<double> qp = advanced(t, s, h), qm = advanced(t, s, -h);
    evaluateJoint(t, qp.data(), s.v.data(), kp);
    evaluateJoint(t, qm.data(), s.v.data(), km);
    Vec6 dtwist = Vec6::Zero();
    for (int i = 0; i < speedCount(t); ++i) dtwist += (kp.G.col(i) - km.G.col(i)) / (2 * h) * s.v[i];
    EXPECT_LT((dtwist - k0.c).norm(), 1e-8) << jointTypeName(t);
  }
}

TEST_P(EveryJoint, CountsAndNames)
{
  const JointType t = GetParam();
  EXPECT_EQ(jointTypeFromName(jointTypeName(t)), t);
  EXPECT_LE(speedCount(t), 6);
  EXPECT_EQ(hasScalarCoordinates(t), coordinateCount(t) == speedCount(t));
  std::vector<double> q(coordinateCount(t));
  neutralCoordinates(t, q.data());
  double zero[6] = {0, 0, 0, 0, 0, 0};
  JointKinematics k;
  evaluateJoint(t, q.data(), zero, k);
  // at the neutral configuration the joint frames coincide
  EXPECT_LT((k.R - Mat3::Identity()).norm(), 1e-15);
  EXPECT_LT(k.p.norm(), 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Joints, EveryJoint, ::testing::ValuesIn(kAllTypes),
                         [](const auto& info) { return jointTypeName(info.param); });

TEST(JointType, UnknownNameIsRejectedWithTheChoices)
{
  try {
    jointTypeFromName("Hinge");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Hinge'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Revolute"), std::string::npos);
  }
}

// jointMisfit()'s rotation: the rotation vector of Jc against the joint's
// reach, against Eigen's AngleAxis of the same turn, for angles from 1e-12
// (the series on the skew part) through 3.1 rad (the quaternion), axes at
// random, both frames turned at random.
TEST(JointMisfit, RotationIsTheTurnsRotationVector)
{
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double angle : {1e-12, 1e-9, 3e-7, 1e-5, 9e-5, 1.1e-4, 1e-3, 0.1, 1.0, 2.5, 3.1}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
      const Mat3 Rp = Eigen::AngleAxisd(2.0 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
      JointKinematics jk;
      jk.R = Eigen::AngleAxisd(u(rng), Vec3::UnitZ()).toRotationMatrix();
      jk.p.setZero();
      const Mat3 reach = Rp * jk.R;
      const Mat3 Rc = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * reach;
      const Vec6 e = jointMisfit(Rp, Vec3::Zero(), Rc, Vec3::Zero(), jk, Vec3::Zero());
      const Eigen::AngleAxisd turn(Rc * reach.transpose());
      const Vec3 expected = turn.angle() * turn.axis();
      // (Rc formed from the turn rounds the angle by ~1e-16 absolute)
      EXPECT_LT((e.head<3>() - expected).norm(), 4e-16 + 1e-14 * angle) << "angle " << angle;
      EXPECT_NEAR(e.head<3>().norm(), angle, 4e-16 + 1e-13 * angle) << "angle " << angle;
    }
  }
}
