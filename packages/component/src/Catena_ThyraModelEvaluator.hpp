#pragma once
/// \file Catena_ThyraModelEvaluator.hpp
/// catena::Simulation as a Thyra::ModelEvaluator, so that Trilinos' time
/// integrators (Rythmos, Tempus) and analysis tools can drive it: the
/// explicit ODE dx/dt = f(x, t; p) of the state x = [q; v], with generalized
/// joint forces as the parameters p and the energies and chosen bodies'
/// positions as the responses g. Each rank's entries of x are its share of
/// the state (Simulation::stateLayout()), on a Tpetra vector space; nothing
/// is copied between ranks beyond what Simulation::stateDerivative does.
/// docs/library.md, "Thyra model evaluator", has the layout.
///
/// Thyra and Tpetra stay behind this header: Catena_Simulation.hpp does not
/// include it, and a program that does not use Thyra need not link it.
#include <string>
#include <vector>

#include <Teuchos_Array.hpp>
#include <Teuchos_RCP.hpp>
#include <Thyra_ModelEvaluatorBase.hpp>
#include <Thyra_StateFuncModelEvaluatorBase.hpp>
#include <Thyra_VectorBase.hpp>
#include <Tpetra_Map_fwd.hpp>

#include "Catena_Simulation.hpp"

namespace catena::thyra {

/// x(t) = this rank's share of [q; v]; f(x, t; p) = dx/dt
/// (Simulation::stateDerivative). Explicit: in-args x, t and p(0), out-args
/// f and g(j); no x_dot and no W (an explicit integrator needs neither).
///
/// p(0), "joint forces": generalized forces along this rank's speeds (the v
/// part of its share, in its order), added to the joints' own loads through
/// Simulation::setJointForce before f or g is evaluated. The evaluator owns
/// the Simulation's joint forces while it is used: each evaluation makes
/// them what p(0) says (its nominal value where p(0) is not given: the
/// Simulation's joint forces at construction). Body loads are left alone.
///
/// g(0), "energy": [kinetic, potential, total] [J] (Simulation::energy()),
/// the same on every rank (a locally replicated space). g(1), "body
/// positions": the world position (x, y, z) [m] of each chosen body's mass
/// center, bodies in the order given (Simulation::bodyPositions()); only
/// where bodies were chosen (Ng() is 1 otherwise). Both are functions of
/// (t, x): an evaluation of g first moves the Simulation there
/// (Simulation::setState(t, x)), so its state and time are the last x and t
/// a response was asked at.
///
/// Every evaluation is collective over the Simulation's communicator: all
/// ranks ask for the same out-args.
class ModelEvaluator : public Thyra::StateFuncModelEvaluatorBase<double> {
public:
  using Map = Tpetra::Map<>;

  static constexpr int kJointForces = 0;    ///< p(0)
  static constexpr int kEnergy = 0;         ///< g(0)
  static constexpr int kBodyPositions = 1;  ///< g(1), where bodies are chosen

  /// \param simulation shared with the caller, who may go on using it (its
  ///   state and time change when g is evaluated; see the class comment)
  /// \param bodies model body indices whose positions g(1) holds (none: no g(1))
  /// \throws std::invalid_argument for a null simulation, a body index out of
  ///   range, or a Simulation on several ranks that keeps the whole state on
  ///   every rank (!distributedState()): every rank's entries would then be
  ///   the whole state, and Thyra's reductions (norms, dot products, the
  ///   integrators' error norms) would count each entry once per rank.
  ///   Construct that Simulation with SimulationOptions::distributeState, or
  ///   on one rank.
  explicit ModelEvaluator(Teuchos::RCP<Simulation> simulation, std::vector<int> bodies = {});
  ~ModelEvaluator() override;

  const Teuchos::RCP<Simulation>& simulation() const { return simulation_; }
  const std::vector<int>& bodies() const { return bodies_; }
  /// x's and f's map: contiguous, this rank's share of the state
  /// (stateLayout().size() entries) after the lower ranks' shares.
  const Teuchos::RCP<const Map>& stateMap() const { return stateMap_; }
  /// p(0)'s map: contiguous, stateLayout().nv() entries per rank.
  const Teuchos::RCP<const Map>& speedMap() const { return speedMap_; }

  // --- Thyra::ModelEvaluator ---------------------------------------------
  Teuchos::RCP<const Thyra::VectorSpaceBase<double>> get_x_space() const override;
  Teuchos::RCP<const Thyra::VectorSpaceBase<double>> get_f_space() const override;
  Teuchos::RCP<const Thyra::VectorSpaceBase<double>> get_p_space(int l) const override;
  /// {"joint forces"}: one name for the whole of p(0).
  Teuchos::RCP<const Teuchos::Array<std::string>> get_p_names(int l) const override;
  Teuchos::RCP<const Thyra::VectorSpaceBase<double>> get_g_space(int j) const override;
  /// One name per entry: "kinetic energy", "potential energy", "total
  /// energy"; "<body> x", "<body> y", "<body> z" for each chosen body.
  Teuchos::ArrayView<const std::string> get_g_names(int j) const override;
  /// x: the Simulation's state at construction, t: its time, p(0): its
  /// joint forces then (zero unless set).
  Thyra::ModelEvaluatorBase::InArgs<double> getNominalValues() const override;
  Thyra::ModelEvaluatorBase::InArgs<double> createInArgs() const override;
  /// "catena::thyra::ModelEvaluator: <Simulation::description()>"
  std::string description() const override;

private:
  Thyra::ModelEvaluatorBase::OutArgs<double> createOutArgsImpl() const override;
  /// x null: at the Simulation's own time and state (t is then not read).
  void evalModelImpl(const Thyra::ModelEvaluatorBase::InArgs<double>& inArgs,
                     const Thyra::ModelEvaluatorBase::OutArgs<double>& outArgs) const override;
  /// Makes the Simulation's joint forces those of p (the nominal ones where
  /// null). Collective where several ranks: one reduction of a flag, and,
  /// where any rank's entries changed, one of the nv forces, which every
  /// rank then sets for every joint (a cut joint's force is read on both of
  /// its ranks).
  void applyJointForces(const Teuchos::RCP<const Thyra::VectorBase<double>>& p) const;

  Teuchos::RCP<Simulation> simulation_;
  std::vector<int> bodies_;
  Teuchos::RCP<const Map> stateMap_, speedMap_, energyMap_, positionMap_;
  Teuchos::RCP<const Thyra::VectorSpaceBase<double>> xSpace_, pSpace_, energySpace_, positionSpace_;
  Teuchos::Array<std::string> energyNames_, positionNames_;
  Teuchos::RCP<const Teuchos::Array<std::string>> pNames_;
  Thyra::ModelEvaluatorBase::InArgs<double> prototypeInArgs_, nominalValues_;
  Thyra::ModelEvaluatorBase::OutArgs<double> prototypeOutArgs_;
  /// the nominal p(0) (this rank's speeds), and scratch of the evaluations
  std::vector<double> nominalForces_;
  mutable std::vector<double> x_, dxdt_, forces_, current_, modelForces_, summed_;
};

/// Thyra's customary nonmember constructor.
Teuchos::RCP<ModelEvaluator> modelEvaluator(Teuchos::RCP<Simulation> simulation, std::vector<int> bodies = {});

/// This rank's entries of a Thyra SPMD vector (one of the spaces above:
/// the share of x, of p(0), or a whole response).
std::vector<double> localValues(const Thyra::VectorBase<double>& v);
/// Writes values (this rank's entries, as many as it holds) into v.
void setLocalValues(const std::vector<double>& values, Thyra::VectorBase<double>& v);

}  // namespace catena::thyra
