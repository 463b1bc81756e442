// Catena driven by a Trilinos time integrator: a deck's catena::Simulation
// wrapped in catena::thyra::ModelEvaluator and integrated by Rythmos'
// explicit Runge-Kutta stepper (the classical 4-stage RK4 tableau, "Explicit
// 4 Stage") with fixed steps of the deck's Time Step up to its Final Time.
// Rank 0 writes the final state, gathered in model order (q, then v), one
// "%.17g" value a line, to stdout or the output file.
//
// To check itself it then integrates the same deck with Catena's own RK4 on
// a second Simulation (Simulation::advance) and reports the largest
// difference of q and of v (on stderr where the state goes to stdout, else
// on stdout); the exit status is 1 if either exceeds the tolerance. The two
// take the same steps with the same tableau, so they agree to rounding. The
// deck must therefore use "Runge-Kutta 4" and have scalar joints only
// (revolute, prismatic, cylindrical, universal, planar): Catena renormalizes
// quaternions (spherical and free joints) after every step, and resets
// joints with specified motion to their functions, which a Thyra model
// evaluator cannot do; nor may it project onto loop constraints. Other decks
// are refused (exit status 2).
//
// Runs on any number of ranks: the Simulation then distributes its state and
// each rank's Thyra vectors hold its share.
//
//   ./build/examples/rythmos_integration examples/rythmos_deck.xml [OUTPUT|-] [TOLERANCE]
//   mpirun -np 2 ./build/examples/rythmos_integration examples/rythmos_deck.xml - 1e-12
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <Rythmos_ExplicitRKStepper.hpp>
#include <Rythmos_RKButcherTableauBuilder.hpp>
#include <Teuchos_CommHelpers.hpp>
#include <Teuchos_RCP.hpp>
#include <Thyra_VectorSpaceBase.hpp>
#include <Tpetra_Core.hpp>

#include <catena/Catena_Simulation.hpp>
#include <catena/Catena_ThyraModelEvaluator.hpp>
#include <catena/Decks_Deck.hpp>

namespace {

using catena::Simulation;
using MEB = Thyra::ModelEvaluatorBase;

/// Why this deck cannot be checked against Catena's integrator ("" if it can).
std::string unsupported(const catena::decks::Deck& deck)
{
  if (deck.integration.method != catena::dynamics::IntegratorOptions::Method::RungeKutta4)
    return "its Time Integration Method is not 'Runge-Kutta 4'";
  const catena::model::Model& m = deck.model;
  for (int k = 0; k < m.nbody(); ++k) {
    if (!catena::model::hasScalarCoordinates(m.joint(k).type))
      return "joint '" + m.joint(k).name + "' has a quaternion, which Catena renormalizes after every step";
    if (m.isPrescribed(k)) return "joint '" + m.joint(k).name + "' has specified motion";
  }
  if (deck.constraints.project && !m.loopJoints().empty()) return "it projects onto its loop constraints";
  return "";
}

double maxAbsDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

int run(int argc, char** argv)
{
  const Teuchos::RCP<const Teuchos::Comm<int>> comm = Tpetra::getDefaultComm();
  const bool root = comm->getRank() == 0;
  if (argc < 2 || argc > 4) {
    if (root) std::fprintf(stderr, "usage: %s DECK [OUTPUT|-] [TOLERANCE (default 1e-12)]\n", argv[0]);
    return 2;
  }
  const std::string deckPath = argv[1];
  const std::string outputPath = argc > 2 ? argv[2] : "-";
  const double tolerance = argc > 3 ? std::strtod(argv[3], nullptr) : 1e-12;

  const catena::decks::Deck deck = catena::readDeckFile(deckPath, comm);
  const std::string why = unsupported(deck);
  if (!why.empty()) {
    if (root) std::fprintf(stderr, "%s: deck refused: %s\n", deckPath.c_str(), why.c_str());
    return 2;
  }
  const double dt = deck.integration.timeStep, tEnd = deck.finalTime;

  // --- Rythmos ---------------------------------------------------------------
  const auto simulation = Teuchos::rcp(new Simulation(deck, comm));
  const Teuchos::RCP<catena::thyra::ModelEvaluator> model = catena::thyra::modelEvaluator(simulation);
  const Teuchos::RCP<Rythmos::ExplicitRKStepper<double>> stepper =
      Rythmos::explicitRKStepper<double>(model, Rythmos::createRKBT<double>("Explicit 4 Stage"));
  stepper->setInitialCondition(model->getNominalValues());

  // the steps of Catena's RK4 (Dynamics_Integrator.cpp): dt, the last one cut to land on tEnd
  const double eps = 1e-12 * std::max(1.0, std::abs(tEnd));
  double t = simulation->time();
  long long steps = 0;
  while (tEnd - t > eps) {
    const double h = std::min(dt, tEnd - t);
    const double taken = stepper->takeStep(h, Rythmos::STEP_TYPE_FIXED);
    if (taken != h) throw std::runtime_error("Rythmos took a step of " + std::to_string(taken) + " s at t = " +
                                             std::to_string(t) + " s instead of " + std::to_string(h));
    t = (tEnd - (t + h) <= eps) ? tEnd : t + h;
    ++steps;
  }
  const Rythmos::StepStatus<double> status = stepper->getStepStatus();
  simulation->setState(t, catena::thyra::localValues(*status.solution));
  const catena::model::Model& m = simulation->model();
  std::vector<double> q(m.nq()), v(m.nv());
  simulation->wholeState(q, v);

  // the energy at the end through the model evaluator's response g(0)
  MEB::InArgs<double> in = model->getNominalValues();
  in.set_x(status.solution);
  in.set_t(t);
  constexpr int kEnergy = catena::thyra::ModelEvaluator::kEnergy;
  MEB::OutArgs<double> out = model->createOutArgs();
  const Teuchos::RCP<Thyra::VectorBase<double>> energy = Thyra::createMember(model->get_g_space(kEnergy));
  out.set_g(kEnergy, energy);
  model->evalModel(in, out);
  const std::vector<double> e = catena::thyra::localValues(*energy);

  FILE* report = stderr;
  if (root) {
    FILE* state = stdout;
    if (outputPath != "-") {
      state = std::fopen(outputPath.c_str(), "w");
      if (!state) throw std::runtime_error("cannot write " + outputPath);
      report = stdout;
    }
    for (double x : q) std::fprintf(state, "%.17g\n", x);
    for (double x : v) std::fprintf(state, "%.17g\n", x);
    if (state != stdout && std::fclose(state) != 0) throw std::runtime_error("cannot write " + outputPath);
    std::fprintf(report, "%s\nRythmos explicit RK4: %lld steps of %g s to t = %.17g s; energy %.12g J "
                         "(kinetic %.12g, potential %.12g)\n",
                 model->description().c_str(), steps, dt, t, e[2], e[0], e[1]);
  }

  // --- Catena's own RK4 on a second Simulation -----------------------------
  Simulation reference(deck, comm);
  reference.advance(tEnd);
  std::vector<double> qRef(m.nq()), vRef(m.nv());
  reference.wholeState(qRef, vRef);
  const double dq = maxAbsDifference(q, qRef), dv = maxAbsDifference(v, vRef);
  const bool agree = dq <= tolerance && dv <= tolerance;  // false for NaN
  if (root)
    std::fprintf(report,
                 "Catena RK4: %lld steps; max |q - q_catena| = %.3g, max |v - v_catena| = %.3g: %s (tolerance %g)\n",
                 static_cast<long long>(reference.integratorStats().steps), dq, dv, agree ? "agree" : "DIFFER",
                 tolerance);
  return agree ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv)
{
  Tpetra::ScopeGuard tpetra(&argc, &argv);  // MPI and Kokkos, for the Simulations and Thyra alike
  try {
    return run(argc, argv);  // every Trilinos object is gone before the guard finalizes
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rythmos_integration: %s\n", e.what());
    return 2;
  }
}
