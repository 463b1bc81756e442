// Every example deck: the O(n) recursion agrees with the O(n^3) mass-matrix
// solution, and the hybrid method with the deck's cuts with both, at the
// initial state and at states along a short trajectory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "Decks_Deck.hpp"
#include "Dynamics_Hybrid.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"
#include "Support_Lagrange.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;

namespace {

/// The example decks with (or without) loop-closing joints.
std::vector<std::string> exampleDecks(bool withLoops)
{
  std::vector<std::string> decks;
  for (const auto& e : std::filesystem::directory_iterator(CATENA_DECK_DIR)) {
    if (e.path().extension() != ".xml") continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if ((text.find("\"Loop Joints\"") != std::string::npos) == withLoops) decks.push_back(e.path().string());
  }
  std::sort(decks.begin(), decks.end());
  return decks;
}

std::string deckName(const ::testing::TestParamInfo<std::string>& info)
{
  std::string n = std::filesystem::path(info.param).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

class ExampleDeck : public ::testing::TestWithParam<std::string> {};
class ClosedLoopDeck : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ExampleDeck, RecursiveMatchesMassMatrixAlongATrajectory)
{
  const decks::Deck deck = decks::readDeck(GetParam());
  const model::Model& m = deck.model;
  dynamics::RecursiveDynamics rec(m);
  dynamics::MassMatrixDynamics dense(m);
  // the deck's own cuts (none, some, all) with an exact dense solve
  const model::CutSet cuts = deck.cuts.cutSet(m, 2);
  dynamics::DenseCutSolver direct;
  dynamics::HybridDynamics hybrid(m, cuts, direct);
  dynamics::IntegratorOptions opt = deck.integration;
  dynamics::Integrator integ(m, rec, opt);
  std::vector<double> x = deck.q0;
  x.insert(x.end(), deck.v0.begin(), deck.v0.end());
  std::vector<double> a(m.nv()), b(m.nv()), c(m.nv());
  double t = 0.0;
  for (int i = 0; i <= 5; ++i) {
    if (i > 0) integ.advance(t, x, 0.05 * i);
    rec.accelerations(t, x.data(), x.data() + m.nq(), a.data());
    dense.accelerations(t, x.data(), x.data() + m.nq(), b.data());
    // tolerance grows with the conditioning of M, like the peers' (see shared notes)
    const double tol = 1e-10 * std::max(1.0, m.nbody() / 16.0);
    EXPECT_LT(test::relativeDifference(a, b), tol) << GetParam() << " at t = " << t;
    hybrid.accelerations(t, x.data(), x.data() + m.nq(), c.data());
    EXPECT_LT(test::relativeDifference(c, a), 1e-10) << GetParam() << " hybrid at t = " << t;
  }
}

TEST_P(ClosedLoopDeck, MatchesLagrangeMultipliersAlongATrajectory)
{
  // a run with the deck's stabilization; at states along it the hybrid
  // method with the deck's cuts and with every joint cut, both without
  // Baumgarte terms, against the Lagrange-multiplier solution
  const decks::Deck deck = decks::readDeck(GetParam());
  const model::Model& m = deck.model;
  ASSERT_FALSE(m.loopJoints().empty());
  // a deck whose whole run is shorter than the states sampled here (the
  // seven-body mechanism: 0.03 s at up to 1e3 rad/s, where the Lagrange
  // solution's central differences, 1e-5 s, are good to 1e-5 only) is held
  // to its published reference instead (tests/seven_body_test.py)
  if (deck.finalTime < 0.25) GTEST_SKIP() << GetParam() << " runs " << deck.finalTime << " s only";
  dynamics::DenseCutSolver direct, directAll, directRun;
  for (dynamics::DenseCutSolver* s : {&direct, &directAll, &directRun}) s->setWarningSink({});
  const model::CutSet cuts = deck.cuts.cutSet(m, 2), all = model::CutSet::all(m);
  dynamics::HybridDynamics hybrid(m, cuts, direct), hybridAll(m, all, directAll), run(m, cuts, directRun);
  run.setBaumgarte(deck.constraints.baumgarte);
  dynamics::Integrator integ(m, run, deck.integration);
  std::vector<double> x = deck.q0;
  x.insert(x.end(), deck.v0.begin(), deck.v0.end());
  std::vector<double> a(m.nv()), c(m.nv());
  double t = 0.0;
  for (int i = 0; i <= 5; ++i) {
    if (i > 0) integ.advance(t, x, 0.05 * i);
    const std::vector<double> q(x.begin(), x.begin() + m.nq()), v(x.begin() + m.nq(), x.end());
    const std::vector<double> expected = test::lagrangeQdd(m, q, v, t);
    hybrid.accelerations(t, q.data(), v.data(), a.data());
    hybridAll.accelerations(t, q.data(), v.data(), c.data());
    // the state is off the constraints by the integration error (~1e-10), which moves qdd a little
    EXPECT_LT(test::relativeDifference(a, expected), 1e-7) << GetParam() << " at t = " << t;
    EXPECT_LT(test::relativeDifference(c, a), 1e-9) << GetParam() << " all cut, at t = " << t;
    EXPECT_LT(hybrid.positionViolation(), 1e-8) << GetParam() << " at t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Decks, ExampleDeck, ::testing::ValuesIn(exampleDecks(false)), deckName);
INSTANTIATE_TEST_SUITE_P(Decks, ClosedLoopDeck, ::testing::ValuesIn(exampleDecks(true)), deckName);
