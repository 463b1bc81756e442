// Catena as a parallel library, as a larger Trilinos application would embed
// it: a 64-body pendulum chain cut into one subchain per MPI rank, Gamma F_c =
// Psi solved by Belos CG with a Jacobi preconditioner, each rank integrating
// only its own subchain's share of the state. Rank 0 gathers the shares and
// prints the energy, which the motion conserves; the exit status says whether
// it drifted by more than 1e-6 of its size.
//
//   mpirun -np 2 ./build/examples/distributed_chain
#include <cmath>
#include <cstdio>

#include <Teuchos_ParameterList.hpp>

#include <catena/CutJoint_Gather.hpp>
#include <catena/CutJoint_Parallel.hpp>
#include <catena/CutJoint_Solver.hpp>
#include <catena/Dynamics_Hybrid.hpp>
#include <catena/Dynamics_Integrator.hpp>
#include <catena/Dynamics_Recursive.hpp>
#include <catena/Dynamics_StatePartition.hpp>

using namespace catena;

int main(int argc, char** argv)
{
  cutjoint::ParallelSession session(&argc, &argv);
  // 64 slender links on revolute joints about y, hanging off the ground
  constexpr int kLinks = 64;
  model::ModelBuilder b;
  for (int k = 0; k < kLinks; ++k) {
    model::Body body;
    body.name = "link" + std::to_string(k);
    body.mass = 0.5;
    body.com = spatial::Vec3(0.05, 0.0, 0.0);
    body.inertia = spatial::Vec3(1e-5, 4e-4, 4e-4).asDiagonal();
    b.addBody(body);
    model::Joint j;
    j.name = "hinge" + std::to_string(k);
    j.parent = k - 1;  // -1: the ground
    j.child = k;
    if (k > 0) j.inParent.p = spatial::Vec3(0.1, 0.0, 0.0);
    b.addJoint(j, spatial::Vec3(0.0, 1.0, 0.0));
  }
  b.setGravity(spatial::Vec3(0.0, 0.0, -9.81));
  const model::Model m = b.build();

  // one subchain per rank, dealt in a contiguous run each
  const model::CutSet cuts = model::CutSet::balanced(m, session.size());
  const cutjoint::Distribution dist = cutjoint::distribute(cuts, session.size(), session.rank());
  Teuchos::ParameterList solverList, preconditionerList;
  solverList.set("Solver Type", std::string("Pseudo Block CG"));
  solverList.set("Convergence Tolerance", 1e-12);
  solverList.set("Hold Order", 2);  // warm start from the last three solutions
  preconditionerList.set("Type", std::string("RELAXATION"));
  preconditionerList.set("relaxation: type", std::string("Jacobi"));
  cutjoint::TrilinosCutSolver solver(cuts, dist.ownerOfCut, solverList, preconditionerList, session.comm());
  dynamics::HybridOptions distributed;
  distributed.distributedState = true;
  dynamics::HybridDynamics hybrid(m, cuts, solver, dist.owned, session.exchange(cuts, dist), distributed);

  // this rank's share of the state, integrated with the error norm taken over all ranks
  const dynamics::StatePartition share =
      hybrid.distributedState() ? dynamics::StatePartition(m, hybrid.ownedBodies()) : dynamics::StatePartition(m);
  dynamics::IntegratorOptions options;
  options.absTol = options.relTol = 1e-9;
  dynamics::Integrator integrator(m, hybrid, options, share, [&](double x) { return session.max(x); });
  std::vector<double> q(m.nq(), 0.0), v(m.nv(), 0.0), x(share.size());
  for (int k = 0; k < kLinks; ++k) q[m.qAdr(k)] = 0.8 * std::sin(0.1 * k);  // a curled chain, at rest
  share.gather(q.data(), v.data(), x.data());

  dynamics::RecursiveDynamics whole(m);  // rank 0: every body's kinematics for the energy
  cutjoint::SharedInstant instant{q, v, std::vector<double>(m.nv()), std::vector<double>(m.nv()),
                                  std::vector<double>(cuts.rowCount())};
  double t = 0.0, first = 0.0, worst = 0.0;
  for (int i = 0; i <= 5; ++i) {
    if (i > 0) integrator.advance(t, x, 0.1 * i);
    share.scatter(x.data(), instant.q.data(), instant.v.data());
    cutjoint::gatherShares(session, m, cuts, hybrid.ownedBodies(), hybrid.ownedRowCuts(), instant);
    if (session.rank() != 0) continue;
    const double e =
        dynamics::computeEnergy(m, instant.q.data(), whole.kinematicsAt(instant.q.data(), instant.v.data())).total();
    if (i == 0) first = e;
    worst = std::max(worst, std::abs(e - first));
    std::printf("t = %.1f s  energy %.10f J  (%lld steps, %d ranks, %zu cuts, state %s)\n", t, e,
                static_cast<long long>(integrator.stats().steps), session.size(), cuts.cuts().size(),
                hybrid.distributedState() ? "distributed" : "whole");
  }
  const int drifted = session.max(worst > 1e-6 * std::max(1.0, std::abs(first)) ? 1 : 0);
  if (session.rank() == 0 && drifted) std::fprintf(stderr, "energy drifted by %.3g J\n", worst);
  return drifted;
}
