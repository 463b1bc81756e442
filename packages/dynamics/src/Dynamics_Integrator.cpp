#include "Dynamics_Integrator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <boost/numeric/odeint.hpp>

namespace catena::dynamics {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

/// Odeint's range algebra with the error norm taken over all processes, so
/// that each, integrating its share of the state, accepts and sizes every
/// step alike.
struct ProcessAlgebra : odeint::range_algebra {
  std::function<double(double)> maxOverProcesses;
  template <class S>
  double norm_inf(const S& s) const
  {
    const double mine = odeint::range_algebra::norm_inf(s);
    return maxOverProcesses ? maxOverProcesses(mine) : mine;
  }
};

struct Integrator::Steppers {
  using RK4 = odeint::runge_kutta4<State, double, State, double, ProcessAlgebra>;
  using Dopri = odeint::runge_kutta_dopri5<State, double, State, double, ProcessAlgebra>;
  RK4 rk4;
  odeint::controlled_runge_kutta<Dopri, odeint::default_error_checker<double, ProcessAlgebra, odeint::default_operations>>
      dopri;
  Steppers(const IntegratorOptions& o, const ProcessAlgebra& algebra)
      : rk4(algebra),
        dopri(odeint::default_error_checker<double, ProcessAlgebra, odeint::default_operations>(o.absTol, o.relTol),
              odeint::default_step_adjuster<double, double>(o.maxStep), Dopri(algebra))
  {
  }
};

IntegratorOptions::Method integrationMethodFromName(const std::string& name)
{
  if (name == "Runge-Kutta 4") return IntegratorOptions::Method::RungeKutta4;
  if (name == "Dormand-Prince 5") return IntegratorOptions::Method::DormandPrince5;
  throw std::invalid_argument("unknown integration method '" + name +
                              "' (expected 'Runge-Kutta 4' or 'Dormand-Prince 5')");
}

Integrator::Integrator(const Model& m, DynamicsEvaluator& dynamics, const IntegratorOptions& o)
    : Integrator(m, dynamics, o, StatePartition(m), {})
{
}

Integrator::Integrator(const Model& m, DynamicsEvaluator& dynamics, const IntegratorOptions& o, StatePartition share,
                       std::function<double(double)> maxOverProcesses)
    : model_(m), dynamics_(dynamics), options_(o), share_(std::move(share)), scratch_(share_.size()),
      trialStep_(o.timeStep)
{
  ProcessAlgebra algebra;
  algebra.maxOverProcesses = std::move(maxOverProcesses);
  steppers_ = new Steppers(o, algebra);
  if (!share_.whole()) {
    q_.assign(m.nq(), 0.0);
    v_.assign(m.nv(), 0.0);
    qdd_.assign(m.nv(), 0.0);
  }
  for (int k : share_.bodies()) {
    hasQuaternions_ |= !model::hasScalarCoordinates(m.joint(k).type);
    hasPrescribed_ |= m.isPrescribed(k);
  }
}

Integrator::~Integrator() { delete steppers_; }

void Integrator::applyPrescribed(double t, std::vector<double>& x) const
{
  for (std::size_t i = 0; i < share_.bodies().size(); ++i) {
    const int k = share_.bodies()[i];
    if (!model_.isPrescribed(k)) continue;
    const auto& f = model_.prescribed()[k].coordinate;
    for (std::size_t j = 0; j < f.size(); ++j) {
      x[share_.qAdr(static_cast<int>(i)) + j] = f[j].value(t);
      x[share_.vAdr(static_cast<int>(i)) + j] = f[j].rate(t);
    }
  }
}

void Integrator::derivative(const State& x, State& dxdt, double t)
{
  const double* xs = x.data();
  if (hasPrescribed_) {
    // the specified joints follow their functions whatever the integrator carries
    scratch_ = x;
    applyPrescribed(t, scratch_);
    xs = scratch_.data();
  }
  const double *q = xs, *v = xs + share_.nq();
  double* qdd = dxdt.data() + share_.nq();
  if (!share_.whole()) {
    share_.scatter(xs, q_.data(), v_.data());
    q = q_.data();
    v = v_.data();
    qdd = qdd_.data();
  }
  const std::vector<int>& bodies = share_.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const int k = bodies[i];
    model::coordinateRates(model_.joint(k).type, q + model_.qAdr(k), v + model_.vAdr(k),
                           dxdt.data() + share_.qAdr(static_cast<int>(i)));
  }
  dynamics_.accelerations(t, q, v, qdd);
  if (!share_.whole()) share_.gatherSpeeds(qdd_.data(), dxdt.data() + share_.nq());
  ++stats_.evaluations;
}

void Integrator::advance(double& t, State& x, double tEnd)
{
  auto system = [this](const State& xx, State& dd, double tt) { derivative(xx, dd, tt); };
  const double eps = 1e-12 * std::max(1.0, std::abs(tEnd));
  while (tEnd - t > eps) {
    if (options_.method == IntegratorOptions::Method::RungeKutta4) {
      const double h = std::min(options_.timeStep, tEnd - t);
      steppers_->rk4.do_step(system, x, t, h);
      t = (tEnd - (t + h) <= eps) ? tEnd : t + h;
      stats_.lastStep = h;
    } else {
      double h = std::min(trialStep_, tEnd - t);
      const double t0 = t;
      int failures = 0;
      while (steppers_->dopri.try_step(system, x, t, h) == odeint::fail) {
        ++stats_.rejected;
        if (++failures > 500 || h < 1e-14 * std::max(1.0, std::abs(t)))
          throw std::runtime_error("Dormand-Prince: step size underflow at t = " +
                                   std::to_string(t) + " (the motion is too stiff or singular)");
      }
      stats_.lastStep = t - t0;
      // remember the proposed size unless the step was cut short to land on tEnd
      if (std::abs(t - tEnd) > eps || h > trialStep_) trialStep_ = h;
      if (std::abs(tEnd - t) <= eps) t = tEnd;
    }
    ++stats_.steps;
    if (hasQuaternions_)
      for (std::size_t i = 0; i < share_.bodies().size(); ++i)
        model::normalizeCoordinates(model_.joint(share_.bodies()[i]).type, x.data() + share_.qAdr(static_cast<int>(i)));
    if (hasPrescribed_) applyPrescribed(t, x);
    if (hook_) hook_(t, x);
  }
}

}  // namespace catena::dynamics
