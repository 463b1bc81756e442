#include "Dynamics_Hybrid.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include <Eigen/Cholesky>

#include "Dynamics_HybridHandles.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_RelativePoses.hpp"
#include "Dynamics_Triangularize.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::dynamics {

HybridDynamics::HybridDynamics(const Model& m, const CutSet& cuts, CutSystemSolver& solver,
                               std::optional<std::vector<int>> owned, ProcessExchange exchange, BaseLink link)
    : model_(m), cuts_(cuts), solver_(solver), owned_(owned ? std::move(*owned) : std::vector<int>{}),
      exchange_(std::move(exchange)), link_(std::move(link)),
      kin_(m.nbody()),
      loads_(m.nbody(), m.nv()), rel_(m.nbody()), cutKin_(cuts.cuts().size()), lambda_(cuts.rowCount(), 0.0),
      drive_(m.nv(), 0.0)
{
  const int ns = static_cast<int>(cuts_.subchains().size());
  if (!owned) {
    owned_.resize(ns);
    std::iota(owned_.begin(), owned_.end(), 0);
  }
  isOwned_.assign(ns, false);
  for (int s : owned_) isOwned_.at(s) = true;
  // a distributed state, where asked for: every process forms the world
  // kinematics of its own subchains alone; the bodies of loop joints and
  // point-to-point elements that join two processes' subchains travel as
  // states between them
  if (link_ && link_.distributedState) {
    if (static_cast<int>(link_.ownerOfSubchain.size()) != ns)
      throw std::invalid_argument("HybridDynamics: the link's ownerOfSubchain needs one rank per subchain");
    distributed_ = true;
    std::vector<std::pair<int, int>> sent;  // (body, rank)
    auto interact = [&](int a, int b) {
      if (a < 0 || b < 0) return;
      for (int pass = 0; pass < 2; ++pass, std::swap(a, b)) {
        const int sa = cuts_.subchainOf(a), sb = cuts_.subchainOf(b);
        if (!isOwned_[sa] || isOwned_[sb]) continue;
        const std::pair<int, int> to{a, link_.ownerOfSubchain[sb]};
        if (std::find(sent.begin(), sent.end(), to) == sent.end()) {
          sent.push_back(to);
          bodySends_.push_back({a, sb});
        }
        if (std::find(bodyReceives_.begin(), bodyReceives_.end(), b) == bodyReceives_.end()) bodyReceives_.push_back(b);
      }
    };
    for (const model::CutJoint& c : cuts_.cuts())
      if (c.isLoop()) interact(c.child, c.parentBody);
    for (const model::PointToPointElement& e : m.pointToPoint()) interact(e.bodyA, e.bodyB);
  }
  // the owned subchains whose base's parent state comes from another
  // process (with a link, every one of them receives it, so that sender and
  // receiver agree from the ownership alone), and those of them swept in
  // their base's frame meanwhile, where that costs less than the parent's
  // path state: not those that need world kinematics before the state
  // arrives (loop joints, body loads, point-to-point elements, an owned
  // distal neighbour)
  const bool prefixOffered = distributed_ && link_.sendPrefix && link_.receivePrefix && !link_.alwaysRelativePoses;
  relativePoses_.assign(ns, 0);
  for (int s : owned_) {
    const model::Subchain& sc = cuts_.subchains()[s];
    if (!link_ || sc.baseCut < 0) continue;
    const model::CutJoint& base = cuts_.cuts()[sc.baseCut];
    if (base.isLoop() || base.proximal < 0 || isOwned_[base.proximal]) continue;
    remoteProximal_.push_back(s);
    long proximalBodies = 0;  // on the path from the ground to the cut's parent (Dynamics_PathState.hpp)
    for (int b = base.parentBody; b >= 0; b = m.parent(b)) ++proximalBodies;
    bool relative = sc.loopCuts.empty() &&
                    (link_.alwaysRelativePoses ||
                     (!prefixOffered &&
                      kRelativePoseCost * static_cast<double>(sc.bodies.size()) < kProximalPoseCost * proximalBodies));
    for (int c : sc.distalCuts) relative = relative && !isOwned_[cuts_.cuts()[c].distal];
    for (const model::BodyLoad& l : m.bodyLoads()) relative = relative && cuts_.subchainOf(l.body) != s;
    for (const model::PointToPointElement& e : m.pointToPoint())
      for (int b : {e.bodyA, e.bodyB}) relative = relative && (b < 0 || cuts_.subchainOf(b) != s);
    relativePoses_[s] = relative;
  }
  // the kinematics this process needs: everything of its own subchains;
  // poses and twists of those proximal to them (their bases' motion comes
  // from there, unless they form their poses relative to their base) and of loop and
  // point-to-point partners; the base body of its distal neighbours (their
  // cut geometry, eqs. 31-33). A subchain whose poses are needed that way
  // stays in world.
  // Path states round differently from the sweeps. The cut joints' geometry
  // is then made consistent from the states the link carries
  // (receiveBaseStates()); a loop joint's, formed by both of its processes
  // from their world poses, is not: with loops, the proximal poses.
  const bool pathStates = !distributed_ && link_ &&
      std::none_of(cuts_.cuts().begin(), cuts_.cuts().end(), [](const model::CutJoint& c) { return c.isLoop(); });
  // the process forms the kinematics of its own subchains alone (and its
  // distal neighbours' bases)
  const bool ownOnly = pathStates || distributed_;
  for (bool settled = false; !settled;) {
    need_.assign(ns, 0);
    auto markProximal = [&](int s, char what) {
      for (; s >= 0;) {
        need_[s] |= what;
        if (relativePoses_[s]) return;
        const int base = cuts_.subchains()[s].baseCut;
        s = base >= 0 ? cuts_.cuts()[base].proximal : -1;
        what = kNeedPoses;
      }
    };
    // with a link, an owned subchain's base gets its parent's state from the
    // path's coordinates (below) or by message where another process sweeps
    // the parent; without, from the proximal subchains' poses
    for (int s : owned_) {
      if (ownOnly)
        need_[s] |= kNeedAll;
      else
        markProximal(s, kNeedAll);
    }
    // (distributed: the partners' states come by message)
    for (const model::CutJoint& c : cuts_.cuts())
      if (c.isLoop() && !distributed_ && (isOwned_[c.distal] || (c.proximal >= 0 && isOwned_[c.proximal]))) {
        markProximal(c.distal, kNeedPoses);
        if (c.proximal >= 0) markProximal(c.proximal, kNeedPoses);
      }
    for (const model::PointToPointElement& e : m.pointToPoint())
      for (int b : {e.bodyA, e.bodyB})
        if (b >= 0 && !distributed_) markProximal(cuts_.subchainOf(b), kNeedPoses);
    for (int s : owned_)
      for (int c : cuts_.subchains()[s].distalCuts) need_[cuts_.cuts()[c].distal] |= kNeedBase;
    settled = true;
    for (int s = 0; s < ns; ++s)
      if (relativePoses_[s] && (need_[s] & (kNeedPoses | kNeedBase))) {
        relativePoses_[s] = 0;
        settled = false;
      }
  }
  for (int s : owned_) {
    const int base = cuts_.subchains()[s].baseCut;
    if (!pathStates || base < 0 || relativePoses_[s]) continue;
    const model::CutJoint& cut = cuts_.cuts()[base];
    if (cut.isLoop() || cut.proximal < 0 || isOwned_[cut.proximal]) continue;
    pathStates_.emplace_back(m, cut.parentBody);
  }
  // the parallel prefix (HybridBaseLink::sendPrefix): the cuts between two
  // processes' subchains, each with the nearest one below it (-1: none)
  prefix_ = prefixOffered;
  const int nc = static_cast<int>(cuts_.cuts().size());
  std::vector<int> below(nc, -1);
  auto crosses = [&](int c) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    return !cut.isLoop() && cut.proximal >= 0 && link_.ownerOfSubchain[cut.proximal] != link_.ownerOfSubchain[cut.distal];
  };
  if (prefix_) {
    for (int c = 0; c < nc; ++c) {
      if (!crosses(c)) continue;
      for (int p = cuts_.cuts()[c].proximal;;) {
        const int b = cuts_.subchains()[p].baseCut;
        if (b < 0 || cuts_.cuts()[b].proximal < 0) break;
        if (crosses(b)) {
          below[c] = b;
          break;
        }
        p = cuts_.cuts()[b].proximal;
      }
    }
    // pointer jumping: in each round, every cut's partial state takes in that
    // of the cut it points to, and points to where that one pointed
    // (a cut's partial state is held by the process of its proximal subchain)
    for (std::vector<int> jump = below;;) {
      std::vector<PrefixStep> sends, steps;
      std::vector<int> next(nc, -1);
      for (int c = 0; c < nc; ++c) {
        if (!crosses(c) || jump[c] < 0) continue;
        next[c] = jump[jump[c]];
        const bool mine = isOwned_[cuts_.cuts()[c].proximal], fromMine = isOwned_[cuts_.cuts()[jump[c]].proximal];
        if (mine) steps.push_back({c, jump[c]});
        else if (fromMine) sends.push_back({c, jump[c]});
      }
      if (std::all_of(jump.begin(), jump.end(), [](int j) { return j < 0; })) break;
      prefixSends_.push_back(std::move(sends));
      prefixSteps_.push_back(std::move(steps));
      jump = std::move(next);
    }
    partial_.assign(static_cast<std::size_t>(nc) * kBaseStateSize, 0.0);
    nextPartial_ = partial_;
    prefixKin_ = BodyKinematics(m.nbody());
  }
  remoteDistal_.resize(ns);
  for (std::size_t c = 0; c < cuts_.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    const bool touches = isOwned_[cut.distal] || (cut.proximal >= 0 && isOwned_[cut.proximal]);
    if (touches) touchingCuts_.push_back(static_cast<int>(c));
    if (isOwned_[cut.distal]) ownedRowCuts_.push_back(static_cast<int>(c));
    if (!distributed_ || cut.isLoop() || cut.proximal < 0 || !isOwned_[cut.proximal] || isOwned_[cut.distal] ||
        relativePoses_[cut.proximal])
      continue;
    // the parent's path from the proximal subchain's base's parent (the ground for a world subchain)
    // (with the prefix: from the parent of the nearest such cut below, or the ground)
    const int from = prefix_ ? (below[c] >= 0 ? cuts_.cuts()[below[c]].parentBody : -1)
                             : m.parent(cuts_.subchains()[cut.proximal].bodies[0]);
    remoteDistal_[cut.proximal].push_back({static_cast<int>(c), BodyPathState(m, cut.parentBody, from), {}});
  }
  if (distributed_) {
    ghostQ_.assign(m.nq(), 0.0);
    ghostV_.assign(m.nv(), 0.0);
    formedCuts_ = touchingCuts_;
  } else {
    formedCuts_.resize(cuts_.cuts().size());
    std::iota(formedCuts_.begin(), formedCuts_.end(), 0);
  }
  anyRelative_ = std::any_of(relativePoses_.begin(), relativePoses_.end(), [](char r) { return r != 0; });
  needsAll_ = std::all_of(need_.begin(), need_.end(), [](char n) { return (n & kNeedAll) != 0; });
  // the bodies whose applied loads this process reads: those of its own
  // subchains, the bodies of cut joints (applyCutJointLoads()), and every
  // body of a body load or point-to-point element, which
  // evaluateAppliedLoads() adds to (their kinematics are there: need_)
  {
    std::vector<char> wanted(m.nbody(), 0);
    for (int s : owned_)
      for (int k : cuts_.subchains()[s].bodies) wanted[k] = 1;
    // (distributed: the others' q and v are not here; a distal base's
    // joint loads come from its cut joint's state by message)
    if (!distributed_)
      for (const model::CutJoint& c : cuts_.cuts()) {
        if (c.child >= 0) wanted[c.child] = 1;
        if (c.parentBody >= 0) wanted[c.parentBody] = 1;
      }
    for (const model::BodyLoad& l : m.bodyLoads()) wanted[l.body] = 1;
    for (const model::PointToPointElement& e : m.pointToPoint())
      for (int b : {e.bodyA, e.bodyB})
        if (b >= 0) wanted[b] = 1;
    for (int k = 0; k < m.nbody(); ++k)
      if (wanted[k]) loadBodies_.push_back(k);
  }
  for (BodyKinematics* kin : {&kin_, &rel_})
    for (int k = 0; k < m.nbody(); ++k) {
      kin->R[k].setIdentity();
      kin->o[k].setZero();
      kin->com[k].setZero();
      kin->V[k].setZero();
    }
  rowCuts_.assign(ns, {});
  for (std::size_t c = 0; c < cuts_.cuts().size(); ++c) rowCuts_[cuts_.cuts()[c].distal].push_back(static_cast<int>(c));
  shares_.assign(cuts_.cuts().size(), CutShares{Vec6::Zero(), Vec6::Zero()});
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
  for (int s = 0; s < ns; ++s) {
    const model::Subchain& sc = cuts_.subchains()[s];
    const SubchainData& d = data_[s];
    Handles& h = handles_[s];
    std::vector<int> local(m.nbody(), -1);
    for (int j = 0; j < d.nbody; ++j) local[d.body[j]] = j;
    auto handleOf = [&](int j) {
      for (int i = 0; i < h.nh(); ++i)
        if (h.body[i] == j) return i;
      h.body.push_back(j);
      return h.nh() - 1;
    };
    if (sc.baseCut >= 0) h.touch.push_back({sc.baseCut, handleOf(0), true, Mat6::Zero()});
    for (int c : sc.distalCuts)
      h.touch.push_back({c, handleOf(local[cuts_.cuts()[c].parentBody]), false, Mat6::Zero()});
    for (int c : sc.loopCuts) {
      const model::CutJoint& cut = cuts_.cuts()[c];
      if (cuts_.subchainOf(cut.child) == s) h.touch.push_back({c, handleOf(local[cut.child]), true, Mat6::Zero()});
      if (cut.parentBody >= 0 && cuts_.subchainOf(cut.parentBody) == s)
        h.touch.push_back({c, handleOf(local[cut.parentBody]), false, Mat6::Zero()});
    }
    h.through.assign(d.nbody, {});
    for (int i = 0; i < h.nh(); ++i)
      for (int j = h.body[i]; j >= 0; j = d.parent[j]) h.through[j].push_back(i);
    h.path.assign(h.nh(), {});
    for (int i = 0; i < h.nh(); ++i)
      for (int j = h.body[i]; j >= 0; j = d.parent[j])
        if (d.vNum[j] > 0) h.path[i].push_back(j);
    h.V.assign(h.nh() * d.nv, Vec8::Zero());
    h.Lambda.assign(h.nh() * h.nh(), Mat6::Zero());
    h.A0.assign(h.nh(), Vec6::Zero());
    h.f.assign(h.nh(), Vec8::Zero());
    h.walk.resize(h.nh());
  }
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
  return static_cast<int>(std::count(relativePoses_.begin(), relativePoses_.end(), 1));
}

const BodyKinematics& HybridDynamics::kinematics() const
{
  if (!kinComplete_) {
    // proximal subchains first: the others' bases' motion comes from there
    for (std::size_t s = 0; s < data_.size(); ++s)
      if (relativePoses_[s])
        baseFrameToWorld(data_[s], rel_, kin_.R[data_[s].body[0]], kin_.com[data_[s].body[0]], kin_);
      else if (!(need_[s] & kNeedAll) && !(need_[s] & kNeedPoses))
        computePosesAndTwistsBaseToTip(model_, lastQ_.data(), lastV_.data(), data_[s], kin_);
    kinComplete_ = true;
  }
  return kin_;
}

double HybridDynamics::positionViolation() const
{
  double worst = 0.0;
  for (int c : touchingCuts_)
    if (cuts_.cuts()[c].isLoop()) worst = std::max(worst, cutKin_[c].positionError.norm());
  return worst;
}

double HybridDynamics::velocityViolation() const
{
  double worst = 0.0;
  for (int c : touchingCuts_)
    if (cuts_.cuts()[c].isLoop()) worst = std::max(worst, cutKin_[c].velocityError.norm());
  return worst;
}

void HybridDynamics::formCutKinematics()
{
  for (int c : formedCuts_) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    if (cut.isLoop()) {
      cutKin_[c] = evaluateLoopJoint(model_, cut.loop, kin_);
      continue;
    }
    const SubchainData& d = data_[cut.distal];
    CutKinematics& ck = cutKin_[c];
    ck.nu = d.nuCut;
    ck.rows = cut.rows;
    ck.P = d.Pcut;
    ck.kappa = d.kappa;
    // chi: orthonormal rows spanning the complement of P in world, mass-center terms (eq. 32)
    ck.chi.setZero();
    ck.chi.topRows(ck.rows) = spatial::orthogonalComplement(Mat6x(d.Pcut.leftCols(ck.nu)));
    const Vec3 cp = cut.parentBody >= 0 ? kin_.com[cut.parentBody] : Vec3::Zero();
    ck.S = Shift(kin_.com[cut.joint] - cp);
  }
}

void HybridDynamics::applyCutJointLoads()
{
  // a cut joint's own spring, damper and forces act as an equal and opposite
  // pair of loads along its free directions: F = P (P^T P)^-1 tau on the child
  for (int c : formedCuts_) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    const CutKinematics& ck = cutKin_[c];
    const bool pushed = external_ && !external_->joint.empty();  // the caller's joint forces, maybe zero
    if (cut.isLoop() || ck.nu == 0 || !(pushed || model_.jointLoads()[cut.joint].active())) continue;
    const Mat6x P = ck.P.leftCols(ck.nu);
    const Eigen::Map<const Eigen::VectorXd> tau(loads_.tau.data() + model_.vAdr(cut.joint), ck.nu);
    const Vec6 F = P * (P.transpose() * P).ldlt().solve(tau);
    loads_.R[cut.joint] += F;
    if (cut.parentBody >= 0) loads_.R[cut.parentBody] -= ck.S.shiftForce(F);
  }
}

void HybridDynamics::formHandleCouplings(int s)
{
  // the coupling blocks of handles whose base paths meet, from the V that
  // handleStep() kept
  const SubchainData& d = data_[s];
  Handles& h = handles_[s];
  const int nh = h.nh();
  for (int i = 0; i < nh; ++i)
    for (int i2 = 0; i2 < nh; ++i2)
      if (i != i2) h.Lambda[i * nh + i2].setZero();
  if (nh > 1) {
    for (int j = 0; j < d.nbody; ++j) {
      const auto& hs = h.through[j];
      const int k = d.body[j], nu = d.vNum[j], a = d.vAdr[j];
      if (hs.size() < 2 || nu == 0 || model_.isPrescribed(k)) continue;
      const double* Dinv = d.Dinv.data() + d.dAdr[j];
      for (std::size_t x = 0; x < hs.size(); ++x) {
        const int i = hs[x];
        const Vec8* Vi = h.V.data() + i * d.nv + a;
        Vec8 VD[6];
        for (int r = 0; r < nu; ++r) {
          VD[r].setZero();
          for (int r2 = 0; r2 < nu; ++r2) VD[r] += Vi[r2] * Dinv[r2 + r * nu];
        }
        for (std::size_t x2 = x + 1; x2 < hs.size(); ++x2) {
          const int i2 = hs[x2];
          const Vec8* V2 = h.V.data() + i2 * d.nv + a;
          Mat6& L = h.Lambda[i * nh + i2];  // i < i2: through[j] lists handles in order
          for (int r = 0; r < nu; ++r) L.noalias() += VD[r].head<6>() * V2[r].head<6>().transpose();
        }
      }
    }
    for (int i = 0; i < nh; ++i)
      for (int i2 = 0; i2 < i; ++i2) h.Lambda[i * nh + i2] = h.Lambda[i2 * nh + i].transpose();
  }
}

CATENA_FLATTEN void HybridDynamics::sweep(double t, int s)
{
  // the triangularization with the handles' passes riding along, unless the
  // only handle is the base, whose pass is its own body (a floating base
  // with no distal cuts): then after it, leaving the sweep's loop bare. A
  // subchain in its base's frame ran the inertia half before its base's
  // state came (startInBaseFrame()); its loads turn into that frame, and
  // its handles' blocks out of it.
  const Handles& h = handles_[s];
  SubchainData& d = data_[s];
  const bool baseOnly = h.nh() == 1 && h.body[0] == 0;
  if (relativePoses_[s]) {
    const Mat3 RbT = kin_.R[d.body[0]].transpose();
    for (int k : cuts_.subchains()[s].bodies) loads_.R[k] = spatial::turnHalves(RbT, loads_.R[k]);
    if (baseOnly) {
      triangularizeTipToBase<kForceHalf>(model_, t, loads_.R.data(), loads_.tau.data(), d, [](int) {});
      handleStep<kForceHalf>(t, s, 0);
    } else {
      triangularizeTipToBase<kForceHalf>(model_, t, loads_.R.data(), loads_.tau.data(), d,
                                         [&](int j) CATENA_LAMBDA_ALWAYS_INLINE { handleStep<kForceHalf>(t, s, j); });
    }
    formHandleCouplings(s);
    rotateHandleBlocksToWorld(s);
    return;
  }
  if (baseOnly) {
    triangularizeTipToBase(model_, t, loads_.R.data(), loads_.tau.data(), d);
    handleStep<kBothHalves>(t, s, 0);
  } else {
    triangularizeTipToBase(model_, t, loads_.R.data(), loads_.tau.data(), d,
                           [&](int j) CATENA_LAMBDA_ALWAYS_INLINE { handleStep<kBothHalves>(t, s, j); });
  }
  formHandleCouplings(s);
}

void HybridDynamics::contribute(int s)
{
  Handles& h = handles_[s];
  // G: load on the handle per unit lambda_c: chi^T on the child, -S chi^T on the parent
  for (Handles::Touch& tc : h.touch) {
    const CutKinematics& ck = cutKin_[tc.cut];
    tc.G.setZero();
    for (int r = 0; r < ck.rows; ++r) {
      const Vec6 col = ck.chi.row(r).transpose();
      tc.G.col(r) = tc.child ? col : Vec6(-ck.S.shiftForce(col));
    }
  }
  const int nh = h.nh();
  for (const Handles::Touch& a : h.touch) {
    const int ra = cutKin_[a.cut].rows;
    for (const Handles::Touch& b : h.touch) {
      const int rb = cutKin_[b.cut].rows;
      CutSystemValues::Block blk;
      blk.rowCut = a.cut;
      blk.colCut = b.cut;
      blk.value.setZero();
      blk.value.topLeftCorner(ra, rb) =
          a.G.leftCols(ra).transpose() * h.Lambda[a.handle * nh + b.handle] * b.G.leftCols(rb);
      values_.gamma.push_back(blk);
    }
    // Psi_c = chi_c kappa_c - sum over its subchains of G_c^T A0 (eq. 33);
    // a loop joint asks for C'' = -2 alpha C' - beta^2 C instead of C'' = 0
    CutSystemValues::Rhs rhs;
    rhs.cut = a.cut;
    rhs.value.setZero();
    rhs.value.head(ra) = -a.G.leftCols(ra).transpose() * h.A0[a.handle];
    if (a.child) {
      const CutKinematics& ck = cutKin_[a.cut];
      rhs.value.head(ra) += ck.chi.topRows(ra) * ck.kappa;
      if (cuts_.cuts()[a.cut].isLoop())
        rhs.value.head(ra) -= 2.0 * baumgarte_.alpha * ck.velocityError.head(ra) +
                              baumgarte_.beta * baumgarte_.beta * ck.positionError.head(ra);
    }
    values_.psi.push_back(rhs);
  }
}

void HybridDynamics::backSubstitute(double t, int s)
{
  SubchainData& d = data_[s];
  Handles& h = handles_[s];
  for (Vec8& f : h.f) f.setZero();
  for (const Handles::Touch& tc : h.touch) {
    const int rows = cutKin_[tc.cut].rows, adr = cuts_.cuts()[tc.cut].rowAdr;
    h.f[tc.handle].head<6>() += tc.G.leftCols(rows) * Eigen::Map<const Eigen::VectorXd>(lambda_.data() + adr, rows);
  }
  if (relativePoses_[s]) {
    const Mat3 RbT = kin_.R[d.body[0]].transpose();
    for (Vec8& f : h.f) f.head<6>() = spatial::turnHalves(RbT, f.head<6>());
  }
  // zeta: the cut loads carried into each joint's equation (eqs. 27-30),
  // along each handle's path
  for (int i = 0; i < h.nh(); ++i) {
    const Vec8 f = h.f[i];
    const Vec8* V = h.V.data() + i * d.nv;
    for (int j : h.path[i])
      for (int r = 0, a = d.vAdr[j]; r < d.vNum[j]; ++r) d.u[a + r] += V[a + r].dot(f);
  }
  solveBaseToTip(model_, t, d);
}

void HybridDynamics::formCutJointShares()
{
  // a cut joint's qdd from A_child - kappa = S^T A_parent + P qdd: the least
  // squares solution is linear in the two sides, so the process of the
  // distal subchain sends the child's part and that of the proximal one the
  // parent's (each has the cut's geometry), and the receivers add them
  for (std::size_t c = 0; c < cuts_.cuts().size(); ++c) {
    const model::CutJoint& cut = cuts_.cuts()[c];
    const CutKinematics& ck = cutKin_[c];
    if (cut.isLoop() || ck.nu == 0) continue;  // a loop joint has no coordinates of its own
    const bool child = isOwned_[cut.distal], parent = cut.proximal >= 0 && isOwned_[cut.proximal];
    if (!child && !parent) continue;
    const Mat6x P = ck.P.leftCols(ck.nu);
    const auto ls = (P.transpose() * P).ldlt();
    if (child)
      shares_[c].child.head(ck.nu) = ls.solve(P.transpose() * (toWorld(cut.distal, data_[cut.distal].Abar[0]) - ck.kappa));
    if (parent) {
      const SubchainData& dp = data_[cut.proximal];
      int jp = 0;
      while (dp.body[jp] != cut.parentBody) ++jp;
      shares_[c].parent.head(ck.nu) =
          ls.solve(P.transpose() * -ck.S.shiftMotion(toWorld(cut.proximal, dp.At[jp] + dp.Abar[jp])));
    }
  }
}

void HybridDynamics::transferSection(int s, bool pack, const double*& cursor, double* qdd)
{
  auto io = [&](const double* src, double* dst, int n, bool add) {
    if (pack) {
      packet_.insert(packet_.end(), src, src + n);
      return;
    }
    for (int i = 0; i < n; ++i) dst[i] = add ? dst[i] + cursor[i] : cursor[i];
    cursor += n;
  };
  // the subchain's own speeds: one block in the packet, scattered to the model's speeds
  const SubchainData& d = data_[s];
  const std::vector<int>& speeds = speedOf_[s];
  const int n = static_cast<int>(speeds.size()), first = d.nv - n;
  auto block = [&](const std::vector<double>& local, double* model) {
    if (pack) {
      packet_.insert(packet_.end(), local.begin() + first, local.end());
      return;
    }
    if (contiguous_[s] && n > 0)
      std::copy(cursor, cursor + n, model + speeds[0]);
    else
      for (int i = 0; i < n; ++i) model[speeds[i]] = cursor[i];
    cursor += n;
  };
  block(d.eta, qdd);
  if (hasPrescribed_) block(d.drive, drive_.data());
  for (int c : rowCuts_[s]) {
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

void HybridDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  if (timePhases_) mark_ = std::chrono::steady_clock::now();
  if (distributed_) {
    distributedKinematics(q, v);
  } else {
    replicatedKinematics(q, v);
  }
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_, &loadBodies_, external_);
  // the cut joints of other processes' distal bases: their own springs and
  // dampers act on the parents here too (applyCutJointLoads()), from their
  // state by message (the body may be in loadBodies_, as a point-to-point
  // element's, its joint forces then formed from q and v's stale entries)
  if (distributed_)
    for (int c : touchingCuts_) {
      const model::CutJoint& cut = cuts_.cuts()[c];
      if (cut.isLoop() || isOwned_[cut.distal]) continue;
      std::fill_n(loads_.tau.begin() + model_.vAdr(cut.joint), model_.vNum(cut.joint), 0.0);
      addJointLoad(model_, cut.joint, t, ghostQ_.data(), ghostV_.data(), loads_.tau.data());
      if (external_ && !external_->joint.empty())
        for (int i = model_.vAdr(cut.joint); i < model_.vAdr(cut.joint) + model_.vNum(cut.joint); ++i)
          loads_.tau[i] += external_->joint[i];
    }
  formCutKinematics();
  applyCutJointLoads();
  values_.gamma.clear();
  values_.psi.clear();
  for (int s : owned_) {
    sweep(t, s);
    contribute(s);
  }
  phaseEnds(phaseTimes_.sweepNs);
  if (!cuts_.cuts().empty()) {
    // a tabulated joint force with a kink since the last solve breaks the warm start
    bool jump = false;
    for (int k : tabulated_) jump = jump || (solvedOnce_ && model_.jointLoads()[k].table.crossesBreakpoint(lastTime_, t));
    solver_.solve(cuts_, values_, t, jump, lambda_);
    lastTime_ = t;
    solvedOnce_ = true;
  }
  phaseEnds(phaseTimes_.solveNs);
  for (int s : owned_) backSubstitute(t, s);
  phaseEnds(phaseTimes_.backSubstitutionNs);
  formCutJointShares();
  if (distributed_)
    distributedResults(qdd);
  else
    gatherResults(qdd);
  phaseEnds(phaseTimes_.gatherNs);
  if (timePhases_) ++phaseTimes_.calls;
}

void HybridDynamics::replicatedKinematics(const double* q, const double* v)
{
  // world kinematics of the subchains this process needs (their bases'
  // motion comes from the proximal ones, which come first), then their
  // parent states to the processes of their distal neighbours, before
  // anything else: those wait for them
  auto proximalRelative = [&](int s) {
    const int base = cuts_.subchains()[s].baseCut;
    return base >= 0 && cuts_.cuts()[base].proximal >= 0 && relativePoses_[cuts_.cuts()[base].proximal];
  };
  auto sendParents = [&](int s) {
    for (int c : cuts_.subchains()[s].distalCuts)
      if (!isOwned_[cuts_.cuts()[c].distal]) sendBaseState(cuts_.cuts()[c].distal, cuts_.cuts()[c].parentBody);
  };
  for (BodyPathState& p : pathStates_) p.compute(q, v, kin_);
  for (std::size_t s = 0; s < data_.size(); ++s) {
    const char n = need_[s];
    if (relativePoses_[s]) continue;
    if (n & kNeedAll) {
      computeKinematicsBaseToTip(model_, q, v, data_[s], kin_);
      if (link_ && isOwned_[s]) sendParents(static_cast<int>(s));
      continue;
    }
    if (n & kNeedPoses) computePosesAndTwistsBaseToTip(model_, q, v, data_[s], kin_);
    if ((n & kNeedBase) && !proximalRelative(static_cast<int>(s)))
      computeKinematicsBaseToTip(model_, q, v, data_[s], kin_, 1);
  }
  // the subchains whose base's state comes by message: their poses relative
  // to the base meanwhile
  for (int s : owned_)
    if (relativePoses_[s]) startInBaseFrame(s, q, v);
  if (!needsAll_) {
    lastQ_.assign(q, q + model_.nq());
    lastV_.assign(v, v + model_.nv());
  }
  kinComplete_ = needsAll_ && !anyRelative_;
  phaseEnds(phaseTimes_.kinematicsNs);
  receiveBaseStates(q, v);
  phaseEnds(phaseTimes_.baseStateNs);
}

void HybridDynamics::gatherResults(double* qdd)
{
  // qdd of every original joint: the subchains' own speeds, then the cut
  // joints' from the accelerations on either side (eq. 31); what the other
  // processes computed arrives in their packets
  packet_.clear();
  packet_.push_back(static_cast<double>(owned_.size()));
  for (int s : owned_) packet_.push_back(s);
  const double* unused = nullptr;
  for (int s : owned_) transferSection(s, true, unused, qdd);
  const std::vector<double>* all = &packet_;
  if (exchange_) {
    exchange_(packet_, packets_);
    all = &packets_;
  }
  std::fill(qdd, qdd + model_.nv(), 0.0);
  for (const double* cursor = all->data(); cursor < all->data() + all->size();) {
    const int n = static_cast<int>(*cursor++);
    const double* ids = cursor;
    cursor += n;
    for (int i = 0; i < n; ++i) transferSection(static_cast<int>(ids[i]), false, cursor, qdd);
  }
}

}  // namespace catena::dynamics
