#include "Dynamics_Hybrid.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "Dynamics_HybridHandles.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_RelativePoses.hpp"
#include "Dynamics_Triangularize.hpp"
#include "Spatial_Assert.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::dynamics {

namespace {

std::vector<int> ownedOrAll(const CutSet& cuts, std::optional<std::vector<int>> owned)
{
  if (owned) return std::move(*owned);
  std::vector<int> all(cuts.subchains().size());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

HybridPlanOptions planOptions(const HybridExchange* exchange, const HybridOptions& options)
{
  HybridPlanOptions o;
  o.pointToPoint = exchange && exchange->pointToPoint();
  o.distributedState = o.pointToPoint && options.distributedState;
  o.prefix = o.pointToPoint && exchange->parallelPrefix();
  o.alwaysRelativePoses = options.alwaysRelativePoses;
  return o;
}

const std::vector<int>& ownersOf(const HybridExchange* exchange)
{
  static const std::vector<int> none;
  return exchange ? exchange->ownerOfSubchain() : none;
}

}  // namespace

HybridDynamics::HybridDynamics(const Model& m, const CutSet& cuts, CutSystemSolver& solver,
                               std::optional<std::vector<int>> owned, std::shared_ptr<HybridExchange> exchange,
                               HybridOptions options)
    : model_(m), cuts_(cuts), solver_(solver), exchange_(std::move(exchange)),
      plan_(planHybrid(m, cuts_, ownedOrAll(cuts_, std::move(owned)), ownersOf(exchange_.get()),
                       planOptions(exchange_.get(), options))),
      kin_(m.nbody()), loads_(m.nbody(), m.nv()), rel_(m.nbody()), cutKin_(cuts.cuts().size()),
      lambda_(cuts.rowCount(), 0.0), drive_(m.nv(), 0.0)
{
  const int ns = static_cast<int>(cuts_.subchains().size()), nc = static_cast<int>(cuts_.cuts().size());
  for (int parent : plan_.pathStateParents) pathStates_.emplace_back(m, parent);
  if (plan_.prefix) {
    partial_.assign(static_cast<std::size_t>(nc) * kBaseStateSize, 0.0);
    nextPartial_ = partial_;
    prefixKin_ = BodyKinematics(m.nbody());
  }
  remoteDistal_.resize(ns);
  for (int s = 0; s < ns; ++s)
    for (const HybridPlan::RemoteDistal& r : plan_.remoteDistal[s])
      remoteDistal_[s].push_back({r.cut, BodyPathState(m, r.parentBody, r.from), {}});
  if (plan_.distributed) {
    ghostQ_.assign(m.nq(), 0.0);
    ghostV_.assign(m.nv(), 0.0);
  }
  for (BodyKinematics* kin : {&kin_, &rel_})
    for (int k = 0; k < m.nbody(); ++k) {
      kin->R[k].setIdentity();
      kin->o[k].setZero();
      kin->com[k].setZero();
      kin->V[k].setZero();
    }
  shares_.assign(nc, CutShares{Vec6::Zero(), Vec6::Zero()});
  for (int k = 0; k < m.nbody(); ++k) {
    hasPrescribed_ = hasPrescribed_ || m.isPrescribed(k);
    if (!m.jointLoads()[k].table.empty()) tabulated_.push_back(k);
  }
  for (int s = 0; s < ns; ++s) data_.emplace_back(m, cuts_.subchains()[s]);
  speedOf_.assign(ns, {});
  contiguous_.assign(ns, 1);
  for (int s = 0; s < ns; ++s) {
    const SubchainData& d = data_[s];
    for (int j = d.floatingBase ? 1 : 0; j < d.nbody; ++j)
      for (int i = 0; i < d.vNum[j]; ++i) speedOf_[s].push_back(m.vAdr(d.body[j]) + i);
    for (std::size_t i = 1; i < speedOf_[s].size(); ++i)
      contiguous_[s] = contiguous_[s] && speedOf_[s][i] == speedOf_[s][i - 1] + 1;
  }
  handles_.resize(ns);
  // a subchain swept in its base's frame forms its handles' inertia half
  // before its cuts' geometry is known: its handles carry all six columns
  for (int s = 0; s < ns; ++s) handles_[s] = layOutHandles(m, cuts_, s, data_[s], !plan_.relativePoses[s]);
}


HybridDynamics::~HybridDynamics() = default;

Vec6 HybridDynamics::cutLoad(int c) const
{
  const CutKinematics& ck = cutKin_[c];
  const int adr = cuts_.cuts()[c].rowAdr;
  Vec6 F = Vec6::Zero();
  for (int r = 0; r < ck.rows; ++r) F += ck.chi.row(r).transpose() * lambda_[adr + r];
  return F;
}

int HybridDynamics::relativePoseSubchains() const
{
  return static_cast<int>(std::count(plan_.relativePoses.begin(), plan_.relativePoses.end(), 1));
}

const BodyKinematics& HybridDynamics::kinematics() const
{
  if (!kinComplete_) {
    // proximal subchains first: the others' bases' motion comes from there
    for (std::size_t s = 0; s < data_.size(); ++s)
      if (plan_.relativePoses[s])
        baseFrameToWorld(data_[s], rel_, kin_.R[data_[s].body[0]], kin_.com[data_[s].body[0]], kin_);
      else if (!(plan_.need[s] & HybridPlan::kNeedAll) && !(plan_.need[s] & HybridPlan::kNeedPoses))
        computeKinematics(model_, lastQ_.data(), lastV_.data(), data_[s], kin_, kFormPoses | kTwists);
    kinComplete_ = true;
  }
  return kin_;
}

double HybridDynamics::positionViolation() const
{
  double worst = 0.0;
  for (int c : plan_.touchingCuts)
    if (cuts_.cuts()[c].isLoop()) worst = std::max(worst, cutKin_[c].positionError.norm());
  return worst;
}

double HybridDynamics::velocityViolation() const
{
  double worst = 0.0;
  for (int c : plan_.touchingCuts)
    if (cuts_.cuts()[c].isLoop()) worst = std::max(worst, cutKin_[c].velocityError.norm());
  return worst;
}

void HybridDynamics::formCutKinematics()
{
  for (int c : plan_.formedCuts) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    if (cut.isLoop()) evaluateLoopJoint(model_, cut.loop, kin_, cutKin_[c]);
    else treeCutKinematics(cut, data_[cut.distal], kin_, cutKin_[c]);
  }
}

void HybridDynamics::applyCutJointLoads()
{
  const bool pushed = external_ && !external_->joint.empty();  // the caller's joint forces, maybe zero
  for (int c : plan_.formedCuts) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    const CutKinematics& ck = cutKin_[c];
    if (cut.isLoop() || ck.nu == 0 || !(pushed || model_.jointLoads()[cut.joint].active())) continue;
    addCutJointLoad(model_, cut, ck, loads_);
  }
}


CATENA_FLATTEN void HybridDynamics::sweep(double t, int s)
{
  // a subchain in its base's frame ran the inertia half before its base's
  // state came (startInBaseFrame()); its loads turn into that frame, and its
  // handles' blocks out of it
  SubchainData& d = data_[s];
  Handles& h = handles_[s];
  formHandleLoads(cutKin_, h);
  if (!plan_.relativePoses[s]) {
    sweepWithHandles(model_, t, loads_, d, h);
    return;
  }
  const Mat3 RbT = kin_.R[d.body[0]].transpose();
  for (int k : cuts_.subchains()[s].bodies) loads_.R[k] = spatial::turnHalves(RbT, loads_.R[k]);
  if (h.nh() == 1 && h.body[0] == 0) {
    triangularizeTipToBase<kForceHalf>(model_, t, loads_.R.data(), loads_.tau.data(), d, [](int) {});
    handleStep<kForceHalf>(model_, t, d, h, 0);
  } else {
    triangularizeTipToBase<kForceHalf>(model_, t, loads_.R.data(), loads_.tau.data(), d, [&](int j)
                                       CATENA_LAMBDA_ALWAYS_INLINE { handleStep<kForceHalf>(model_, t, d, h, j); });
  }
  formHandleCouplings(d, h);
  rotateHandleBlocksToWorld(s);
}



void HybridDynamics::formCutJointShares()
{
  // each side's share of a cut joint's qdd where this process sweeps that side
  for (std::size_t c = 0; c < cuts_.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    const CutKinematics& ck = cutKin_[c];
    if (cut.isLoop() || ck.nu == 0) continue;  // a loop joint has no coordinates of its own
    const bool child = plan_.isOwned[cut.distal], parent = cut.proximal >= 0 && plan_.isOwned[cut.proximal];
    if (!child && !parent) continue;
    Vec6 childA, parentA;
    if (child) childA = toWorld(cut.distal, data_[cut.distal].etaBar[0]);
    if (parent) {
      const SubchainData& dp = data_[cut.proximal];
      int jp = 0;
      while (dp.body[jp] != cut.parentBody) ++jp;
      parentA = toWorld(cut.proximal, dp.At[jp] + dp.etaBar[jp]);
    }
    cutJointShares(ck, child ? &childA : nullptr, parent ? &parentA : nullptr, shares_[c].child, shares_[c].parent);
  }
}

void HybridDynamics::transferSection(int s, Transfer mode, const double*& cursor, double* qdd)
{
  // Local: what Unpack would read, from where Pack takes it
  const bool pack = mode == Transfer::Pack, local = mode == Transfer::Local;
  auto io = [&](const double* src, double* dst, int n, bool add) {
    if (pack) {
      packet_.insert(packet_.end(), src, src + n);
      return;
    }
    const double* from = local ? src : cursor;
    if (from != dst)
      for (int i = 0; i < n; ++i) dst[i] = add ? dst[i] + from[i] : from[i];
    if (!local) cursor += n;
  };
  // the subchain's own speeds: one block in the packet, scattered to the model's speeds
  const SubchainData& d = data_[s];
  const std::vector<int>& speeds = speedOf_[s];
  const int n = static_cast<int>(speeds.size()), first = d.nv - n;
  auto block = [&](const std::vector<double>& own, double* model) {
    if (pack) {
      packet_.insert(packet_.end(), own.begin() + first, own.end());
      return;
    }
    const double* from = local ? own.data() + first : cursor;
    if (contiguous_[s] && n > 0)
      std::copy(from, from + n, model + speeds[0]);
    else
      for (int i = 0; i < n; ++i) model[speeds[i]] = from[i];
    if (!local) cursor += n;
  };
  block(d.eta, qdd);
  if (hasPrescribed_) block(d.drive, drive_.data());
  for (int c : plan_.rowCuts[s]) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    io(lambda_.data() + cut.rowAdr, lambda_.data() + cut.rowAdr, cut.rows, false);
    if (!cut.isLoop() && model_.vNum(cut.joint) > 0)
      io(shares_[c].child.data(), qdd + model_.vAdr(cut.joint), model_.vNum(cut.joint), true);
  }
  for (int c : cuts_.subchains()[s].distalCuts) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    if (!cut.isLoop() && cut.proximal >= 0 && model_.vNum(cut.joint) > 0)
      io(shares_[c].parent.data(), qdd + model_.vAdr(cut.joint), model_.vNum(cut.joint), true);
  }
}

void HybridDynamics::setPhaseTiming(bool on)
{
  timePhases_ = on;
  phaseTimes_ = HybridPhaseTimes{};
}

void HybridDynamics::phaseEnds(double& sumNs)
{
  if (!timePhases_) return;
  const std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now();
  sumNs += std::chrono::duration<double, std::nano>(now - mark_).count();
  mark_ = now;
}

std::string HybridDynamics::check() const
{
  // the workspace against the model, the cut set and the plan
  const std::size_t ns = cuts_.subchains().size(), nc = cuts_.cuts().size();
  if (plan_.need.size() != ns || plan_.isOwned.size() != ns || plan_.relativePoses.size() != ns ||
      data_.size() != ns || handles_.size() != ns || speedOf_.size() != ns || remoteDistal_.size() != ns)
    return "one plan entry, workspace and handle set per subchain";
  if (cutKin_.size() != nc || shares_.size() != nc || lambda_.size() != static_cast<std::size_t>(cuts_.rowCount()) ||
      drive_.size() != static_cast<std::size_t>(model_.nv()))
    return "one geometry and share per cut, rowCount() loads, nv driving forces";
  for (int s : plan_.owned) {
    const std::string d = data_[s].check(model_);
    if (!d.empty()) return "subchain " + std::to_string(s) + ": " + d;
    const Handles& h = handles_[s];
    const std::size_t nh = static_cast<std::size_t>(h.nh());
    if (h.V.size() != nh * static_cast<std::size_t>(data_[s].nv) || h.Lambda.size() != nh * nh ||
        h.A0.size() != nh || h.f.size() != nh || h.walk.size() != nh || h.path.size() != nh ||
        h.through.size() != static_cast<std::size_t>(data_[s].nbody))
      return "subchain " + std::to_string(s) + ": handle arrays of nh, nh x nv and nh x nh entries";
    for (const SubchainHandles::Touch& tc : h.touch)
      if (tc.handle < 0 || tc.handle >= h.nh() || tc.cut < 0 || tc.cut >= static_cast<int>(nc))
        return "subchain " + std::to_string(s) + ": each touching cut on one of its handles";
  }
  return {};
}

void HybridDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  // section II.C: the subchains' kinematics and loads, each owned
  // subchain's sweep with its blocks of Gamma and Psi, Gamma F_c = Psi, the
  // back-substitution of F_c, and qdd shared out
  CATENA_ASSERT(check().empty(), check());
  if (timePhases_) mark_ = std::chrono::steady_clock::now();
  if (plan_.distributed)
    distributedKinematics(q, v);
  else
    replicatedKinematics(q, v);
  formLoads(t, q, v);
  for (int s : plan_.owned) {
    sweep(t, s);
    addSubchainBlocks(cuts_, cutKin_, baumgarte_, handles_[s], values_);
  }
  phaseEnds(phaseTimes_.sweepNs);
  solveCutLoads(t);
  phaseEnds(phaseTimes_.solveNs);
  for (int s : plan_.owned)
    backSubstituteWithHandles(model_, t, cuts_, cutKin_, lambda_,
                              plan_.relativePoses[s] ? &kin_.R[data_[s].body[0]] : nullptr, data_[s], handles_[s]);
  phaseEnds(phaseTimes_.backSubstitutionNs);
  formCutJointShares();
  if (plan_.distributed)
    distributedResults(qdd);
  else
    gatherResults(qdd);
  phaseEnds(phaseTimes_.gatherNs);
  if (timePhases_) ++phaseTimes_.calls;
}

void HybridDynamics::formLoads(double t, const double* q, const double* v)
{
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_, &plan_.loadBodies, external_);
  // the cut joints of other processes' distal bases: their own springs and
  // dampers act on the parents here too (applyCutJointLoads()), from their
  // state by message (the body may be in plan_.loadBodies, as a point-to-point
  // element's, its joint forces then formed from q and v's stale entries)
  if (plan_.distributed)
    for (int c : plan_.touchingCuts) {
      const model::CutJoint& cut = cuts_.cuts()[c];
      if (cut.isLoop() || plan_.isOwned[cut.distal]) continue;
      std::fill_n(loads_.tau.begin() + model_.vAdr(cut.joint), model_.vNum(cut.joint), 0.0);
      addJointLoad(model_, cut.joint, t, ghostQ_.data(), ghostV_.data(), loads_.tau.data());
      if (external_ && !external_->joint.empty())
        for (int i = model_.vAdr(cut.joint); i < model_.vAdr(cut.joint) + model_.vNum(cut.joint); ++i)
          loads_.tau[i] += external_->joint[i];
    }
  formCutKinematics();
  applyCutJointLoads();
  values_.clear();
}

void HybridDynamics::solveCutLoads(double t)
{
  if (cuts_.cuts().empty()) return;
  // a tabulated joint force with a kink since the last solve breaks the warm start
  bool jump = false;
  for (int k : tabulated_) jump = jump || (solvedOnce_ && model_.jointLoads()[k].table.crossesBreakpoint(lastTime_, t));
  solver_.solve(cuts_, values_, t, jump, lambda_);
  lastTime_ = t;
  solvedOnce_ = true;
}

void HybridDynamics::replicatedKinematics(const double* q, const double* v)
{
  // world kinematics of the subchains this process needs (their bases'
  // motion comes from the proximal ones, which come first), then their
  // parent states to the processes of their distal neighbours, before
  // anything else: those wait for them
  auto proximalRelative = [&](int s) {
    const int base = cuts_.subchains()[s].baseCut;
    return base >= 0 && cuts_.cuts()[base].proximal >= 0 && plan_.relativePoses[cuts_.cuts()[base].proximal];
  };
  auto sendParents = [&](int s) {
    for (int c : cuts_.subchains()[s].distalCuts)
      if (!plan_.isOwned[cuts_.cuts()[c].distal]) sendBaseState(cuts_.cuts()[c].distal, cuts_.cuts()[c].parentBody);
  };
  for (BodyPathState& p : pathStates_) p.compute(q, v, kin_);
  for (std::size_t s = 0; s < data_.size(); ++s) {
    const char n = plan_.need[s];
    if (plan_.relativePoses[s]) continue;
    if (n & HybridPlan::kNeedAll) {
      computeKinematics(model_, q, v, data_[s], kin_, kAllKinematics);
      if (plan_.pointToPoint && plan_.isOwned[s]) sendParents(static_cast<int>(s));
      continue;
    }
    if (n & HybridPlan::kNeedPoses) computeKinematics(model_, q, v, data_[s], kin_, kFormPoses | kTwists);
    if ((n & HybridPlan::kNeedBase) && !proximalRelative(static_cast<int>(s)))
      computeKinematics(model_, q, v, data_[s], kin_, kAllKinematics, 1);
  }
  // the subchains whose base's state comes by message: their poses relative
  // to the base meanwhile
  for (int s : plan_.owned)
    if (plan_.relativePoses[s]) startInBaseFrame(s, q, v);
  if (!plan_.needsAll) {
    lastQ_.assign(q, q + model_.nq());
    lastV_.assign(v, v + model_.nv());
  }
  kinComplete_ = plan_.needsAll && !plan_.anyRelative;
  phaseEnds(phaseTimes_.kinematicsNs);
  receiveBaseStates(q, v);
  phaseEnds(phaseTimes_.baseStateNs);
}

void HybridDynamics::gatherResults(double* qdd)
{
  // qdd of every original joint: the subchains' own speeds, then the cut
  // joints' from the accelerations on either side (eq. 31); what the other
  // processes computed arrives in their packets
  if (!exchange_) {
    // one process: straight from the subchains, no packet
    std::fill(qdd, qdd + model_.nv(), 0.0);
    const double* none = nullptr;
    for (int s : plan_.owned) transferSection(s, Transfer::Local, none, qdd);
    return;
  }
  packet_.clear();
  packet_.push_back(static_cast<double>(plan_.owned.size()));
  for (int s : plan_.owned) packet_.push_back(s);
  const double* unused = nullptr;
  for (int s : plan_.owned) transferSection(s, Transfer::Pack, unused, qdd);
  const std::vector<double>* all = &packet_;
  if (exchange_) {
    exchange_->gather(packet_, packets_);
    all = &packets_;
  }
  std::fill(qdd, qdd + model_.nv(), 0.0);
  for (const double* cursor = all->data(); cursor < all->data() + all->size();) {
    const int n = static_cast<int>(*cursor++);
    const double* ids = cursor;
    cursor += n;
    for (int i = 0; i < n; ++i) transferSection(static_cast<int>(ids[i]), Transfer::Unpack, cursor, qdd);
  }
}

}  // namespace catena::dynamics
