// Catena coupled with a second physics through Trilinos' Pike: a DC motor's
// armature circuit (a model of this file) drives the shoulder of a two-link
// arm hanging under gravity (Catena, examples/motor_crank.xml).
//
//   electrical (the motor):  L di/dt = V - R i - K_e omega,  omega = the shoulder's rate
//   mechanical (Catena):     the arm, with the generalized force tau = K_t i on the shoulder
//
// Each physics is a pike::BlackBoxModelEvaluator: MotorModel below, and
// Catena through catena::pike::BlackBoxModelEvaluator. Two pike::DataTransfer
// objects carry Catena's response "v: shoulder" to the motor's parameter
// "omega", and the motor's response "torque" to Catena's parameter "joint
// force: shoulder". A pike::BlockGaussSeidel solver (the motor first, then
// Catena; or pike::BlockJacobi, --solver=jacobi) inside a
// pike::TransientStepper with a fixed coupling step dt takes them to 1 s.
// Over a step the motor holds omega at the value it received and integrates
// its linear ODE exactly; it hands on its step-averaged torque (the angular
// impulse over the step, divided by dt), which Catena holds over the step and
// integrates with the deck's fixed-step Runge-Kutta 4 (1 ms steps).
//
// The same system is then integrated as ONE model: x = [q, v, i] by classical
// RK4 at a small step (--reference-step, 1e-4 s), Catena's
// Simulation::accelerations giving the arm's q-double-dot with the joint
// force K_t i set at every stage. The program prints the shoulder angle at
// the end from both, their difference and, last, a line `error <|difference|>`;
// it exits nonzero when the difference exceeds --tol (or the coupled solve
// fails).
//
// Expected order: the coupling is first order in dt. With one Gauss-Seidel
// pass per step (--iterations=1, the default: the conventional serial
// staggered scheme) the motor sees the shoulder's rate at the start of the
// step; with the passes iterated until the torque changes by less than
// --coupling-tol (--iterations=N, N > 1: the implicit, converged staggered
// scheme) it sees the rate at the end of the step. Either way each model holds
// the other's output constant over the step, an O(dt) local error in the rate
// (and the torque) that accumulates to O(dt) at the end; Catena's own RK4 (1
// ms steps, O(1e-12) here) and the monolithic reference (about 2e-12 rad) are
// far more accurate. So error(dt) = C dt + O(dt^2) with, for this deck and
// motor, C = +8.0 rad/s for one pass (error 0.162, 0.0803, 0.0399, 0.0199 rad
// at dt = 0.02, 0.01, 0.005, 0.0025 s: error(dt) / error(dt/2) = 2.02, 2.01,
// 2.005) and C = -7.9 rad/s converged (ratios 1.98, 1.99, 1.995; 5 to 8
// passes per step). Block Jacobi (one pass: both models see the other's
// output from the previous step) reaches the ratio 2 only below dt = 0.0025 s
// (2.86, 2.35, 2.16 over the same steps). The default --tol, 20 dt, is 2.5
// times the expected error. The reference angle is q(1 s) = 12.28341 rad; the
// one-pass coupled run gives 12.36368 rad at dt = 0.01 s.
//
//   ./build/examples/pike_motor_crank --deck=examples/motor_crank.xml --dt=0.01
//   ./build/examples/pike_motor_crank --deck=examples/motor_crank.xml --dt=0.005 --tol=0.08
//   ./build/examples/pike_motor_crank --deck=examples/motor_crank.xml --dt=0.01 --iterations=20 --coupling-tol=1e-10
//   ./build/examples/pike_motor_crank --deck=examples/motor_crank.xml --dt=0.0025 --solver=jacobi
//
// One process (the MPI version with the ranks split between the two codes is
// examples/pike_split_ranks.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Pike_BlackBoxModelEvaluator.hpp>
#include <Pike_DataTransfer.hpp>
#include <Pike_Solver.hpp>
#include <Pike_Solver_BlockGaussSeidel.hpp>
#include <Pike_Solver_BlockJacobi.hpp>
#include <Pike_Solver_TransientStepper.hpp>
#include <Pike_StatusTest.hpp>
#include <Pike_StatusTest_Factory.hpp>
#include <Pike_SolverObserver_DefaultBase.hpp>
#include <Teuchos_Assert.hpp>
#include <Teuchos_CommandLineProcessor.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Tpetra_Core.hpp>

#include <catena/Catena_PikeBlackBox.hpp>
#include <catena/Catena_Simulation.hpp>
#include <catena/Decks_Deck.hpp>

#include "pike_motor.hpp"

using Teuchos::RCP;
using Teuchos::rcp;

namespace {

using namespace pike_motor;  // the motor, the transfers, the coupled solve

/// The same system as one ODE, x = [q; v; i], integrated by classical RK4
/// with `n` steps from the simulation's state (and the current i0) to tEnd;
/// returns the angle of `joint` at tEnd. Needs coordinates whose rates are
/// the speeds (no quaternion joints).
double monolithicAngle(catena::Simulation& sim, int joint, const MotorParameters& p, double i0, double tEnd, int n)
{
  const catena::model::Model& m = sim.model();
  const int nq = m.nq(), nv = m.nv();
  for (int k = 0; k < m.nbody(); ++k)
    if (m.qNum(k) != m.vNum(k) || m.qAdr(k) != m.vAdr(k) || m.joint(k).type == catena::model::JointType::Spherical ||
        m.joint(k).type == catena::model::JointType::Free)
      throw std::invalid_argument("the monolithic reference needs q-dot = v; joint '" + m.joint(k).name +
                                  "' has quaternion coordinates");
  std::vector<double> q, v;
  sim.wholeState(q, v);
  std::vector<double> x(q);
  x.insert(x.end(), v.begin(), v.end());
  x.push_back(i0);
  const int iAt = nq + nv, omegaAt = nq + m.vAdr(joint);
  std::vector<double> qs(nq), vs(nv), qdd(nv);
  auto f = [&](double t, const std::vector<double>& y, std::vector<double>& dy) {
    std::copy(y.begin(), y.begin() + nq, qs.begin());
    std::copy(y.begin() + nq, y.begin() + nq + nv, vs.begin());
    sim.setJointForce(joint, {p.Kt * y[iAt]});
    sim.accelerations(t, qs, vs, qdd);
    for (int k = 0; k < nv; ++k) {
      dy[k] = vs[k];  // q-dot = v
      dy[nq + k] = qdd[k];
    }
    dy[iAt] = (p.V - p.R * y[iAt] - p.Ke * y[omegaAt]) / p.L;
  };
  const double t0 = sim.time(), h = (tEnd - t0) / n;
  const std::size_t size = x.size();
  std::vector<double> k1(size), k2(size), k3(size), k4(size), y(size);
  for (int s = 0; s < n; ++s) {
    const double t = t0 + s * h;
    f(t, x, k1);
    for (std::size_t j = 0; j < size; ++j) y[j] = x[j] + 0.5 * h * k1[j];
    f(t + 0.5 * h, y, k2);
    for (std::size_t j = 0; j < size; ++j) y[j] = x[j] + 0.5 * h * k2[j];
    f(t + 0.5 * h, y, k3);
    for (std::size_t j = 0; j < size; ++j) y[j] = x[j] + h * k3[j];
    f(t + h, y, k4);
    for (std::size_t j = 0; j < size; ++j) x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
  }
  sim.clearExternalLoads();
  return x[m.qAdr(joint)];
}

}  // namespace

int main(int argc, char** argv)
{
  Tpetra::ScopeGuard scope(&argc, &argv);  // MPI and Kokkos, for Catena's Trilinos solvers
  const RCP<const Teuchos::Comm<int>> comm = Tpetra::getDefaultComm();

  std::string deckFile = "motor_crank.xml", joint = "shoulder", solver = "gauss-seidel";
  Coupling c;
  double tol = -1.0, referenceStep = 1e-4;
  MotorParameters motor;
  Teuchos::CommandLineProcessor clp(false);
  clp.setDocString("A DC motor's circuit (a model of this program) drives a Catena arm through Pike; "
                   "the coupled run's final angle is compared with the system integrated as one model.");
  clp.setOption("deck", &deckFile, "Catena deck (examples/motor_crank.xml)");
  clp.setOption("joint", &joint, "the joint the motor drives");
  clp.setOption("dt", &c.dt, "coupling time step [s]");
  clp.setOption("end", &c.end, "end time [s]");
  clp.setOption("tol", &tol, "largest accepted |coupled - monolithic| angle at the end [rad] (default 20 dt)");
  clp.setOption("iterations", &c.iterations, "coupling passes per step: 1 (staggered) or at most N (converged)");
  clp.setOption("coupling-tol", &c.tolerance, "iterations > 1: change in torque between passes [N m]");
  clp.setOption("solver", &solver, "coupling iteration: gauss-seidel or jacobi");
  clp.setOption("reference-step", &referenceStep, "RK4 step of the monolithic reference [s]");
  clp.setOption("voltage", &motor.V, "motor supply voltage [V]");
  clp.setOption("resistance", &motor.R, "armature resistance [Ohm]");
  clp.setOption("inductance", &motor.L, "armature inductance [H]");
  clp.setOption("kt", &motor.Kt, "torque constant [N m/A]");
  clp.setOption("ke", &motor.Ke, "back-EMF constant [V s/rad]");
  const auto parsed = clp.parse(argc, argv);
  if (parsed == Teuchos::CommandLineProcessor::PARSE_HELP_PRINTED) return 0;
  if (parsed != Teuchos::CommandLineProcessor::PARSE_SUCCESSFUL) return 2;
  if (comm->getSize() != 1) {
    if (comm->getRank() == 0)
      std::fprintf(stderr, "pike_motor_crank runs on one process; examples/pike_split_ranks splits the ranks\n");
    return 2;
  }
  if (!(c.dt > 0.0) || !(c.end > 0.0) || c.iterations < 1 || !(referenceStep > 0.0) ||
      (solver != "gauss-seidel" && solver != "jacobi")) {
    std::fprintf(stderr, "pike_motor_crank: need dt > 0, end > 0, iterations >= 1, reference-step > 0 and "
                         "solver gauss-seidel or jacobi\n");
    return 2;
  }
  c.solver = solver;
  if (tol < 0.0) tol = 20.0 * c.dt;

  try {
    // the coupled run: Catena and the motor, each its own Pike model
    const RCP<catena::Simulation> sim = rcp(new catena::Simulation(catena::readDeckFile(deckFile, comm), comm));
    const int k = sim->model().jointIndex(joint);
    if (k < 0 || sim->model().vNum(k) != 1)
      throw std::invalid_argument(deckFile + ": no joint '" + joint + "' with one speed for the motor to drive");
    c.begin = sim->time();
    const RCP<catena::pike::BlackBoxModelEvaluator> catenaModel =
        rcp(new catena::pike::BlackBoxModelEvaluator(sim, "Catena"));
    const RCP<MotorModel> motorModel = rcp(new MotorModel(motor, c.begin));
    std::printf("pike_motor_crank: %s\n", sim->description().c_str());
    const std::string passLimit = c.iterations == 1 ? std::string("one pass per step")
                                                 : "at most " + std::to_string(c.iterations) + " passes per step";
    std::printf("coupling: %s, %s, dt = %g s, t = %g to %g s\n",
                c.solver == "jacobi" ? "Block Jacobi" : "Block Gauss-Seidel (motor, then Catena)", passLimit.c_str(),
                c.dt, c.begin, c.end);
    int steps = 0;
    long passes = 0;
    const pike::SolveStatus status = runCoupled(c, motorModel, catenaModel, joint, comm, steps, passes);
    const auto response = [&](const std::string& name) {
      return catenaModel->getResponse(catenaModel->getResponseIndex(name))[0];
    };
    const double coupled = response(catena::pike::BlackBoxModelEvaluator::coordinatesResponse(joint));
    const double coupledTime = response("time");
    std::printf("coupled:    %s angle %.12f rad at t = %.12g s (%d steps, %.2f passes per step, %s)\n",
                joint.c_str(), coupled, coupledTime, steps, static_cast<double>(passes) / std::max(steps, 1),
                statusName(status));

    // the same system as one model: a fresh simulation of the deck
    catena::Simulation whole(catena::readDeckFile(deckFile, comm), comm);
    const int n = static_cast<int>(std::ceil((c.end - whole.time()) / referenceStep - 1e-9));
    const double monolithic = monolithicAngle(whole, k, motor, 0.0, c.end, n);
    std::printf("monolithic: %s angle %.12f rad at t = %.12g s (RK4, %d steps)\n", joint.c_str(), monolithic, c.end,
                n);

    const double difference = coupled - monolithic;
    const bool ok = status == pike::CONVERGED && std::abs(coupledTime - c.end) <= 1e-9 * std::max(1.0, c.end) &&
                    std::isfinite(difference) && std::abs(difference) <= tol;
    std::printf("difference %.6e rad (tolerance %.3e): %s\n", difference, tol, ok ? "ok" : "FAILED");
    std::printf("error %.9e\n", std::abs(difference));
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pike_motor_crank: %s\n", e.what());
    return 1;
  }
}
