#include "Catena_Simulation.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <algorithm>
#include <functional>
#include <sstream>
#include <stdexcept>

#include <Teuchos_DefaultComm.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Teuchos_XMLParameterListHelpers.hpp>
#include <Teuchos_YamlParameterListHelpers.hpp>

#include "Catena_Evaluator.hpp"
#include "Catena_Output.hpp"
#include "CutJoint_Parallel.hpp"
#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"
#include "Dynamics_LoopProjection.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_StatePartition.hpp"
#include "Results_Xdmf.hpp"
#include "Results_Reader.hpp"
#include "Results_Writer.hpp"

namespace catena {

struct Simulation::Impl {
  cutjoint::ParallelSession session;
  decks::Deck deck;
  SimulationOptions options;
  component::Evaluator ev;
  std::unique_ptr<dynamics::StatePartition> share;
  std::unique_ptr<dynamics::Integrator> integ;
  std::unique_ptr<dynamics::LoopProjector> projector;
  std::unique_ptr<dynamics::RecursiveDynamics> whole;  ///< every body's kinematics from the whole state
  std::unique_ptr<dynamics::MassMatrixDynamics> inverse;  ///< the joint reactions' Newton-Euler, on demand
  dynamics::ExternalLoads external;
  std::vector<double> x;  ///< this rank's share of [q; v]
  double t = 0.0;
  // results: rank 0 writes
  std::unique_ptr<results::ResultsWriter> writer;
  std::unique_ptr<component::RowWriter> rows;
  std::string resultsPath;
  long long rowsWritten = 0;
  double rowEnergy = 0.0;
  /// a restart's rows to copy into the next results file (rank 0): each
  /// series of the old file, its first `restartRows` rows
  std::map<std::string, results::ResultsReader::Series> restartSeries;
  long long restartRows = 0;

  Impl(decks::Deck d, Teuchos::RCP<const Teuchos::Comm<int>> comm, const SimulationOptions& o)
      : session(comm), deck(std::move(d)), options(o)
  {
    const model::Model& m = deck.model;
    validateSolverLists(deck);
    // the projection onto the loop constraints moves the whole state at once
    const bool projects = deck.constraints.project && !m.loopJoints().empty();
    ev = component::makeEvaluator(deck, options.method, session, options.distributeState && !projects);
    share = ev.distributed ? std::make_unique<dynamics::StatePartition>(m, ev.hybrid->ownedBodies())
                           : std::make_unique<dynamics::StatePartition>(m);
    std::function<double(double)> maxOverRanks;
    if (ev.distributed) maxOverRanks = [this](double v) { return session.max(v); };
    integ = std::make_unique<dynamics::Integrator>(m, *ev.dynamics, deck.integration, *share, maxOverRanks);
    if (projects) {
      projector = std::make_unique<dynamics::LoopProjector>(m);
      integ->setStepHook([this](double, std::vector<double>& xs) {
        projector->project(xs.data(), xs.data() + deck.model.nq(), deck.constraints.projectionTolerance);
      });
    }
    ev.dynamics->setExternalLoads(&external);
    whole = std::make_unique<dynamics::RecursiveDynamics>(m);
    x.resize(share->size());
    share->gather(deck.q0.data(), deck.v0.data(), x.data());
    rows = std::make_unique<component::RowWriter>(nullptr, component::Series{}, m, ev, *share, session);
  }

  /// Each rank's entries of a model-layout vector, zero elsewhere, summed
  /// over the ranks: the whole vector on every rank (exact: one term is not zero).
  void complete(std::vector<double>& modelLayout) const
  {
    if (ev.distributed) session.sum(modelLayout);
  }

  void wholeState(std::vector<double>& q, std::vector<double>& v) const
  {
    q.assign(deck.model.nq(), 0.0);
    v.assign(deck.model.nv(), 0.0);
    share->scatter(x.data(), q.data(), v.data());
    complete(q);
    complete(v);
  }
};

namespace {

std::string sizeError(const char* method, const char* what, std::size_t got, int want)
{
  return std::string("catena::Simulation::") + method + ": " + what + " has " + std::to_string(got) +
         " entries, the model " + std::to_string(want);
}

}  // namespace

Simulation::Simulation(const Teuchos::ParameterList& deck, Teuchos::RCP<const Teuchos::Comm<int>> comm,
                       const SimulationOptions& options, const std::string& source)
    : Simulation(decks::parseDeckList(deck, source), std::move(comm), options)
{
}

Simulation::Simulation(decks::Deck deck, Teuchos::RCP<const Teuchos::Comm<int>> comm, const SimulationOptions& options)
    : impl_(std::make_unique<Impl>(std::move(deck), std::move(comm), options))
{
}

Simulation::~Simulation() = default;

Teuchos::RCP<const Teuchos::ParameterList> Simulation::validParameters()
{
  auto valid = Teuchos::rcp(new Teuchos::ParameterList(decks::validDeckParameters()));
  cutjoint::TrilinosCutSolver::validParameters(valid->sublist("Linear Solver"), valid->sublist("Preconditioner"));
  return valid;
}

Teuchos::RCP<const Teuchos::ParameterList> Simulation::getValidParameters() const { return validParameters(); }

Teuchos::RCP<const Teuchos::ParameterList> Simulation::getParameterList() const
{
  const decks::Deck& d = impl_->deck;
  // the text says what it is: a deck from a ParameterList is kept as XML whatever its source's name
  const std::size_t first = d.text.find_first_not_of(" \t\r\n");
  const bool xml = first != std::string::npos && d.text[first] == '<';
  Teuchos::RCP<Teuchos::ParameterList> list =
      xml ? Teuchos::getParametersFromXmlString(d.text) : Teuchos::getParametersFromYamlString(d.text);
  decks::validateAndSetDefaults(*list, decks::validDeckParameters(), decks::DeckPath{d.file, "Catena"});
  return list;
}

const model::Model& Simulation::model() const { return impl_->deck.model; }
const decks::Deck& Simulation::deck() const { return impl_->deck; }
const Teuchos::RCP<const Teuchos::Comm<int>>& Simulation::comm() const { return impl_->session.comm(); }
int Simulation::rank() const { return impl_->session.rank(); }
int Simulation::size() const { return impl_->session.size(); }
std::string Simulation::description() const { return impl_->ev.description; }
const model::CutSet& Simulation::cuts() const
{
  if (!impl_->ev.cuts) impl_->ev.cuts = std::make_unique<model::CutSet>(model::CutSet::none(model()));
  return *impl_->ev.cuts;
}
bool Simulation::distributedState() const { return impl_->ev.distributed; }
const dynamics::StatePartition& Simulation::stateLayout() const { return *impl_->share; }

std::vector<int> Simulation::ownedCoordinates() const
{
  const model::Model& m = model();
  const dynamics::StatePartition& s = *impl_->share;
  std::vector<int> out(s.nq());
  for (std::size_t i = 0; i < s.bodies().size(); ++i) {
    const int k = s.bodies()[i];
    for (int j = 0; j < m.qNum(k); ++j) out[s.qAdr(static_cast<int>(i)) + j] = m.qAdr(k) + j;
  }
  return out;
}

std::vector<int> Simulation::ownedSpeeds() const
{
  const model::Model& m = model();
  const dynamics::StatePartition& s = *impl_->share;
  std::vector<int> out(s.nv());
  for (std::size_t i = 0; i < s.bodies().size(); ++i) {
    const int k = s.bodies()[i];
    for (int j = 0; j < m.vNum(k); ++j) out[s.vAdr(static_cast<int>(i)) - s.nq() + j] = m.vAdr(k) + j;
  }
  return out;
}

std::vector<double> Simulation::initialAccelerations()
{
  const decks::Deck& d = impl_->deck;
  const model::Model& m = d.model;
  std::vector<double> qdd(m.nv(), 0.0);
  impl_->ev.dynamics->accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data());
  if (impl_->ev.distributed) {
    // each rank has its share of qdd: rank 0 gathers them and tells everyone
    cutjoint::SharedInstant x{d.q0, d.v0, qdd, impl_->ev.dynamics->drivingForces(), impl_->ev.hybrid->cutLoads()};
    cutjoint::gatherShares(impl_->session, m, *impl_->ev.cuts, impl_->ev.hybrid->ownedBodies(),
                           impl_->ev.hybrid->ownedRowCuts(), x);
    qdd = x.qdd;
    impl_->session.broadcast(qdd);
  }
  std::vector<double> out;
  out.reserve(m.nv());
  for (const int k : m.deckOrder())
    for (int i = 0; i < m.vNum(k); ++i) out.push_back(qdd[m.vAdr(k) + i]);
  return out;
}

void Simulation::accelerations(double t, const std::vector<double>& q, const std::vector<double>& v,
                               std::vector<double>& qdd)
{
  const model::Model& m = model();
  if (q.size() != static_cast<std::size_t>(m.nq())) throw std::invalid_argument(sizeError("accelerations", "q", q.size(), m.nq()));
  if (v.size() != static_cast<std::size_t>(m.nv())) throw std::invalid_argument(sizeError("accelerations", "v", v.size(), m.nv()));
  qdd.resize(m.nv());
  impl_->ev.dynamics->accelerations(t, q.data(), v.data(), qdd.data());
}

std::vector<std::string> Simulation::droppedGammaRows()
{
  const component::Evaluator& ev = impl_->ev;
  // the out-of-plane rows of planar loops, never formed (Model_PlanarLoops.hpp)
  std::vector<std::string> out;
  for (const model::LoopJoint& l : impl_->deck.model.loopJoints()) {
    const int dropped = 6 - model::speedCount(l.joint.type) - l.rows;
    for (int i = 1; i <= dropped && l.planar(); ++i)
      out.push_back("'" + l.joint.name + "' out-of-plane row " + std::to_string(i) + " of " + std::to_string(dropped));
  }
  if (!ev.trilinos || !ev.cuts || !ev.cuts->hasLoops()) return out;
  if (ev.trilinos->gammaRows() == 0) (void)initialAccelerations();
  const std::vector<std::string> ranked = ev.trilinos->droppedRows();
  out.insert(out.end(), ranked.begin(), ranked.end());
  return out;
}

std::vector<double> Simulation::cutLoads()
{
  const component::Evaluator& ev = impl_->ev;
  if (!ev.hybrid) return {};
  if (!ev.distributed) return ev.hybrid->cutLoads();
  // each row from its owner, zero elsewhere, summed over the ranks
  std::vector<double> all(ev.cuts->rowCount(), 0.0);
  const std::vector<double>& mine = ev.hybrid->cutLoads();
  for (int c : ev.hybrid->ownedRowCuts()) {
    const model::CutJoint& cut = ev.cuts->cuts()[c];
    std::copy_n(mine.begin() + cut.rowAdr, cut.rows, all.begin() + cut.rowAdr);
  }
  impl_->complete(all);
  return all;
}

std::vector<double> Simulation::drivingForces()
{
  const std::vector<double>& mine = impl_->ev.dynamics->drivingForces();
  if (!impl_->ev.distributed) return mine;
  std::vector<double> share(impl_->share->nv()), all(model().nv(), 0.0);
  impl_->share->gatherSpeeds(mine.data(), share.data());
  impl_->share->scatterSpeeds(share.data(), all.data());
  impl_->complete(all);
  return all;
}

std::vector<Simulation::JointReaction> Simulation::jointReactions()
{
  Impl& d = *impl_;
  const model::Model& m = model();
  std::vector<double> q, v, qdd(m.nv(), 0.0);
  d.wholeState(q, v);
  d.ev.dynamics->accelerations(d.t, q.data(), v.data(), qdd.data());
  if (d.ev.distributed) {
    // each rank's share of qdd, summed: the whole of it on every rank
    std::vector<double> share(d.share->nv());
    d.share->gatherSpeeds(qdd.data(), share.data());
    std::fill(qdd.begin(), qdd.end(), 0.0);
    d.share->scatterSpeeds(share.data(), qdd.data());
    d.complete(qdd);
  }
  // the loop joints' constraint loads on their two bodies (the hybrid's chi^T
  // lambda on the child, about its mass center; minus it on the parent), each
  // from the rank that owns its rows
  std::vector<spatial::Vec6> extra;
  if (d.ev.hybrid && d.ev.cuts->hasLoops()) {
    const std::vector<model::CutJoint>& cuts = d.ev.cuts->cuts();
    std::vector<double> flat(6 * cuts.size(), 0.0);
    // (a cut's kinematics are formed only where its subchains are swept;
    // its rows' owner, the distal subchain's rank, has them)
    for (int c : d.ev.hybrid->ownedRowCuts())
      if (cuts[c].isLoop()) Eigen::Map<spatial::Vec6>(flat.data() + 6 * c) = d.ev.hybrid->cutLoad(c);
    if (d.session.size() > 1) d.session.sum(flat);
    const dynamics::BodyKinematics& kin = d.whole->kinematicsAt(q.data(), v.data());
    extra.assign(m.nbody(), spatial::Vec6::Zero());
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      if (!cuts[c].isLoop()) continue;
      const spatial::Vec6 F = Eigen::Map<const spatial::Vec6>(flat.data() + 6 * c);
      const int child = cuts[c].child, parent = cuts[c].parentBody;
      if (child >= 0) extra[child] += F;
      if (parent >= 0) {
        extra[parent].head<3>() -= F.head<3>() + (kin.com[child] - kin.com[parent]).cross(F.tail<3>());
        extra[parent].tail<3>() -= F.tail<3>();
      }
    }
  }
  if (!d.inverse) {
    d.inverse = std::make_unique<dynamics::MassMatrixDynamics>(m);
    d.inverse->setExternalLoads(&d.external);
  }
  std::vector<spatial::Vec6> loads;
  d.inverse->jointLoads(d.t, q.data(), v.data(), qdd.data(), extra.empty() ? nullptr : &extra, loads);
  std::vector<JointReaction> out(m.nbody());
  for (int k = 0; k < m.nbody(); ++k) out[k] = {loads[k].tail<3>(), loads[k].head<3>()};
  return out;
}

void Simulation::setWarningSink(std::function<void(const std::string&)> sink)
{
  if (impl_->ev.cutSolver) impl_->ev.cutSolver->setWarningSink(std::move(sink));
}

void Simulation::setBodyLoad(int body, const spatial::Vec3& force, const spatial::Vec3& torque)
{
  const model::Model& m = model();
  if (body < 0 || body >= m.nbody())
    throw std::out_of_range("catena::Simulation::setBodyLoad: no body " + std::to_string(body));
  if (!force.allFinite() || !torque.allFinite())
    throw std::invalid_argument("catena::Simulation::setBodyLoad: body '" + m.body(body).name + "': non-finite load");
  dynamics::ExternalLoads& e = impl_->external;
  if (e.body.empty()) e.body.assign(m.nbody(), spatial::Vec6::Zero());
  e.body[body] << torque, force;
}

void Simulation::setJointForce(int joint, const std::vector<double>& force)
{
  const model::Model& m = model();
  if (joint < 0 || joint >= m.nbody())
    throw std::out_of_range("catena::Simulation::setJointForce: no joint " + std::to_string(joint));
  if (force.size() != static_cast<std::size_t>(m.vNum(joint)))
    throw std::invalid_argument("catena::Simulation::setJointForce: joint '" + m.joint(joint).name + "' has " +
                                std::to_string(m.vNum(joint)) + " speeds, got " + std::to_string(force.size()) +
                                " forces");
  for (double f : force)
    if (!std::isfinite(f))
      throw std::invalid_argument("catena::Simulation::setJointForce: joint '" + m.joint(joint).name +
                                  "': non-finite force");
  dynamics::ExternalLoads& e = impl_->external;
  if (e.joint.empty()) e.joint.assign(m.nv(), 0.0);
  std::copy(force.begin(), force.end(), e.joint.begin() + m.vAdr(joint));
}

void Simulation::clearExternalLoads()
{
  impl_->external.body.clear();
  impl_->external.joint.clear();
}

const dynamics::ExternalLoads& Simulation::externalLoads() const { return impl_->external; }

double Simulation::time() const { return impl_->t; }
const std::vector<double>& Simulation::state() const { return impl_->x; }

void Simulation::setState(double t, const std::vector<double>& x)
{
  if (x.size() != impl_->x.size())
    throw std::invalid_argument("catena::Simulation::setState: the share has " + std::to_string(impl_->x.size()) +
                                " entries, got " + std::to_string(x.size()));
  if (!std::isfinite(t)) throw std::invalid_argument("catena::Simulation::setState: non-finite time");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument("catena::Simulation::setState: entry " + std::to_string(i) + " is not finite");
  impl_->t = t;
  impl_->x = x;
}

void Simulation::wholeState(std::vector<double>& q, std::vector<double>& v) const { impl_->wholeState(q, v); }

void Simulation::stateDerivative(double t, const std::vector<double>& x, std::vector<double>& dxdt)
{
  if (x.size() != impl_->x.size())
    throw std::invalid_argument("catena::Simulation::stateDerivative: the share has " +
                                std::to_string(impl_->x.size()) + " entries, got " + std::to_string(x.size()));
  dxdt.resize(x.size());
  impl_->integ->derivative(x, dxdt, t);
}

void Simulation::advance(double tEnd)
{
  if (!std::isfinite(tEnd)) throw std::invalid_argument("catena::Simulation::advance: the end time is not finite");
  if (!(tEnd >= impl_->t)) throw std::invalid_argument("catena::Simulation::advance: the end time is before time()");
  impl_->integ->advance(impl_->t, impl_->x, tEnd);
  // every rank says whether its share stayed finite, so all of them throw or none
  const bool finite = std::all_of(impl_->x.begin(), impl_->x.end(), [](double v) { return std::isfinite(v); });
  if (impl_->session.max(finite ? 0 : 1) != 0)
    throw std::runtime_error("catena::Simulation::advance: the state became non-finite by t = " +
                             std::to_string(impl_->t) + " s");
}

const dynamics::IntegratorStats& Simulation::integratorStats() const { return impl_->integ->stats(); }

dynamics::Energy Simulation::energy() const
{
  std::vector<double> q, v;
  impl_->wholeState(q, v);
  return dynamics::computeEnergy(model(), q.data(), impl_->whole->kinematicsAt(q.data(), v.data()));
}

std::vector<spatial::Vec3> Simulation::bodyPositions() const
{
  std::vector<double> q, v;
  impl_->wholeState(q, v);
  return impl_->whole->kinematicsAt(q.data(), v.data()).com;
}

void Simulation::openResults(const std::string& path, bool overwrite)
{
  // (the path, not rank 0's writer: every rank must throw alike, or the others wait in the broadcast)
  if (!impl_->resultsPath.empty())
    throw std::logic_error("catena::Simulation::openResults: a results file is open (" + impl_->resultsPath + ")");
  const decks::Deck& d = impl_->deck;
  results::ResultsWriter::Options wo;
  wo.path = path;
  wo.overwrite = overwrite;
  wo.flushInterval = d.output.flushInterval;
  std::string error;
  if (rank() == 0) {
    try {
      impl_->writer = std::make_unique<results::ResultsWriter>(wo, d.model, d.text, d.file);
    } catch (const std::exception& ex) {
      error = ex.what();
    }
  }
  error = impl_->session.broadcast(error);
  if (!error.empty()) throw std::runtime_error(error);
  // the dropped rows of Gamma are written with the series: found now if no solve has run yet
  const std::vector<std::string> dropped = droppedGammaRows();
  if (impl_->writer) {
    impl_->rows->setWriter(impl_->writer.get(), component::defineSeries(*impl_->writer, d.model, impl_->ev,
                                                                        d.output.poses ? &d.visualSize : nullptr));
    if (!dropped.empty())
      impl_->writer->writeLabels("cuts/dropped_rows", dropped,
                                 "rows of Gamma dropped as repeating the constraints of the kept ones: a planar "
                                 "loop's rows out of its plane, never formed ('out-of-plane row i of k'; their loads "
                                 "are zero), then those the solver drops by rank tests ('row r of R' of the cut's "
                                 "rows in /cuts/loads; with Direct the loads are the minimum-norm ones over each "
                                 "cut's rows, with a Belos solver the dropped rows' are zero)");
  }
  impl_->resultsPath = path;
  impl_->rowsWritten = impl_->restartRows;
  if (impl_->writer && impl_->restartRows > 0) {
    // a restart: the rows up to the restart row first, as they were
    results::ResultsWriter& w = *impl_->writer;
    const std::vector<std::string> paths = w.seriesPaths();
    for (long long r = 0; r < impl_->restartRows; ++r) {
      w.beginRow();
      for (std::size_t id = 0; id < paths.size(); ++id) {
        const auto old = impl_->restartSeries.find(paths[id]);
        if (old != impl_->restartSeries.end() && old->second.width == w.seriesWidth(static_cast<int>(id)))
          w.set(static_cast<int>(id), old->second.values.data() + r * old->second.width);
      }
      w.endRow();
    }
  }
  impl_->restartSeries.clear();
  impl_->restartRows = 0;
}

long long Simulation::restartFrom(const std::string& path, double fromTime)
{
  Impl& d = *impl_;
  const model::Model& m = model();
  // rank 0 reads: [row, t, steps, rejected, evaluations, last step, q (nq), v (nv)], or an error
  std::vector<double> packet(6 + m.nq() + m.nv(), 0.0);
  std::string error;
  if (rank() == 0) {
    try {
      const results::ResultsReader old(path);
      if (old.readString("model/deck.xml") != d.deck.text)
        throw std::runtime_error("results file '" + path + "' was written by another deck than '" + d.deck.file +
                                 "' (its /model/deck.xml differs)");
      const long long rows = old.rowsWritten();
      if (rows < 1) throw std::runtime_error("results file '" + path + "' holds no complete row to restart from");
      const results::ResultsReader::Series time = old.readSeries("time");
      long long row = rows - 1;
      if (!std::isnan(fromTime)) {
        row = -1;
        for (long long r = 0; r < rows; ++r)
          if (std::abs(time.at(r) - fromTime) <= 1e-9 * std::max(1.0, std::abs(fromTime))) row = r;
        if (row < 0)
          throw std::runtime_error("results file '" + path + "' has no complete row at t = " + std::to_string(fromTime) +
                                   " s (its rows run from " + std::to_string(time.at(0)) + " to " +
                                   std::to_string(time.at(rows - 1)) + " s)");
      }
      const results::ResultsReader::Series q = old.readSeries("q"), v = old.readSeries("v");
      if (q.width != m.nq() || v.width != m.nv())
        throw std::runtime_error("results file '" + path + "': q and v do not have this model's sizes");
      auto stat = [&](const char* name) { return old.exists(name) ? old.readSeries(name).at(row) : 0.0; };
      packet[0] = static_cast<double>(row);
      packet[1] = time.at(row);
      packet[2] = stat("stats/steps");
      packet[3] = stat("stats/rejected_steps");
      packet[4] = stat("stats/evaluations");
      packet[5] = stat("stats/step_size");
      std::copy_n(q.values.begin() + row * m.nq(), m.nq(), packet.begin() + 6);
      std::copy_n(v.values.begin() + row * m.nv(), m.nv(), packet.begin() + 6 + m.nq());
      d.restartSeries.clear();
      for (const std::string& name : old.listSeries()) {
        results::ResultsReader::Series series;
        try {
          series = old.readSeries(name);
        } catch (const std::exception&) {
          continue;  // not a series of numbers (the column labels, written anew by openResults())
        }
        series.values.resize(static_cast<std::size_t>((row + 1) * series.width));
        series.rows = row + 1;
        d.restartSeries.emplace(name, std::move(series));
      }
    } catch (const std::exception& e) {
      error = e.what();
      d.restartSeries.clear();
    }
  }
  error = d.session.broadcast(error);
  if (!error.empty()) throw std::runtime_error(error);
  d.session.broadcast(packet);
  const std::vector<double> q(packet.begin() + 6, packet.begin() + 6 + m.nq()),
      v(packet.begin() + 6 + m.nq(), packet.end());
  std::vector<double> x(d.share->size());
  d.share->gather(q.data(), v.data(), x.data());
  setState(packet[1], x);
  dynamics::IntegratorStats stats;
  stats.steps = static_cast<std::int64_t>(packet[2]);
  stats.rejected = static_cast<std::int64_t>(packet[3]);
  stats.evaluations = static_cast<std::int64_t>(packet[4]);
  stats.lastStep = packet[5];
  d.integ->restore(stats);
  d.restartRows = static_cast<long long>(packet[0]) + 1;
  return d.restartRows - 1;
}

bool Simulation::writeRow(double wallSeconds)
{
  if (impl_->resultsPath.empty()) throw std::logic_error("catena::Simulation::writeRow: no results file is open");
  const bool finite = impl_->rows->write(impl_->t, impl_->x, impl_->integ->stats(), wallSeconds, impl_->rowEnergy);
  ++impl_->rowsWritten;
  return finite;
}

double Simulation::lastRowEnergy() const { return impl_->rowEnergy; }

void Simulation::closeResults(const std::string& status)
{
  if (impl_->writer) {
    impl_->writer->close(status);
    // the XDMF file beside it, for the rows it holds; a run that stopped
    // early keeps its results even where this fails
    if (impl_->deck.output.poses && impl_->writer->rowsFlushed() > 0) {
      try {
        results::writeXdmf(impl_->writer->path());
      } catch (const std::exception&) {
        if (status == "complete") {
          impl_->rows->setWriter(nullptr, component::Series{});
          impl_->writer.reset();
          impl_->resultsPath.clear();
          throw;
        }
      }
    }
  }
  impl_->rows->setWriter(nullptr, component::Series{});
  impl_->writer.reset();
  impl_->resultsPath.clear();
}

long long Simulation::rowsWritten() const { return impl_->rowsWritten; }
std::string Simulation::resultsPath() const { return impl_->resultsPath; }

std::string Simulation::solverSummary() const
{
  const cutjoint::TrilinosCutSolver* s = impl_->ev.trilinos;
  if (!s || s->stats().solves == 0) return "";
  const cutjoint::SolveStats& ss = s->stats();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%lld solves, %.2f iterations per solve, residual <= %.2g", ss.solves,
                double(ss.totalIterations) / double(ss.solves), ss.maxResidual);
  return buf;
}

void validateSolverLists(const decks::Deck& deck)
{
  try {
    cutjoint::TrilinosCutSolver::validate(*deck.linearSolver, *deck.preconditioner);
  } catch (const std::invalid_argument& e) {
    throw decks::DeckError(deck.file + ": Catena/" + e.what());
  }
}

decks::Deck readDeckFile(const std::string& file, const Teuchos::RCP<const Teuchos::Comm<int>>& comm)
{
  const cutjoint::ParallelSession session(comm);
  decks::Deck deck;
  if (session.size() == 1) {
    deck = decks::readDeck(file);
  } else {
    // rank 0 reads, every rank parses the same text: the same model, the same errors
    std::string text, error;
    if (session.rank() == 0) {
      try {
        text = decks::readDeckText(file);
      } catch (const decks::DeckError& e) {
        error = e.what();
      }
    }
    error = session.broadcast(error);
    if (!error.empty()) throw decks::DeckError(error);
    deck = decks::parseDeck(session.broadcast(text), file);
  }
  validateSolverLists(deck);
  return deck;
}

}  // namespace catena
