// catena::thyra::ModelEvaluator against the Simulation it wraps: f is the
// Simulation's dx/dt, p(0) acts as Simulation::setJointForce, g(0) and g(1)
// are its energies and body positions; on every rank count.
#include <gtest/gtest.h>

#include <cmath>

#include <Teuchos_XMLParameterListHelpers.hpp>
#include <Thyra_VectorStdOps.hpp>
#include <Tpetra_Core.hpp>

#include "Catena_Simulation.hpp"
#include "Catena_ThyraModelEvaluator.hpp"
#include "Decks_Deck.hpp"
#include "Dynamics_StatePartition.hpp"

using catena::Simulation;

namespace {

double largestDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST(ThyraModelEvaluator, IsTheSimulationsODE)
{
  const auto comm = Tpetra::getDefaultComm();
  const auto list = Teuchos::getParametersFromXmlFile(std::string(CATENA_DECK_DIR) + "/spatial-chain-32-hybrid.xml");
  auto sim = Teuchos::rcp(new Simulation(*list, comm));
  const std::vector<int> bodies = {0, 31};
  auto me = catena::thyra::modelEvaluator(sim, bodies);
  ASSERT_EQ(me->Np(), 1);
  ASSERT_EQ(me->Ng(), 2);
  EXPECT_EQ(me->get_x_space()->dim(), sim->model().nq() + sim->model().nv());  // each entry once over the ranks

  // a state off the initial one, and forces along this rank's speeds
  std::vector<double> x = sim->state();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.01 * std::sin(1.0 + static_cast<double>(i));
  const int nv = sim->stateLayout().nv();
  std::vector<double> p(nv);
  for (int i = 0; i < nv; ++i) p[i] = 0.3 * std::cos(0.5 * i);

  auto xv = Thyra::createMember(me->get_x_space());
  catena::thyra::setLocalValues(x, *xv);
  auto pv = Thyra::createMember(me->get_p_space(0));
  catena::thyra::setLocalValues(p, *pv);
  auto f = Thyra::createMember(me->get_f_space());
  auto g0 = Thyra::createMember(me->get_g_space(0));
  auto g1 = Thyra::createMember(me->get_g_space(1));
  Thyra::ModelEvaluatorBase::InArgs<double> in = me->createInArgs();
  in.set_x(xv);
  in.set_t(0.125);
  in.set_p(0, pv);
  Thyra::ModelEvaluatorBase::OutArgs<double> out = me->createOutArgs();
  out.set_f(f);
  out.set_g(0, g0);
  out.set_g(1, g1);
  me->evalModel(in, out);

  // the same through the Simulation: the forces on this rank's speeds (every
  // rank's, for the cut joints read on both sides), then dx/dt
  Simulation direct(*list, comm);
  std::vector<double> mine(sim->model().nv(), 0.0);
  const std::vector<int> speeds = direct.ownedSpeeds();
  for (int i = 0; i < nv; ++i) mine[speeds[i]] = p[i];
  Teuchos::reduceAll(*comm, Teuchos::REDUCE_SUM, static_cast<int>(mine.size()), std::vector<double>(mine).data(),
                     mine.data());
  const catena::model::Model& m = direct.model();
  for (int k = 0; k < m.nbody(); ++k)
    if (m.vNum(k) > 0)
      direct.setJointForce(k, std::vector<double>(mine.begin() + m.vAdr(k), mine.begin() + m.vAdr(k) + m.vNum(k)));
  std::vector<double> dxdt;
  direct.stateDerivative(0.125, x, dxdt);
  EXPECT_LT(largestDifference(catena::thyra::localValues(*f), dxdt), 1e-12);

  direct.setState(0.125, x);
  const catena::dynamics::Energy e = direct.energy();
  EXPECT_LT(largestDifference(catena::thyra::localValues(*g0), {e.kinetic, e.potential, e.total()}), 1e-12);
  const std::vector<catena::spatial::Vec3> positions = direct.bodyPositions();
  std::vector<double> expected;
  for (int b : bodies) expected.insert(expected.end(), positions[b].data(), positions[b].data() + 3);
  EXPECT_LT(largestDifference(catena::thyra::localValues(*g1), expected), 1e-12);
  EXPECT_EQ(sim->time(), 0.125);  // g moved the Simulation to (t, x)

  // without p(0) the nominal (zero) forces are back: f is the unforced dx/dt
  Thyra::ModelEvaluatorBase::InArgs<double> bare = me->createInArgs();
  bare.set_x(xv);
  bare.set_t(0.125);
  Thyra::ModelEvaluatorBase::OutArgs<double> fOnly = me->createOutArgs();
  fOnly.set_f(f);
  me->evalModel(bare, fOnly);
  Simulation unforced(*list, comm);
  unforced.stateDerivative(0.125, x, dxdt);
  EXPECT_LT(largestDifference(catena::thyra::localValues(*f), dxdt), 1e-12);
}
