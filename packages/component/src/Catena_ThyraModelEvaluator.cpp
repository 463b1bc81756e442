#include "Catena_ThyraModelEvaluator.hpp"

#include <stdexcept>
#include <utility>

#include <Teuchos_CommHelpers.hpp>
#include <Teuchos_OrdinalTraits.hpp>
#include <Thyra_SpmdVectorBase.hpp>
#include <Thyra_TpetraThyraWrappers.hpp>
#include <Tpetra_Map.hpp>

#include "Dynamics_StatePartition.hpp"

namespace catena::thyra {

namespace {

using MEB = Thyra::ModelEvaluatorBase;
using Map = ModelEvaluator::Map;

/// A contiguous map with `local` entries on this rank, after the lower ranks'.
Teuchos::RCP<const Map> contiguousMap(std::size_t local, const Teuchos::RCP<const Teuchos::Comm<int>>& comm)
{
  return Teuchos::rcp(new Map(Teuchos::OrdinalTraits<Tpetra::global_size_t>::invalid(), local, 0, comm));
}

/// `n` entries held whole on every rank.
Teuchos::RCP<const Map> replicatedMap(std::size_t n, const Teuchos::RCP<const Teuchos::Comm<int>>& comm)
{
  return Teuchos::rcp(new Map(static_cast<Tpetra::global_size_t>(n), 0, comm, Tpetra::LocallyReplicated));
}

/// A new member of `space` holding `values` (this rank's entries).
Teuchos::RCP<Thyra::VectorBase<double>> vectorOf(const Teuchos::RCP<const Thyra::VectorSpaceBase<double>>& space,
                                                 const std::vector<double>& values)
{
  Teuchos::RCP<Thyra::VectorBase<double>> v = Thyra::createMember(space);
  setLocalValues(values, *v);
  return v;
}

const Thyra::SpmdVectorBase<double>& spmd(const Thyra::VectorBase<double>& v)
{
  const auto* s = dynamic_cast<const Thyra::SpmdVectorBase<double>*>(&v);
  if (!s)
    throw std::invalid_argument("catena::thyra: a vector that is not an SPMD vector (" + v.description() +
                                "): use the evaluator's spaces");
  return *s;
}

/// v's entries on this rank into out (resized).
void copyLocal(const Thyra::VectorBase<double>& v, std::vector<double>& out)
{
  const RTOpPack::ConstSubVectorView<double> sv = spmd(v).getLocalSubVector();
  out.resize(static_cast<std::size_t>(sv.subDim()));
  for (Teuchos_Ordinal i = 0; i < sv.subDim(); ++i) out[static_cast<std::size_t>(i)] = sv[i];
}

void checkLocalSize(const char* what, std::size_t got, std::size_t expected)
{
  if (got != expected)
    throw std::invalid_argument(std::string("catena::thyra::ModelEvaluator: ") + what + " has " +
                                std::to_string(got) + " entries on this rank, expected " +
                                std::to_string(expected) + " (a vector of another space?)");
}

}  // namespace

std::vector<double> localValues(const Thyra::VectorBase<double>& v)
{
  std::vector<double> out;
  copyLocal(v, out);
  return out;
}

void setLocalValues(const std::vector<double>& values, Thyra::VectorBase<double>& v)
{
  auto* s = dynamic_cast<Thyra::SpmdVectorBase<double>*>(&v);
  if (!s)
    throw std::invalid_argument("catena::thyra: a vector that is not an SPMD vector (" + v.description() +
                                "): use the evaluator's spaces");
  const RTOpPack::SubVectorView<double> sv = s->getNonconstLocalSubVector();
  checkLocalSize("a vector", static_cast<std::size_t>(sv.subDim()), values.size());
  for (Teuchos_Ordinal i = 0; i < sv.subDim(); ++i) sv[i] = values[static_cast<std::size_t>(i)];
}

ModelEvaluator::ModelEvaluator(Teuchos::RCP<Simulation> simulation, std::vector<int> bodies)
    : simulation_(std::move(simulation)), bodies_(std::move(bodies))
{
  if (simulation_.is_null()) throw std::invalid_argument("catena::thyra::ModelEvaluator: null Simulation");
  Simulation& sim = *simulation_;
  if (sim.size() > 1 && !sim.distributedState())
    throw std::invalid_argument(
        "catena::thyra::ModelEvaluator: the Simulation keeps the whole state on each of its " +
        std::to_string(sim.size()) +
        " ranks (state not distributed): a Thyra vector space over those ranks would hold every entry once per "
        "rank, and its norms and dot products would count each that many times. Build the Simulation with "
        "SimulationOptions::distributeState (and a deck that does not project onto loop constraints), or on one "
        "rank.");
  const model::Model& m = sim.model();
  for (int k : bodies_)
    if (k < 0 || k >= m.nbody())
      throw std::invalid_argument("catena::thyra::ModelEvaluator: body index " + std::to_string(k) +
                                  " out of range (the model has " + std::to_string(m.nbody()) + " bodies)");

  const dynamics::StatePartition& layout = sim.stateLayout();
  const Teuchos::RCP<const Teuchos::Comm<int>>& comm = sim.comm();
  stateMap_ = contiguousMap(static_cast<std::size_t>(layout.size()), comm);
  speedMap_ = contiguousMap(static_cast<std::size_t>(layout.nv()), comm);
  energyMap_ = replicatedMap(3, comm);
  xSpace_ = Thyra::createVectorSpace<double>(stateMap_);
  pSpace_ = Thyra::createVectorSpace<double>(speedMap_);
  energySpace_ = Thyra::createVectorSpace<double>(energyMap_);
  if (!bodies_.empty()) {
    positionMap_ = replicatedMap(3 * bodies_.size(), comm);
    positionSpace_ = Thyra::createVectorSpace<double>(positionMap_);
  }

  pNames_ = Teuchos::rcp(new Teuchos::Array<std::string>(1, "joint forces"));
  energyNames_ = {"kinetic energy", "potential energy", "total energy"};
  for (int k : bodies_)
    for (const char* axis : {" x", " y", " z"}) positionNames_.push_back(m.body(k).name + axis);

  // the nominal p: the joint forces the Simulation holds now, on this rank's speeds
  const std::vector<double>& held = sim.externalLoads().joint;
  nominalForces_.assign(static_cast<std::size_t>(layout.nv()), 0.0);
  if (!held.empty()) layout.gatherSpeeds(held.data(), nominalForces_.data());

  MEB::InArgsSetup<double> inArgs;
  inArgs.setModelEvalDescription(description());
  inArgs.set_Np(1);
  inArgs.setSupports(MEB::IN_ARG_x);
  inArgs.setSupports(MEB::IN_ARG_t);
  prototypeInArgs_ = inArgs;

  MEB::OutArgsSetup<double> outArgs;
  outArgs.setModelEvalDescription(description());
  outArgs.set_Np_Ng(1, bodies_.empty() ? 1 : 2);
  outArgs.setSupports(MEB::OUT_ARG_f);
  prototypeOutArgs_ = outArgs;

  nominalValues_ = prototypeInArgs_;
  nominalValues_.set_x(vectorOf(xSpace_, sim.state()));
  nominalValues_.set_t(sim.time());
  nominalValues_.set_p(kJointForces, vectorOf(pSpace_, nominalForces_));
}

ModelEvaluator::~ModelEvaluator() = default;

Teuchos::RCP<const Thyra::VectorSpaceBase<double>> ModelEvaluator::get_x_space() const { return xSpace_; }

Teuchos::RCP<const Thyra::VectorSpaceBase<double>> ModelEvaluator::get_f_space() const { return xSpace_; }

Teuchos::RCP<const Thyra::VectorSpaceBase<double>> ModelEvaluator::get_p_space(int l) const
{
  if (l != kJointForces)
    throw std::out_of_range("catena::thyra::ModelEvaluator: parameter index " + std::to_string(l) +
                            " (there is one parameter vector, 0: joint forces)");
  return pSpace_;
}

Teuchos::RCP<const Teuchos::Array<std::string>> ModelEvaluator::get_p_names(int l) const
{
  get_p_space(l);  // checks l
  return pNames_;
}

Teuchos::RCP<const Thyra::VectorSpaceBase<double>> ModelEvaluator::get_g_space(int j) const
{
  if (j == kEnergy) return energySpace_;
  if (j == kBodyPositions && !bodies_.empty()) return positionSpace_;
  throw std::out_of_range("catena::thyra::ModelEvaluator: response index " + std::to_string(j) + " (there are " +
                          std::to_string(bodies_.empty() ? 1 : 2) + ": 0 energy" +
                          (bodies_.empty() ? std::string(")") : std::string(", 1 body positions)")));
}

Teuchos::ArrayView<const std::string> ModelEvaluator::get_g_names(int j) const
{
  get_g_space(j);  // checks j
  return j == kEnergy ? energyNames_() : positionNames_();
}

Thyra::ModelEvaluatorBase::InArgs<double> ModelEvaluator::getNominalValues() const { return nominalValues_; }

Thyra::ModelEvaluatorBase::InArgs<double> ModelEvaluator::createInArgs() const { return prototypeInArgs_; }

Thyra::ModelEvaluatorBase::OutArgs<double> ModelEvaluator::createOutArgsImpl() const { return prototypeOutArgs_; }

std::string ModelEvaluator::description() const
{
  return "catena::thyra::ModelEvaluator: " + simulation_->description();
}

void ModelEvaluator::applyJointForces(const Teuchos::RCP<const Thyra::VectorBase<double>>& p) const
{
  Simulation& sim = *simulation_;
  const model::Model& m = sim.model();
  const dynamics::StatePartition& layout = sim.stateLayout();
  const std::size_t nv = static_cast<std::size_t>(layout.nv());
  if (p.is_null()) {
    forces_ = nominalForces_;
  } else {
    copyLocal(*p, forces_);
    checkLocalSize("p(0), joint forces", forces_.size(), nv);
  }
  // what the Simulation holds on this rank's speeds
  const std::vector<double>& held = sim.externalLoads().joint;
  current_.assign(nv, 0.0);
  if (!held.empty()) layout.gatherSpeeds(held.data(), current_.data());
  int changed = forces_ == current_ ? 0 : 1;
  const bool several = sim.size() > 1;
  if (several) {
    int any = 0;
    Teuchos::reduceAll<int, int>(*sim.comm(), Teuchos::REDUCE_MAX, changed, Teuchos::outArg(any));
    changed = any;
  }
  if (!changed) return;

  // every rank's forces on every rank: the shares partition the speeds
  modelForces_.assign(static_cast<std::size_t>(m.nv()), 0.0);
  layout.scatterSpeeds(forces_.data(), modelForces_.data());
  if (several) {
    summed_.assign(modelForces_.size(), 0.0);
    Teuchos::reduceAll<int, double>(*sim.comm(), Teuchos::REDUCE_SUM, static_cast<int>(modelForces_.size()),
                                    modelForces_.data(), summed_.data());
    modelForces_.swap(summed_);
  }
  std::vector<double> joint;
  for (int k = 0; k < m.nbody(); ++k) {
    const int adr = m.vAdr(k), n = m.vNum(k);
    if (n == 0) continue;
    const std::vector<double>& now = sim.externalLoads().joint;
    bool same = true;
    for (int i = adr; i < adr + n && same; ++i)
      same = modelForces_[static_cast<std::size_t>(i)] == (now.empty() ? 0.0 : now[static_cast<std::size_t>(i)]);
    if (same) continue;
    joint.assign(modelForces_.begin() + adr, modelForces_.begin() + adr + n);
    sim.setJointForce(k, joint);
  }
}

void ModelEvaluator::evalModelImpl(const Thyra::ModelEvaluatorBase::InArgs<double>& inArgs,
                                   const Thyra::ModelEvaluatorBase::OutArgs<double>& outArgs) const
{
  Simulation& sim = *simulation_;
  const std::size_t n = static_cast<std::size_t>(sim.stateLayout().size());
  const Teuchos::RCP<const Thyra::VectorBase<double>> x = inArgs.get_x();
  const bool atOwnState = x.is_null();
  const double t = atOwnState ? sim.time() : inArgs.get_t();
  if (atOwnState) {
    x_ = sim.state();
  } else {
    copyLocal(*x, x_);
    checkLocalSize("x", x_.size(), n);
  }
  applyJointForces(inArgs.get_p(kJointForces));

  const Teuchos::RCP<Thyra::VectorBase<double>> f = outArgs.get_f();
  if (!f.is_null()) {
    dxdt_.assign(n, 0.0);
    sim.stateDerivative(t, x_, dxdt_);
    setLocalValues(dxdt_, *f);
  }

  const Teuchos::RCP<Thyra::VectorBase<double>> energy = outArgs.get_g(kEnergy);
  const Teuchos::RCP<Thyra::VectorBase<double>> positions =
      bodies_.empty() ? Teuchos::null : outArgs.get_g(kBodyPositions);
  if (energy.is_null() && positions.is_null()) return;
  if (!atOwnState) sim.setState(t, x_);
  if (!energy.is_null()) {
    const dynamics::Energy e = sim.energy();
    setLocalValues({e.kinetic, e.potential, e.total()}, *energy);
  }
  if (!positions.is_null()) {
    const std::vector<spatial::Vec3> all = sim.bodyPositions();
    std::vector<double> out;
    out.reserve(3 * bodies_.size());
    for (int k : bodies_)
      for (int c = 0; c < 3; ++c) out.push_back(all[static_cast<std::size_t>(k)](c));
    setLocalValues(out, *positions);
  }
}

Teuchos::RCP<ModelEvaluator> modelEvaluator(Teuchos::RCP<Simulation> simulation, std::vector<int> bodies)
{
  return Teuchos::rcp(new ModelEvaluator(std::move(simulation), std::move(bodies)));
}

}  // namespace catena::thyra
