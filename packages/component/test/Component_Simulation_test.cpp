// catena::Simulation, the facade an application holds: built from a
// ParameterList and a communicator, checked against independent paths (the
// deck file, the O(n^3) mass-matrix method, the model's own loads, one rank
// against several, two simulations side by side on split communicators).
#include <gtest/gtest.h>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Teuchos_DefaultMpiComm.hpp>
#include <Teuchos_DefaultSerialComm.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Teuchos_XMLParameterListHelpers.hpp>
#include <Tpetra_Core.hpp>

#include "Catena_Simulation.hpp"
#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"
#include "Dynamics_StatePartition.hpp"

using catena::Simulation;
using catena::SimulationOptions;

namespace {

std::string deckPath(const std::string& name) { return std::string(CATENA_DECK_DIR) + "/" + name; }

Teuchos::RCP<const Teuchos::Comm<int>> world() { return Tpetra::getDefaultComm(); }
Teuchos::RCP<const Teuchos::Comm<int>> self() { return Teuchos::rcp(new Teuchos::SerialComm<int>()); }

double maxDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

double maxAbs(const std::vector<double>& a)
{
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

/// The deck's error message, or "" when it is accepted.
std::string deckError(const Teuchos::ParameterList& list)
{
  try {
    Simulation sim(list, self(), {}, "app.xml");
  } catch (const catena::decks::DeckError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Simulation, FromAParameterListAsFromTheDeckFile)
{
  // on every rank count: the list the application holds, the file the driver
  // reads and the O(n^3) mass-matrix method (one rank) give the same qdd
  for (const char* name : {"branched-tree.xml", "spatial-chain-32-hybrid.xml", "free-floating-tree.xml"}) {
    SCOPED_TRACE(name);
    const Teuchos::RCP<Teuchos::ParameterList> list = Teuchos::getParametersFromXmlFile(deckPath(name));
    Simulation fromList(*list, world());
    Simulation fromFile(catena::readDeckFile(deckPath(name), world()), world());
    const std::vector<double> a = fromList.initialAccelerations(), b = fromFile.initialAccelerations();
    ASSERT_EQ(a.size(), static_cast<std::size_t>(fromList.model().nv()));
    EXPECT_EQ(a, b);  // bit for bit

    SimulationOptions o;
    o.method = "mass-matrix";
    Simulation reference(*list, self(), o);
    EXPECT_LT(maxDifference(a, reference.initialAccelerations()), 1e-9 * std::max(1.0, maxAbs(a)));
    // the list as read, with its defaults, reads back as the same deck
    Simulation again(*fromList.getParameterList(), world());
    EXPECT_EQ(again.initialAccelerations(), a);
  }
}

TEST(Simulation, ValidatesTheListAsADeckIsValidated)
{
  const Teuchos::RCP<Teuchos::ParameterList> good = Teuchos::getParametersFromXmlFile(deckPath("pendulum.xml"));
  EXPECT_EQ(deckError(*good), "");

  Teuchos::ParameterList typo(*good);
  typo.sublist("Time Integration").set("Final Tme", 2.0);
  EXPECT_NE(deckError(typo).find("app.xml: Catena/Time Integration"), std::string::npos) << deckError(typo);
  EXPECT_NE(deckError(typo).find("Final Tme"), std::string::npos);

  Teuchos::ParameterList belos(*good);
  belos.sublist("Linear Solver").set("Convergence Tolerence", 1e-8);
  const std::string belosError = deckError(belos);
  EXPECT_NE(belosError.find("app.xml: Catena/Linear Solver: 'Convergence Tolerence' is not a parameter of Catena or Belos"), std::string::npos) << belosError;
  EXPECT_NE(belosError.find("did you mean 'Convergence Tolerance'"), std::string::npos) << belosError;

  Teuchos::ParameterList ifpack(*good);
  ifpack.sublist("Preconditioner").set("relaxation: sweps", 2);
  const std::string ifpackError = deckError(ifpack);
  EXPECT_NE(ifpackError.find("app.xml: Catena/Preconditioner: 'relaxation: sweps' is not a parameter of Ifpack2"), std::string::npos)
      << ifpackError;
  EXPECT_NE(ifpackError.find("did you mean 'relaxation: sweeps'"), std::string::npos) << ifpackError;

  Teuchos::ParameterList solver(*good);
  solver.sublist("Linear Solver").set("Solver Type", std::string("Pseudo Blok CG"));
  // Belos matches solver names without case and lists them in capitals
  EXPECT_NE(deckError(solver).find("did you mean 'PSEUDO BLOCK CG'"), std::string::npos) << deckError(solver);

  // every key the valid list names is one a deck may set
  const Teuchos::RCP<const Teuchos::ParameterList> valid = Simulation::validParameters();
  EXPECT_TRUE(valid->sublist("Time Integration").isParameter("Final Time"));
  EXPECT_TRUE(valid->sublist("Linear Solver").isParameter("Hold Order"));
  EXPECT_TRUE(valid->sublist("Linear Solver").isParameter("Convergence Tolerance"));
  EXPECT_TRUE(valid->sublist("Preconditioner").isParameter("relaxation: sweeps"));
  EXPECT_FALSE(valid->sublist("Time Integration").getEntry("Final Time").docString().empty());
}

TEST(Simulation, ExternalLoadsActAsTheModelsOwn)
{
  // a force and torque at a body's mass center and a generalized joint force
  // set from outside give the qdd of the same loads written in the deck
  const Teuchos::RCP<Teuchos::ParameterList> plain = Teuchos::getParametersFromXmlFile(deckPath("double-pendulum.xml"));
  Teuchos::ParameterList loaded(*plain);
  Teuchos::ParameterList& load = loaded.sublist("Model").sublist("Loads").sublist("Body Loads").sublist("push");
  load.set("Body", std::string("lower"));
  load.set("Force", catena::decks::doubles({1.5, -2.0, 3.0}));
  load.set("Torque", catena::decks::doubles({0.25, -0.5, 0.75}));
  load.set("Point", catena::decks::doubles({0.0, 0.0, -0.5}));  // its mass center
  loaded.sublist("Model").sublist("Joints").sublist("elbow").set("Force", catena::decks::doubles({0.7}));

  for (const char* method : {"recursive", "mass-matrix", "hybrid"}) {
    SCOPED_TRACE(method);
    SimulationOptions o;
    o.method = method;
    Simulation reference(loaded, self(), o);
    Simulation pushed(*plain, self(), o);
    const catena::model::Model& m = pushed.model();
    pushed.setBodyLoad(m.bodyIndex("lower"), catena::spatial::Vec3(1.5, -2.0, 3.0),
                       catena::spatial::Vec3(0.25, -0.5, 0.75));
    pushed.setJointForce(m.jointIndex("elbow"), {0.7});
    const std::vector<double> a = reference.initialAccelerations(), b = pushed.initialAccelerations();
    EXPECT_LT(maxDifference(a, b), 1e-12);
    EXPECT_GT(maxDifference(a, Simulation(*plain, self(), o).initialAccelerations()), 0.1);  // the loads matter
    pushed.clearExternalLoads();
    EXPECT_EQ(pushed.initialAccelerations(), Simulation(*plain, self(), o).initialAccelerations());
  }
  Simulation sim(*plain, self());
  EXPECT_THROW(sim.setJointForce(0, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(sim.setBodyLoad(7, catena::spatial::Vec3::Zero(), catena::spatial::Vec3::Zero()), std::out_of_range);
}

TEST(Simulation, StepsAndStateOnEveryRankAgreeWithOneRank)
{
  // the hybrid chain on all ranks of the world, its share integrated per
  // rank, against the same deck on one process
  const Teuchos::RCP<Teuchos::ParameterList> list =
      Teuchos::getParametersFromXmlFile(deckPath("spatial-chain-32-hybrid.xml"));
  Simulation all(*list, world()), one(*list, self());
  EXPECT_EQ(all.distributedState(), world()->getSize() > 1);
  EXPECT_EQ(static_cast<int>(all.ownedCoordinates().size() + all.ownedSpeeds().size()), all.stateLayout().size());
  all.advance(0.02);
  one.advance(0.02);
  std::vector<double> qa, va, qb, vb;
  all.wholeState(qa, va);
  one.wholeState(qb, vb);
  EXPECT_LT(maxDifference(qa, qb), 1e-9);
  EXPECT_LT(maxDifference(va, vb), 1e-9);
  EXPECT_NEAR(all.energy().total(), one.energy().total(), 1e-9);
  EXPECT_EQ(all.integratorStats().steps, one.integratorStats().steps);
  const std::vector<double> fa = all.cutLoads(), fb = one.cutLoads();
  EXPECT_EQ(fa.size(), static_cast<std::size_t>(all.cuts().rowCount()));
  EXPECT_LT(maxDifference(fa, fb), 1e-6 * std::max(1.0, maxAbs(fb)));
}

TEST(Simulation, TwoSimulationsOnSplitCommunicators)
{
  // an application that owns MPI splits its ranks in two and runs one
  // simulation on each half at the same time; each agrees with its deck on
  // one process, and neither sees the other's ranks
  const int P = world()->getSize(), me = world()->getRank();
  if (P < 2) GTEST_SKIP() << "needs 2 or more ranks";
  const int color = me < P / 2 ? 0 : 1;
  MPI_Comm half;
  MPI_Comm_split(MPI_COMM_WORLD, color, me, &half);
  {
    const Teuchos::RCP<const Teuchos::Comm<int>> comm =
        Teuchos::rcp(new Teuchos::MpiComm<int>(Teuchos::opaqueWrapper(half)));
    const std::string name = color == 0 ? "spatial-chain-32-hybrid.xml" : "branched-tree-cut.xml";
    const Teuchos::RCP<Teuchos::ParameterList> list = Teuchos::getParametersFromXmlFile(deckPath(name));
    Simulation mine(*list, comm), alone(*list, self());
    EXPECT_EQ(mine.size(), color == 0 ? P / 2 : P - P / 2);
    EXPECT_LT(maxDifference(mine.initialAccelerations(), alone.initialAccelerations()), 1e-9);
    mine.advance(0.01);
    alone.advance(0.01);
    std::vector<double> q, v, q1, v1;
    mine.wholeState(q, v);
    alone.wholeState(q1, v1);
    EXPECT_LT(maxDifference(q, q1), 1e-9);
    EXPECT_LT(maxDifference(v, v1), 1e-9);
  }
  MPI_Comm_free(&half);
}

TEST(Simulation, JointReactionsByNewtonEuler)
{
  {
    // the simple pendulum at rest at 0.5 rad: the pivot pushes m (a - g) on
    // the bob, a = theta-ddot x r, and transmits no moment (the bob's inertia
    // is isotropic, the motion planar): derived by hand
    Simulation sim(*Teuchos::getParametersFromXmlFile(deckPath("pendulum.xml")), self());
    const double theta = 0.5, l = 0.5, mass = 1.0, g = 9.81;
    const double thetaDdot = sim.initialAccelerations()[0];
    EXPECT_NEAR(thetaDdot, -mass * g * l * std::sin(theta) / (0.001 + mass * l * l), 1e-12);
    const catena::spatial::Vec3 r(-l * std::sin(theta), 0.0, -l * std::cos(theta));  // R_y(theta) (0, 0, -l)
    const catena::spatial::Vec3 a = catena::spatial::Vec3(0.0, thetaDdot, 0.0).cross(r);
    const std::vector<Simulation::JointReaction> f = sim.jointReactions();
    ASSERT_EQ(f.size(), 1u);
    EXPECT_LT((f[0].force - mass * (a + catena::spatial::Vec3(0.0, 0.0, g))).norm(), 1e-12);
    EXPECT_LT(f[0].torque.norm(), 1e-12);
  }
  {
    // a four-bar (revolute joints about y, no springs, one loop joint): each
    // tree joint transmits no moment about its own axis once the loop
    // joint's constraint load is counted (without it, P^T f would be the
    // loop's J^T lambda, not zero); on every rank the same as on one
    const Teuchos::RCP<Teuchos::ParameterList> list = Teuchos::getParametersFromXmlFile(deckPath("four-bar.xml"));
    Simulation all(*list, world()), one(*list, self());
    all.advance(0.05);
    one.advance(0.05);
    const std::vector<Simulation::JointReaction> f = all.jointReactions(), f1 = one.jointReactions();
    double scale = 0.0;  // [N]; the links are about 1 m long
    for (const auto& r : f) scale = std::max(scale, r.force.norm());
    EXPECT_GT(scale, 1.0);  // the hinges do carry loads
    for (std::size_t k = 0; k < f.size(); ++k) {
      EXPECT_LT(std::abs(f[k].torque.y()), 1e-9 * scale) << all.model().joint(static_cast<int>(k)).name;
      EXPECT_LT((f[k].force - f1[k].force).norm(), 1e-8 * scale);
      EXPECT_LT((f[k].torque - f1[k].torque).norm(), 1e-8 * scale);
    }
  }
  {
    // a tree with every joint type, springs, a tabulated torque and a
    // strut: the hybrid method with cuts and the uncut recursion give the
    // same motion, so the same reactions
    const Teuchos::RCP<Teuchos::ParameterList> list = Teuchos::getParametersFromXmlFile(deckPath("branched-tree-cut.xml"));
    SimulationOptions recursive;
    recursive.method = "recursive";
    Simulation cut(*list, world()), uncut(*list, self(), recursive);
    const std::vector<Simulation::JointReaction> f = cut.jointReactions(), f1 = uncut.jointReactions();
    double scale = 1.0;
    for (const auto& r : f1) scale = std::max({scale, r.force.norm(), r.torque.norm()});
    for (std::size_t k = 0; k < f.size(); ++k) {
      EXPECT_LT((f[k].force - f1[k].force).norm(), 1e-9 * scale);
      EXPECT_LT((f[k].torque - f1[k].torque).norm(), 1e-9 * scale);
    }
  }
}

TEST(Simulation, RefusesAlikeOnEveryRank)
{
  // every rank throws where one would (no rank left waiting in a collective)
  const Teuchos::RCP<Teuchos::ParameterList> list =
      Teuchos::getParametersFromXmlFile(deckPath("spatial-chain-32-hybrid.xml"));
  Simulation sim(*list, world());
  std::string path = "catena-component-open-twice.h5";
  if (world()->getRank() == 0) std::remove(path.c_str());
  world()->barrier();
  sim.openResults(path, true);
  EXPECT_THROW(sim.openResults(path + "2", true), std::logic_error);
  sim.closeResults("complete");
  EXPECT_THROW(sim.advance(std::numeric_limits<double>::infinity()), std::invalid_argument);
  std::vector<double> x = sim.state();
  if (!x.empty()) {
    x[0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(sim.setState(0.0, x), std::invalid_argument);
  }
  world()->barrier();
  if (world()->getRank() == 0) std::remove(path.c_str());
  // a list read from a program keeps XML text, whatever its source's name
  Simulation yamlNamed(*list, self(), {}, "app.yaml");
  EXPECT_EQ(yamlNamed.getParameterList()->sublist("Time Integration").get<double>("Final Time"), 2.0);
}

TEST(Simulation, JointReactionsWithTheWholeStateOnEveryRank)
{
  // a loop deck projected onto its constraints keeps the whole state on
  // every rank; each rank's reactions are still the one-process ones
  const Teuchos::RCP<Teuchos::ParameterList> list = Teuchos::getParametersFromXmlFile(deckPath("tree-with-loops.xml"));
  list->sublist("Constraint Stabilization").set("Projection", std::string("Positions and Velocities"));
  Simulation all(*list, world()), one(*list, self());
  EXPECT_FALSE(all.distributedState());
  const std::vector<Simulation::JointReaction> f = all.jointReactions(), f1 = one.jointReactions();
  double scale = 1.0;
  for (const auto& r : f1) scale = std::max({scale, r.force.norm(), r.torque.norm()});
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_LT((f[k].force - f1[k].force).norm(), 1e-9 * scale) << k;
    EXPECT_LT((f[k].torque - f1[k].torque).norm(), 1e-9 * scale) << k;
  }
}
