#include "Dynamics_Integrator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/numeric/odeint.hpp>

namespace catena::dynamics {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

struct Integrator::Steppers {
  odeint::runge_kutta4<State> rk4;
  odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>> dopri;
  explicit Steppers(const IntegratorOptions& o)
      : dopri(odeint::default_error_checker<double, odeint::range_algebra,
                                            odeint::default_operations>(o.absTol, o.relTol),
              odeint::default_step_adjuster<double, double>(o.maxStep))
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
    : model_(m), dynamics_(dynamics), options_(o), scratch_(m.nq() + m.nv()), qdot_(7),
      trialStep_(o.timeStep), steppers_(new Steppers(o))
{
  for (int k = 0; k < m.nbody(); ++k) {
    hasQuaternions_ |= !model::hasScalarCoordinates(m.joint(k).type);
    hasPrescribed_ |= m.isPrescribed(k);
  }
}

Integrator::~Integrator() { delete steppers_; }

void Integrator::applyPrescribed(double t, std::vector<double>& x) const
{
  for (int k = 0; k < model_.nbody(); ++k) {
    if (!model_.isPrescribed(k)) continue;
    const auto& f = model_.prescribed()[k].coordinate;
    for (std::size_t i = 0; i < f.size(); ++i) {
      x[model_.qAdr(k) + i] = f[i].value(t);
      x[model_.nq() + model_.vAdr(k) + i] = f[i].rate(t);
    }
  }
}

void Integrator::derivative(const State& x, State& dxdt, double t)
{
  const int nq = model_.nq();
  const double* xq = x.data();
  if (hasPrescribed_) {
    // the specified joints follow their functions whatever the integrator carries
    scratch_ = x;
    applyPrescribed(t, scratch_);
    xq = scratch_.data();
  }
  const double* xv = xq + nq;
  for (int k = 0; k < model_.nbody(); ++k)
    model::coordinateRates(model_.joint(k).type, xq + model_.qAdr(k), xv + model_.vAdr(k),
                           dxdt.data() + model_.qAdr(k));
  dynamics_.accelerations(t, xq, xv, dxdt.data() + nq);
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
      for (int k = 0; k < model_.nbody(); ++k)
        model::normalizeCoordinates(model_.joint(k).type, x.data() + model_.qAdr(k));
    if (hasPrescribed_) applyPrescribed(t, x);
    if (hook_) hook_(t, x);
  }
}

}  // namespace catena::dynamics
