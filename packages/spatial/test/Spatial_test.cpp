#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "Spatial_Rotation.hpp"
#include "Spatial_SmallInverse.hpp"
#include "Spatial_Shift.hpp"
#include "Spatial_SinCos.hpp"

using namespace catena::spatial;

namespace {
Vec6 randomVec6(unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec6 x;
  for (int i = 0; i < 6; ++i) x[i] = u(rng);
  return x;
}
}  // namespace

TEST(Shift, MatchesEquationSix)
{
  const Vec3 r(0.3, -0.7, 0.2);
  const Shift S(r);
  const Vec6 f = randomVec6(1), v = randomVec6(2);
  // the action helpers are the explicit matrix S and its transpose
  EXPECT_LT((S.shiftForce(f) - S.matrix() * f).norm(), 1e-15);
  EXPECT_LT((S.shiftMotion(v) - S.matrix().transpose() * v).norm(), 1e-15);
  Mat6 M = Mat6::Random();
  M = (M * M.transpose()).eval();
  EXPECT_LT((S.shiftInertia(M) - S.matrix() * M * S.matrix().transpose()).norm(), 1e-13);
  // the in-place form adds the same congruence and keeps the sum symmetric
  const Mat6 R0 = Mat6::Random();
  const Mat6 N0 = R0 + R0.transpose();
  Mat6 N = N0;
  S.addShiftedInertia(M, N);
  EXPECT_LT((N - N0 - S.matrix() * M * S.matrix().transpose()).norm(), 1e-13);
  EXPECT_LT((N - N.transpose()).norm(), 1e-14);
  // with a rank-one downdate first: out += S (M - s u u^T) S^T
  const Vec6 u = randomVec6(5);
  N = N0;
  S.addShiftedInertia(M, N, u, 0.7);
  const Mat6 Mu = M - 0.7 * u * u.transpose();
  EXPECT_LT((N - N0 - S.matrix() * Mu * S.matrix().transpose()).norm(), 1e-13);
}

TEST(Shift, PreservesPowerAndComposes)
{
  const Shift Sij(Vec3(0.3, 0.0, 0.1)), Sjk(Vec3(0.0, -0.2, 0.5));
  const Vec6 v = randomVec6(3), f = randomVec6(4);
  // power is the same whichever point the pair refers to: f_i . v_i = f_k . v_k
  EXPECT_NEAR(f.dot(Sij.shiftMotion(v)), Sij.shiftForce(f).dot(v), 1e-15);
  // S^{ik} = S^{ij} S^{jk}
  EXPECT_LT((Sij.then(Sjk).matrix() - Sij.matrix() * Sjk.matrix()).norm(), 1e-15);
}

TEST(Shift, MovesRigidBodyVelocity)
{
  // v_B = v_A + w x r_AB for points A, B of one rigid body
  const Vec3 w(0.1, 0.4, -0.3), vA(1.0, 2.0, 3.0), r(0.5, -0.1, 0.25);
  const Vec6 at_B = Shift(r).shiftMotion(stack(w, vA));
  EXPECT_LT((linear(at_B) - (vA + w.cross(r))).norm(), 1e-15);
  // a force f at B has moment r x f about A
  const Vec3 f(0.2, -1.0, 0.6);
  const Vec6 at_A = Shift(r).shiftForce(stack(Vec3::Zero(), f));
  EXPECT_LT((angular(at_A) - r.cross(f)).norm(), 1e-15);
}

TEST(Rotation, ElementaryRotationsAndZAxisFrames)
{
  EXPECT_LT((rotZ(0.3) * Vec3::UnitX() - Vec3(std::cos(0.3), std::sin(0.3), 0)).norm(), 1e-15);
  EXPECT_LT((rotX(0.3) * Vec3::UnitY() - Vec3(0, std::cos(0.3), std::sin(0.3))).norm(), 1e-15);
  EXPECT_LT((rotY(0.3) * Vec3::UnitZ() - Vec3(std::sin(0.3), 0, std::cos(0.3))).norm(), 1e-15);
  for (const Vec3& a : {Vec3(1, 2, 3), Vec3(1, 0, 0), Vec3(0, 0, -1), Vec3(0.01, 1, 0)}) {
    const Mat3 F = frameWithZAxis(a);
    EXPECT_LT((F * Vec3::UnitZ() - a.normalized()).norm(), 1e-15);
    EXPECT_LT((F.transpose() * F - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(F.determinant(), 1.0, 1e-14);
  }
}

TEST(Rotation, QuaternionRateMatchesBodyAngularVelocity)
{
  // q(t + h) ~ q(t) (x) exp(w h / 2) for constant body-frame w
  const Eigen::Vector4d q = Eigen::Vector4d(0.9, 0.1, -0.3, 0.2).normalized();
  const Vec3 w(0.4, -1.1, 0.7);
  const double h = 1e-6;
  const Quat q0(q[0], q[1], q[2], q[3]);
  const Quat dq(Eigen::AngleAxisd(w.norm() * h, w.normalized()));
  const Quat q1 = q0 * dq;
  const Eigen::Vector4d fd = (Eigen::Vector4d(q1.w(), q1.x(), q1.y(), q1.z()) - q) / h;
  EXPECT_LT((quaternionRate(q, w) - fd).norm(), 1e-6);
}

TEST(Rotation, OrthogonalComplement)
{
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> A(6, 2);
  A.col(0) = randomVec6(5);
  A.col(1) = randomVec6(6);
  const auto chi = orthogonalComplement(A);
  ASSERT_EQ(chi.rows(), 4);
  EXPECT_LT((chi * A).norm(), 1e-14);
  EXPECT_LT((chi * chi.transpose() - Eigen::Matrix4d::Identity()).norm(), 1e-14);
}

// One column (a revolute or prismatic joint's P) takes the closed form of
// QR's one reflector: it must be the QR's complement, here formed by Eigen's
// HouseholderQR itself, for general columns and for those whose reflector
// degenerates (tail zero: tau = 0; first entry zero or negative).
TEST(Rotation, OrthogonalComplementOfOneColumnIsTheQrOne)
{
  std::vector<Vec6> columns = {randomVec6(7), randomVec6(8), -randomVec6(9)};
  Vec6 e;
  for (int i : {0, 3, 5}) {
    e.setZero();
    e[i] = 1.0;
    columns.push_back(e);
    columns.push_back(-2.5 * e);
  }
  e << 0.0, 0.0, 1.0, 0.3, -0.2, 0.0;  // an axis along z with an offset, first entry zero
  columns.push_back(e);
  for (const Vec6& a : columns) {
    const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> A = a;
    const auto chi = orthogonalComplement(A);
    ASSERT_EQ(chi.rows(), 5);
    EXPECT_LT((chi * A).norm(), 1e-15 * (1.0 + a.norm()));
    EXPECT_LT((chi * chi.transpose() - Eigen::Matrix<double, 5, 5>::Identity()).norm(), 1e-15);
    Eigen::HouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>> qr(A);
    const Mat6 Q = qr.householderQ();
    EXPECT_LT((chi - Q.rightCols(5).transpose()).norm(), 1e-15) << a.transpose();
    // written in place (a tree cut's chi): the same rows, every entry of the sixth zeroed
    Mat6 into = Mat6::Constant(7.0);
    orthogonalComplementOfOne(a, into);
    EXPECT_TRUE(into.topRows<5>() == chi) << a.transpose();
    EXPECT_TRUE(into.row(5).isZero(0.0));
  }
}

// A joint's M_kk^-1 and CUT BLOCKS' inverses: by a small Cholesky (and in
// closed form for one and two rows), against Eigen's LU inverse on random
// symmetric positive definite matrices of every size 1-6, with condition
// numbers up to 1e6; refused where a pivot is not positive, or not above the
// floor asked for.
TEST(SmallInverse, SymmetricPositiveInversesMatchTheLuInverse)
{
  std::srand(11);
  for (int n = 1; n <= 6; ++n)
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
      const double scale = std::pow(10.0, trial % 7);  // spread the eigenvalues up to 1e6
      Eigen::MatrixXd D = B * B.transpose() + Eigen::MatrixXd::Identity(n, n) / scale;
      double lower[36], inv[36];
      for (int c = 0; c < n; ++c)
        for (int r = c; r < n; ++r) lower[r + 6 * c] = D(r, c);
      for (int closed = 0; closed < (n <= 2 ? 2 : 1); ++closed) {
        ASSERT_TRUE(closed ? catena::spatial::invertSymmetricPositiveUpTo2(lower, n, inv)
                           : catena::spatial::invertSymmetricPositive(lower, n, inv));
        const Eigen::MatrixXd ref = D.inverse();
        const Eigen::Map<const Eigen::MatrixXd> got(inv, n, n);
        // both inverses are within a few cond(D) eps of the exact one
        const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D).eigenvalues();
        const double cond = ev.maxCoeff() / ev.minCoeff(), eps = 2.2e-16;
        EXPECT_LT((got - ref).norm(), 20.0 * n * cond * eps * ref.norm())
            << n << " " << trial << " cond " << cond << " closed " << closed;
        EXPECT_TRUE(got == got.transpose());  // exactly symmetric
      }
    }
  // not positive definite: refused, the output untouched
  double lower[36] = {}, inv[36];
  lower[0] = 1.0;
  lower[1] = 2.0;  // [[1, 2], [2, 1]]: indefinite
  lower[7] = 1.0;
  inv[0] = 42.0;
  EXPECT_FALSE(catena::spatial::invertSymmetricPositive(lower, 2, inv));
  EXPECT_FALSE(catena::spatial::invertSymmetricPositiveUpTo2(lower, 2, inv));
  EXPECT_EQ(inv[0], 42.0);
  // positive definite, but a pivot under the floor: diag(1, 1e-15)
  lower[1] = 0.0;
  lower[7] = 1e-15;
  EXPECT_TRUE(catena::spatial::invertSymmetricPositive(lower, 2, inv));
  inv[0] = 42.0;
  EXPECT_FALSE(catena::spatial::invertSymmetricPositive(lower, 2, inv, 1e-14));
  EXPECT_FALSE(catena::spatial::invertSymmetricPositiveUpTo2(lower, 2, inv, 1e-14));
  EXPECT_EQ(inv[0], 42.0);
  // the second pivot at the floor, off the diagonal: [[1, 0.5], [0.5, 0.25 + 1e-15]]
  lower[1] = 0.5;
  lower[7] = 0.25 + 1e-15;
  EXPECT_TRUE(catena::spatial::invertSymmetricPositiveUpTo2(lower, 2, inv, 1e-16));
  EXPECT_FALSE(catena::spatial::invertSymmetricPositiveUpTo2(lower, 2, inv, 1e-14));
  EXPECT_FALSE(catena::spatial::invertSymmetricPositive(lower, 2, inv, 1e-14));
}

// Many sines at once: within 2 ulp of the scalar ones, and the same for an
// angle wherever it sits in the batch (so a joint's sine does not depend on
// how the system is cut).
TEST(SinCos, MatchesTheScalarFunctionsAndDoesNotDependOnTheBatch)
{
  std::vector<double> x(37), s(37), c(37), s2(37), c2(37);
  for (int i = 0; i < 37; ++i) x[i] = -7.0 + 0.39 * i + 1e-3 * i * i;
  catena::spatial::sinCos(x.data(), 37, s.data(), c.data());
  for (int i = 0; i < 37; ++i) {
    EXPECT_NEAR(s[i], std::sin(x[i]), 4.5e-16);
    EXPECT_NEAR(c[i], std::cos(x[i]), 4.5e-16);
  }
  for (int first = 1; first < 9; ++first) {
    catena::spatial::sinCos(x.data() + first, 37 - first, s2.data(), c2.data());
    for (int i = first; i < 37; ++i) {
      EXPECT_EQ(s2[i - first], s[i]);
      EXPECT_EQ(c2[i - first], c[i]);
    }
  }
}
