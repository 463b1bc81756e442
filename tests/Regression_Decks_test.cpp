// Every example deck: the O(n) recursion agrees with the O(n^3) mass-matrix
// solution, and the hybrid method with the deck's cuts with both, at the
// initial state and at states along a short trajectory.
#include <gtest/gtest.h>

#include <filesystem>

#include "Decks_Deck.hpp"
#include "Dynamics_Hybrid.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;

namespace {

std::vector<std::string> exampleDecks()
{
  std::vector<std::string> decks;
  for (const auto& e : std::filesystem::directory_iterator(CATENA_DECK_DIR))
    if (e.path().extension() == ".xml") decks.push_back(e.path().string());
  std::sort(decks.begin(), decks.end());
  return decks;
}

class ExampleDeck : public ::testing::TestWithParam<std::string> {};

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

INSTANTIATE_TEST_SUITE_P(Decks, ExampleDeck, ::testing::ValuesIn(exampleDecks()),
                         [](const auto& info) {
                           std::string n = std::filesystem::path(info.param).stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });
