#include <gtest/gtest.h>

#include "Dynamics_PathState.hpp"
#include "Dynamics_Recursive.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using namespace catena::dynamics;

namespace {

// Every body's path state against the recursion's world kinematics. The
// state is formed in eight lanes and chained, so its rounding differs from
// the sweep's: the tolerances scale with the path's length.
void expectPathStatesMatchTheSweep(const model::Model& m, unsigned seed)
{
  std::vector<double> q, v;
  test::randomState(m, seed, q, v);
  RecursiveDynamics rec(m);
  std::vector<double> qdd(m.nv());
  rec.accelerations(0.0, q.data(), v.data(), qdd.data());
  const BodyKinematics& ref = rec.kinematics();
  for (int k = 0; k < m.nbody(); ++k) {
    int depth = 0;
    for (int b = k; b >= 0; b = m.parent(b)) ++depth;
    const double tol = 2e-15 * depth;
    BodyPathState path(m, k);
    BodyKinematics kin(m.nbody());
    path.compute(q.data(), v.data(), kin);
    EXPECT_LT((kin.R[k] - ref.R[k]).norm(), tol) << "body " << k << " of " << m.nbody();
    EXPECT_LT((kin.o[k] - ref.o[k]).norm(), tol * (1.0 + ref.o[k].norm())) << "body " << k;
    EXPECT_LT((kin.com[k] - ref.com[k]).norm(), tol * (1.0 + ref.com[k].norm())) << "body " << k;
    EXPECT_LT((kin.V[k] - ref.V[k]).norm(), tol * (1.0 + ref.V[k].norm())) << "body " << k;
    // from an ancestor halfway up, its state taken as given (a subchain's
    // base's parent, on the process that sweeps the subchain)
    int from = m.parent(k);
    for (int up = 1; from >= 0 && up < depth / 2; ++up) from = m.parent(from);
    if (from < 0) continue;
    BodyPathState below(m, k, from);
    BodyKinematics given(m.nbody());
    given.R[from] = ref.R[from];
    given.o[from] = ref.o[from];
    given.com[from] = ref.com[from];
    given.V[from] = ref.V[from];
    below.compute(q.data(), v.data(), given);
    EXPECT_LT((given.R[k] - ref.R[k]).norm(), tol) << "body " << k << " from " << from;
    EXPECT_LT((given.com[k] - ref.com[k]).norm(), tol * (1.0 + ref.com[k].norm())) << "body " << k << " from " << from;
    EXPECT_LT((given.V[k] - ref.V[k]).norm(), tol * (1.0 + ref.V[k].norm())) << "body " << k << " from " << from;
  }
  EXPECT_THROW(BodyPathState(m, 0, m.nbody() - 1 > 0 ? m.nbody() - 1 : 5), std::invalid_argument);
}

}  // namespace

// Trees with every joint type (the general lanes), 1 to 100 bodies: paths
// shorter than, equal to and longer than the eight lanes.
TEST(BodyPathState, MatchesTheSweepOnRandomTrees)
{
  for (int nbody : {1, 2, 7, 8, 9, 17, 40, 100})
    for (unsigned seed : {1u, 2u}) {
      test::RandomTreeOptions o;
      o.nbody = nbody;
      o.seed = seed * 13 + nbody;
      expectPathStatesMatchTheSweep(test::randomTree(o), seed);
    }
}

// Revolute chains and trees (the lanes' fast path), up to 600 bodies deep.
TEST(BodyPathState, MatchesTheSweepOnRevoluteChains)
{
  for (int nbody : {1, 3, 8, 63, 64, 65, 600})
    for (double branching : {0.0, 0.3}) {
      test::RandomTreeOptions o;
      o.nbody = nbody;
      o.seed = 7 + nbody;
      o.types = {model::JointType::Revolute};
      o.branching = branching;
      o.newRoot = 0.0;
      expectPathStatesMatchTheSweep(test::randomTree(o), 3);
    }
}

// A body's state relative to an ancestor (that ancestor at rest at the
// identity), composed with the ancestor's world state, is its world state;
// and composing three relative states either way round gives the same state
// (to rounding): what the link's parallel prefix over a cut tree relies on.
TEST(BodyPathState, RelativeStatesCompose)
{
  test::RandomTreeOptions o;
  o.nbody = 60;
  o.seed = 9;
  o.newRoot = 0.0;  // one deep tree
  o.branching = 0.1;
  const model::Model m = test::randomTree(o);
  std::vector<double> q, v;
  test::randomState(m, 3, q, v);
  RecursiveDynamics rec(m);
  std::vector<double> qdd(m.nv());
  rec.accelerations(0.0, q.data(), v.data(), qdd.data());
  const BodyKinematics& ref = rec.kinematics();
  const double identity[BodyKinematics::kStateSize] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  // a body, its ancestors a and b (b nearer the ground), and their states
  int k = m.nbody() - 1, depth = 0;
  for (int x = k; x >= 0; x = m.parent(x)) ++depth;
  ASSERT_GE(depth, 6);
  int a = k, b = k;
  for (int up = 0; up < depth / 3; ++up) a = m.parent(a);
  for (int up = 0; up < 2 * depth / 3; ++up) b = m.parent(b);
  auto relative = [&](int body, int from, double* state) {
    BodyKinematics kin(m.nbody());
    kin.setState(from, identity);
    BodyPathState path(m, body, from);
    path.compute(q.data(), v.data(), kin);
    kin.getState(body, state);
  };
  double ka[BodyKinematics::kStateSize], ab[BodyKinematics::kStateSize], b0[BodyKinematics::kStateSize],
      world[BodyKinematics::kStateSize], left[BodyKinematics::kStateSize], right[BodyKinematics::kStateSize];
  relative(k, a, ka);
  relative(a, b, ab);
  {
    BodyKinematics kin(m.nbody());
    BodyPathState(m, b).compute(q.data(), v.data(), kin);
    kin.getState(b, b0);
  }
  ref.getState(k, world);
  // (b0 ab) ka and b0 (ab ka)
  composeBodyStates(b0, ab, left);
  composeBodyStates(left, ka, left);
  composeBodyStates(ab, ka, right);
  composeBodyStates(b0, right, right);
  for (int i = 0; i < BodyKinematics::kStateSize; ++i) {
    EXPECT_NEAR(left[i], world[i], 1e-13 * (1.0 + std::abs(world[i]))) << "entry " << i;
    EXPECT_NEAR(right[i], world[i], 1e-13 * (1.0 + std::abs(world[i]))) << "entry " << i;
  }
}

// The sines and cosines formed ahead of the kinematics (formJointSines(), what
// a process does while it waits for its base's state), taken by the path
// states and by the sweep: the same bits as each forming its own, on a
// revolute chain and on a tree with every joint type (whose paths form their
// own); and a sweep after them forms its own again.
TEST(BodyPathState, SinesFormedAheadGiveTheSameBits)
{
  for (bool revolute : {true, false}) {
    test::RandomTreeOptions o;
    o.nbody = 70;
    o.seed = revolute ? 31 : 32;
    if (revolute) o.types = {model::JointType::Revolute};
    o.newRoot = 0.0;
    const model::Model m = test::randomTree(o);
    std::vector<double> q, v;
    test::randomState(m, 5, q, v);
    ASSERT_FALSE(m.subchains().empty());
    SubchainData own(m, m.subchains()[0]), ahead(m, m.subchains()[0]);
    const int tip = own.body.back();
    BodyPathState mine(m, tip), shared(m, tip);
    BodyKinematics a(m.nbody()), b(m.nbody());
    mine.compute(q.data(), v.data(), a);
    computeKinematics(m, q.data(), v.data(), own, a);
    formJointSines(m, q.data(), ahead);
    shared.compute(q.data(), v.data(), b, ahead);
    EXPECT_TRUE(ahead.sinesFormed);
    computeKinematics(m, q.data(), v.data(), ahead, b);
    EXPECT_FALSE(ahead.sinesFormed);
    for (int j = 0; j < own.nbody; ++j) {
      const int k = own.body[j];
      EXPECT_EQ(a.R[k], b.R[k]) << "body " << k;
      EXPECT_EQ(a.V[k], b.V[k]) << "body " << k;
      EXPECT_EQ(own.At[j], ahead.At[j]) << "body " << k;
    }
    // the next sweep, at other coordinates, forms its own sines
    for (double& x : q) x += 0.25;
    computeKinematics(m, q.data(), v.data(), own, a);
    computeKinematics(m, q.data(), v.data(), ahead, b);
    for (int j = 0; j < own.nbody; ++j) EXPECT_EQ(a.R[own.body[j]], b.R[own.body[j]]) << "body " << own.body[j];
  }
}
