// Simbody's four-bar (Peer_SimbodyFourBar.cpp) against a hand-written dense
// KKT solve of the same planar linkage,
//   [ M   -G^T ] [ qdd ]   [ Q - (Coriolis) ]
//   [ G    0   ] [ F   ] = [ -Gdot qdot     ],
// with G the Jacobian of the rocker tip's position and F the loop force on
// the rocker's tip: an independent check of the adapter before the main
// session compares Catena's closed loops with it.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "Peer_FourBar.hpp"

using namespace catena::bench::peers;

namespace {

struct Reference {
  Eigen::Vector3d qdd;
  Eigen::Vector2d force;
};

// planar dynamics in the absolute link angles phi = T q, T lower triangular ones
Reference kktReference(const FourBar& fb, const FourBarState& s)
{
  Eigen::Matrix3d T;
  T << 1, 0, 0, 1, 1, 0, 1, 1, 1;
  const Eigen::Vector3d phi = T * Eigen::Vector3d(s.q[0], s.q[1], s.q[2]);
  const Eigen::Vector3d w = T * Eigen::Vector3d(s.qdot[0], s.qdot[1], s.qdot[2]);
  auto e = [&](int i) { return Eigen::Vector2d(std::cos(phi[i]), std::sin(phi[i])); };
  auto n = [&](int i) { return Eigen::Vector2d(-std::sin(phi[i]), std::cos(phi[i])); };
  const Eigen::Vector2d g(fb.gravity[0], fb.gravity[1]);

  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();  // generalized forces in phi, minus the velocity terms
  for (int i = 0; i < 3; ++i) {
    // mass center of link i: sum_{j<i} L_j e_j + L_i/2 e_i
    Eigen::Matrix<double, 2, 3> Jc = Eigen::Matrix<double, 2, 3>::Zero();
    Eigen::Vector2d bias = Eigen::Vector2d::Zero();
    for (int j = 0; j <= i; ++j) {
      const double L = j < i ? fb.links[j].length : 0.5 * fb.links[i].length;
      Jc.col(j) = L * n(j);
      bias -= L * w[j] * w[j] * e(j);
    }
    const double m = fb.links[i].mass, Izz = fb.links[i].principalMoments[2];
    M += m * Jc.transpose() * Jc;
    M(i, i) += Izz;
    rhs += Jc.transpose() * (m * g - m * bias);
  }
  // rocker tip: sum_j L_j e_j, held at D
  Eigen::Matrix<double, 2, 3> G;
  Eigen::Vector2d tipBias = Eigen::Vector2d::Zero();
  for (int j = 0; j < 3; ++j) {
    G.col(j) = fb.links[j].length * n(j);
    tipBias -= fb.links[j].length * w[j] * w[j] * e(j);
  }
  // in q: M_q = T^T M T, G_q = G T; the loop force F enters as G_q^T F
  Eigen::Matrix<double, 5, 5> K = Eigen::Matrix<double, 5, 5>::Zero();
  K.topLeftCorner<3, 3>() = T.transpose() * M * T;
  K.topRightCorner<3, 2>() = -(G * T).transpose();
  K.bottomLeftCorner<2, 3>() = G * T;
  Eigen::Matrix<double, 5, 1> b;
  b << T.transpose() * rhs, -tipBias;
  const Eigen::Matrix<double, 5, 1> x = K.fullPivLu().solve(b);
  return {x.head<3>(), x.tail<2>()};
}

}  // namespace

TEST(SimbodyFourBar, AssembledStateClosesTheLoop)
{
  const FourBar fb = crankRockerExample();
  const FourBarState s = assembleFourBar(fb, 0.7, 2.0);
  const double p1 = s.q[0], p2 = p1 + s.q[1], p3 = p2 + s.q[2];
  const double L1 = fb.links[0].length, L2 = fb.links[1].length, L3 = fb.links[2].length;
  // the rocker's tip is at D
  EXPECT_NEAR(L1 * std::cos(p1) + L2 * std::cos(p2) + L3 * std::cos(p3), fb.groundLength, 1e-14);
  EXPECT_NEAR(L1 * std::sin(p1) + L2 * std::sin(p2) + L3 * std::sin(p3), 0.0, 1e-14);
  // and stays there
  const double w1 = s.qdot[0], w2 = w1 + s.qdot[1], w3 = w2 + s.qdot[2];
  EXPECT_NEAR(-L1 * w1 * std::sin(p1) - L2 * w2 * std::sin(p2) - L3 * w3 * std::sin(p3), 0.0, 1e-13);
  EXPECT_NEAR(L1 * w1 * std::cos(p1) + L2 * w2 * std::cos(p2) + L3 * w3 * std::cos(p3), 0.0, 1e-13);
}

TEST(SimbodyFourBar, MatchesDenseKkt)
{
  const FourBar fb = crankRockerExample();
  for (double crank : {0.0, 0.7, 2.5, -1.9}) {
    const FourBarState s = assembleFourBar(fb, crank, 1.5);
    const FourBarDynamics sim = simbodyFourBarDynamics(fb, s);
    const Reference ref = kktReference(fb, s);
    const double qddScale = ref.qdd.cwiseAbs().maxCoeff(), fScale = ref.force.cwiseAbs().maxCoeff();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(sim.qdd[i], ref.qdd[i], 1e-11 * qddScale) << "crank " << crank;
    EXPECT_NEAR(sim.loopForceOnRocker[0], ref.force[0], 1e-10 * fScale) << "crank " << crank;
    EXPECT_NEAR(sim.loopForceOnRocker[1], ref.force[1], 1e-10 * fScale) << "crank " << crank;
    EXPECT_NEAR(sim.loopForceOnRocker[2], 0.0, 1e-10 * fScale);
    EXPECT_LT(sim.accelerationError, 1e-10);
  }
}
