#include <algorithm>

#include <Eigen/Cholesky>

#include "Dynamics_HybridHandles.hpp"
#include "Dynamics_Recursive.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::dynamics {

SubchainHandles layOutHandles(const Model& m, const CutSet& cuts, int s, const SubchainData& d, bool project)
{
  const model::Subchain& sc = cuts.subchains()[s];
  SubchainHandles h;
  std::vector<int> local(m.nbody(), -1);
  for (int j = 0; j < d.nbody; ++j) local[d.body[j]] = j;
  auto handleOf = [&](int j) {
    for (int i = 0; i < h.nh(); ++i)
      if (h.body[i] == j) return i;
    h.body.push_back(j);
    return h.nh() - 1;
  };
  if (sc.baseCut >= 0) h.touch.push_back({sc.baseCut, handleOf(0), true, Mat6::Zero()});
  for (int c : sc.distalCuts) h.touch.push_back({c, handleOf(local[cuts.cuts()[c].parentBody]), false, Mat6::Zero()});
  for (int c : sc.loopCuts) {
    const model::CutJoint& cut = cuts.cuts()[c];
    if (cuts.subchainOf(cut.child) == s) h.touch.push_back({c, handleOf(local[cut.child]), true, Mat6::Zero()});
    if (cut.parentBody >= 0 && cuts.subchainOf(cut.parentBody) == s)
      h.touch.push_back({c, handleOf(local[cut.parentBody]), false, Mat6::Zero()});
  }
  h.through.assign(d.nbody, {});
  for (int i = 0; i < h.nh(); ++i)
    for (int j = h.body[i]; j >= 0; j = d.parent[j]) h.through[j].push_back(i);
  h.path.assign(h.nh(), {});
  for (int i = 0; i < h.nh(); ++i)
    for (int j = h.body[i]; j >= 0; j = d.parent[j])
      if (d.vNum[j] > 0) h.path[i].push_back(j);
  // a handle carries its touches' columns where they are at most six
  h.columns.assign(h.nh(), 0);
  for (const SubchainHandles::Touch& tc : h.touch) h.columns[tc.handle] += cuts.cuts()[tc.cut].rows;
  h.projected.assign(h.nh(), 0);
  h.width.assign(h.nh(), 8);
  for (int i = 0; i < h.nh(); ++i) {
    h.projected[i] = project && h.columns[i] <= 6;
    if (!h.projected[i]) h.columns[i] = 6;
    h.width[i] = h.columns[i] <= 2 ? 2 : h.columns[i] <= 4 ? 4 : 8;
  }
  std::vector<int> next(h.nh(), 0);
  for (SubchainHandles::Touch& tc : h.touch)
    if (h.projected[tc.handle]) {
      tc.column = next[tc.handle];
      next[tc.handle] += cuts.cuts()[tc.cut].rows;
    }
  for (SubchainHandles::Touch& tc : h.touch) tc.rows = cuts.cuts()[tc.cut].rows;
  // the bodies where handles' paths meet, and the pairs that meet
  for (int j = 0; j < d.nbody; ++j) {
    const std::vector<int>& hs = h.through[j];
    if (d.vNum[j] == 0 || m.isPrescribed(d.body[j])) continue;
    for (std::size_t x = 0; x < hs.size(); ++x)
      for (std::size_t x2 = x + 1; x2 < hs.size(); ++x2) h.meets.push_back({j, hs[x], hs[x2]});
  }
  std::sort(h.meets.begin(), h.meets.end(), [](const SubchainHandles::Meet& a, const SubchainHandles::Meet& b) {
    return a.j != b.j ? a.j < b.j : a.i != b.i ? a.i < b.i : a.i2 < b.i2;
  });
  for (const SubchainHandles::Meet& mt : h.meets)
    if (std::find(h.coupled.begin(), h.coupled.end(), std::make_pair(mt.i, mt.i2)) == h.coupled.end())
      h.coupled.emplace_back(mt.i, mt.i2);
  // Gamma's blocks of two projected touches: entries of Lambda~ (a diagonal
  // block's upper half mirrored, a block below the diagonal the transpose
  // of the one above: Gamma exactly symmetric)
  const int nh = h.nh(), nt = static_cast<int>(h.touch.size());
  // the blocks' entries side by side, row-major, in the order of the touches
  h.blockAt.assign(static_cast<std::size_t>(nt) * nt, 0);
  h.entryCount = 0;
  for (int x = 0; x < nt; ++x)
    for (int y = 0; y < nt; ++y) {
      h.blockAt[x * nt + y] = h.entryCount;
      h.entryCount += h.touch[x].rows * h.touch[y].rows;
    }
  for (int x = 0; x < nt; ++x)
    for (int y = x; y < nt; ++y) {
      const SubchainHandles::Touch &a = h.touch[x], &b = h.touch[y];
      if (a.column < 0 || b.column < 0) continue;
      const int from = (a.handle * nh + b.handle) * 36;
      for (int r = 0; r < a.rows; ++r)
        for (int c = 0; c < b.rows; ++c) {
          const int f = y == x && r > c ? from + (a.column + c) + 6 * (b.column + r)
                                        : from + (a.column + r) + 6 * (b.column + c);
          h.copies.push_back({f, h.blockAt[x * nt + y] + r * b.rows + c});
          if (y != x) h.copies.push_back({f, h.blockAt[y * nt + x] + c * a.rows + r});
        }
    }
  h.everyTouchProjected = std::all_of(h.touch.begin(), h.touch.end(),
                                      [](const SubchainHandles::Touch& tc) { return tc.column >= 0; });
  std::sort(h.copies.begin(), h.copies.end(),
            [](const SubchainHandles::Copy& p, const SubchainHandles::Copy& q) { return p.at < q.at; });
  h.start.assign(h.nh(), SubchainHandles::Start{});
  for (int i = 0; i < h.nh(); ++i)
    if (!h.projected[i])
      for (int c = 0; c < 6; ++c) h.start[i].Y[c * h.width[i] + c] = 1.0;
  h.nv = d.nv;
  h.V.assign(h.nh() * d.nv, Vec8::Zero());
  h.Lambda.assign(h.nh() * h.nh(), Mat6::Zero());
  h.A0.assign(h.nh(), Vec6::Zero());
  h.f.assign(h.nh(), Vec8::Zero());
  h.walk.resize(h.nh());
  return h;
}

void formHandleCouplings(const SubchainData& d, SubchainHandles& h)
{
  // Lambda_{hh'} += (V_h M_kk^-1) V_h'^T over the bodies both paths pass
  // (layOutHandles()' meets), in the handles' columns only; the blocks of
  // handles whose paths never meet stay zero. Two handles of at most two
  // columns each (planar loops) by fixed-size 2 x 2 blocks
  const int nh = h.nh();
  // (two wide ones, 5 or 6 columns or full, by the whole 6 x 6 blocks, as
  // before the projection: the V past a handle's columns are zero)
  auto narrow = [&](int i, int i2) { return h.width[i] == 2 && h.width[i2] == 2; };
  auto wide = [&](int i, int i2) { return h.width[i] == 8 && h.width[i2] == 8; };
  for (const auto& [i, i2] : h.coupled) {
    if (narrow(i, i2))
      h.Lambda[i * nh + i2].topLeftCorner<2, 2>().setZero();
    else if (wide(i, i2))
      h.Lambda[i * nh + i2].setZero();
    else
      h.Lambda[i * nh + i2].topLeftCorner(h.columns[i], h.columns[i2]).setZero();
  }
  Vec8 VD[6];
  int lastJ = -1, lastI = -1;
  for (const SubchainHandles::Meet& mt : h.meets) {
    const int j = mt.j, i = mt.i, i2 = mt.i2, nu = d.vNum[j], a = d.vAdr[j];
    if (j != lastJ || i != lastI) {
      const SubchainData::ConstBlock Dinv = d.jointDinv(j);
      const Vec8* Vi = h.Vat(i, a);
      for (int r = 0; r < nu; ++r) {
        VD[r].setZero();
        for (int r2 = 0; r2 < nu; ++r2) VD[r] += Vi[r2] * Dinv(r2, r);
      }
      lastJ = j;
      lastI = i;
    }
    const Vec8* V2 = h.Vat(i2, a);
    Mat6& L = h.Lambda[i * nh + i2];
    if (narrow(i, i2)) {
      for (int r = 0; r < nu; ++r) L.topLeftCorner<2, 2>().noalias() += VD[r].head<2>() * V2[r].head<2>().transpose();
      continue;
    }
    if (wide(i, i2)) {
      for (int r = 0; r < nu; ++r) L.noalias() += VD[r].head<6>() * V2[r].head<6>().transpose();
      continue;
    }
    const int ci = h.columns[i], c2 = h.columns[i2];
    for (int r = 0; r < nu; ++r)
      for (int c = 0; c < c2; ++c)
        for (int e = 0; e < ci; ++e) L(e, c) += VD[r][e] * V2[r][c];
  }
  for (const auto& [i, i2] : h.coupled) {
    if (narrow(i, i2)) {
      h.Lambda[i2 * nh + i].topLeftCorner<2, 2>() = h.Lambda[i * nh + i2].topLeftCorner<2, 2>().transpose();
      continue;
    }
    if (wide(i, i2)) {
      h.Lambda[i2 * nh + i] = h.Lambda[i * nh + i2].transpose();
      continue;
    }
    for (int c = 0; c < h.columns[i]; ++c)
      for (int e = 0; e < h.columns[i2]; ++e) h.Lambda[i2 * nh + i](e, c) = h.Lambda[i * nh + i2](c, e);
  }
}

CATENA_FLATTEN void sweepWithHandles(const Model& m, double t, const AppliedLoads& loads, SubchainData& d,
                                     SubchainHandles& h)
{
  // the handles' passes ride along the triangularization, unless the only
  // handle is the base, whose pass is its own body (a floating base with no
  // distal cuts): then after it, leaving the sweep's loop bare
  if (h.nh() == 1 && h.body[0] == 0) {
    triangularizeTipToBase(m, t, loads.R.data(), loads.tau.data(), d);
    handleStep<kBothHalves>(m, t, d, h, 0);
  } else {
    triangularizeTipToBase(m, t, loads.R.data(), loads.tau.data(), d,
                           [&](int j) CATENA_LAMBDA_ALWAYS_INLINE { handleStep<kBothHalves>(m, t, d, h, j); });
  }
  formHandleCouplings(d, h);
}

void formHandleLoads(const std::vector<CutKinematics>& cutKin, SubchainHandles& h)
{
  // G: load on the handle per unit lambda_c: chi^T on the child, -S chi^T on
  // the parent; of a projected handle's touch straight into its rows of
  // E^T, the pass's start (its rows past the columns stay zero from
  // layOutHandles(), as G's columns past the rows)
  for (SubchainHandles::Touch& tc : h.touch) {
    const CutKinematics& ck = cutKin[tc.cut];
    const bool projected = tc.column >= 0;
    const int width = h.width[tc.handle];
    double* Y0 = h.start[tc.handle].Y;
    // (element by element: no Vec6 of two halves read back)
    double* out = projected ? Y0 + tc.column : tc.G.data();
    const int step = projected ? width : 1, next = projected ? 1 : 6;
    for (int r = 0; r < ck.rows; ++r, out += next) {
      if (tc.child) {
        for (int c = 0; c < 6; ++c) out[c * step] = ck.chi(r, c);
        continue;
      }
      // -S chi^T: the moment about the parent's mass center
      const Vec3 n(ck.chi(r, 0), ck.chi(r, 1), ck.chi(r, 2)), f(ck.chi(r, 3), ck.chi(r, 4), ck.chi(r, 5));
      const Vec3 moment = -(n + ck.S.r().cross(f));
      for (int c = 0; c < 3; ++c) {
        out[c * step] = moment[c];
        out[(3 + c) * step] = -f[c];
      }
    }
  }
}

void addSubchainBlocks(const CutSet& cuts, const std::vector<CutKinematics>& cutKin, const BaumgarteGains& gains,
                       SubchainHandles& h, CutSystemValues& values)
{
  const int nh = h.nh(), nt = static_cast<int>(h.touch.size());
  // Gamma's block of touches a (handle i) and b (handle j) is G_a^T Lambda_ij
  // G_b = C_a^T Lambda~_ij C_b, Lambda~ in the handles' columns: C is a
  // selection of its columns where the handle is projected (the block is
  // read off Lambda~), G itself where E is the identity. First Lambda~_ij
  // C_b for each handle i and touch b of a full handle, column by column
  // over the cut's rows; then C_a^T of it for a <= b (a diagonal block's
  // upper half, mirrored); below the diagonal its transpose (Gamma is
  // symmetric: Lambda_ba = Lambda_ab^T), in the order of the touches,
  // written in place in `values`. Only each block's rows(rowCut) x
  // rows(colCut) corner is formed, the rest is not read.
  h.blocks.resize(static_cast<std::size_t>(nh) * nt);
  for (int i = 0; i < nh && !h.everyTouchProjected; ++i)
    for (int y = 0; y < nt; ++y) {
      const SubchainHandles::Touch& b = h.touch[y];
      if (b.column >= 0) continue;
      const Mat6& L = h.Lambda[i * nh + b.handle];
      Mat6& LG = h.blocks[i * nt + y];
      for (int c = 0, rb = cutKin[b.cut].rows; c < rb; ++c) LG.col(c).noalias() = L * b.G.col(c);
    }
  // column c of Lambda~_ij C_b (handle i's columns, contiguous): Lambda~'s
  // own where b's handle is projected, else the product above; then the
  // block's entry (r, c) is its row a.column + r where a's handle is
  // projected, else G_a's column r dotted with it
  auto column = [&](int i, int y, int c) -> const double* {
    const SubchainHandles::Touch& b = h.touch[y];
    return b.column >= 0 ? h.Lambda[i * nh + b.handle].col(b.column + c).data() : h.blocks[i * nt + y].col(c).data();
  };
  auto entry = [&](const SubchainHandles::Touch& a, int y, int r, int c) {
    const double* col = column(a.handle, y, c);
    return a.column >= 0 ? col[a.column + r] : a.G.col(r).dot(Eigen::Map<const Vec6>(col));
  };
  const int base = static_cast<int>(values.entryCount);
  double* entries = values.appendEntries(static_cast<std::size_t>(h.entryCount));
  // (appended one by one: a resize() value-initializes them first)
  for (int x = 0; x < nt; ++x)
    for (int y = 0; y < nt; ++y) values.gamma.push_back({h.touch[x].cut, h.touch[y].cut, base + h.blockAt[x * nt + y]});
  // both projected: the block is Lambda~'s own (layOutHandles()' copies)
  if (!h.copies.empty()) {
    const double* lambda = h.Lambda.front().data();
    for (const SubchainHandles::Copy& cp : h.copies) entries[cp.at] = lambda[cp.from];
  }
  for (int x = 0; x < nt && !h.everyTouchProjected; ++x)
    for (int y = x; y < nt; ++y) {
      const SubchainHandles::Touch &a = h.touch[x], &b = h.touch[y];
      if (a.column >= 0 && b.column >= 0) continue;
      const int ra = a.rows, rb = b.rows;
      double* g = entries + h.blockAt[x * nt + y];  // ra x rb, row-major
      if (y == x) {
        for (int c = 0; c < rb; ++c)
          for (int r = 0; r <= c; ++r) g[r * rb + c] = g[c * rb + r] = entry(a, y, r, c);
      } else {
        for (int r = 0; r < ra; ++r)
          for (int c = 0; c < rb; ++c) g[r * rb + c] = entry(a, y, r, c);
        double* gt = entries + h.blockAt[y * nt + x];  // rb x ra
        for (int r = 0; r < rb; ++r)
          for (int c = 0; c < ra; ++c) gt[r * ra + c] = g[c * rb + r];
      }
    }
  for (int x = 0; x < nt; ++x) {
    const SubchainHandles::Touch& a = h.touch[x];
    const int ra = a.rows;
    // Psi_c = chi_c kappa_c - sum over its subchains of G_c^T A0 (eq. 33);
    // a loop joint asks for C'' = -2 alpha C' - beta^2 C instead of C'' = 0
    CutSystemValues::Rhs rhs;
    rhs.cut = a.cut;
    if (a.column >= 0) {
      rhs.value.setZero();
      for (int r = 0; r < ra; ++r) rhs.value[r] = -h.A0[a.handle][a.column + r];
    } else {
      rhs.value.noalias() = -a.G.transpose() * h.A0[a.handle];  // zero past the rows, as G's columns
    }
    if (a.child) {
      const CutKinematics& ck = cutKin[a.cut];
      const bool loop = cuts.cuts()[a.cut].isLoop();
      const double a2 = 2.0 * gains.alpha, b2 = gains.beta * gains.beta;
      for (int r = 0; r < ra; ++r) {
        rhs.value[r] += ck.chi.row(r).dot(ck.kappa);
        if (loop) rhs.value[r] -= a2 * ck.velocityError[r] + b2 * ck.positionError[r];
      }
    }
    values.psi.push_back(rhs);
  }
}

void backSubstituteWithHandles(const Model& m, double t, const CutSet& cuts, const std::vector<CutKinematics>& cutKin,
                               const std::vector<double>& lambda, const Mat3* baseR, SubchainData& d,
                               SubchainHandles& h)
{
  for (Vec8& f : h.f) f.setZero();
  // a projected handle's in its columns: the touches' lambda side by side
  for (const SubchainHandles::Touch& tc : h.touch) {
    const int rows = cutKin[tc.cut].rows, adr = cuts.cuts()[tc.cut].rowAdr;
    if (tc.column >= 0)
      for (int r = 0; r < rows; ++r) h.f[tc.handle][tc.column + r] = lambda[adr + r];
    else
      h.f[tc.handle].head<6>() += tc.G.leftCols(rows) * Eigen::Map<const Eigen::VectorXd>(lambda.data() + adr, rows);
  }
  if (baseR) {
    const Mat3 RbT = baseR->transpose();
    for (Vec8& f : h.f) f.head<6>() = spatial::turnHalves(RbT, f.head<6>());
  }
  // zeta: the cut loads carried into each joint's equation (eqs. 27-30),
  // along each handle's path
  for (int i = 0; i < h.nh(); ++i) {
    const Vec8 f = h.f[i];
    const Vec8* V = h.Vat(i, 0);
    for (int j : h.path[i])
      for (int r = 0, a = d.vAdr[j]; r < d.vNum[j]; ++r) d.u[a + r] += V[a + r].dot(f);
  }
  solveBaseToTip(m, t, d);
}

void treeCutKinematics(const model::CutJoint& cut, const SubchainData& distal, const BodyKinematics& kin,
                       CutKinematics& ck)
{
  ck.nu = distal.nuCut;
  ck.rows = cut.rows;
  ck.P = distal.Pcut;
  ck.kappa = distal.kappa;
  ck.positionError.setZero();
  ck.velocityError.setZero();
  // chi: orthonormal rows spanning the complement of P in world, mass-center terms (eq. 32)
  if (ck.nu == 1) {
    spatial::orthogonalComplementOfOne(distal.Pcut.col(0), ck.chi);
  } else {
    ck.chi.setZero();
    ck.chi.topRows(ck.rows) = spatial::orthogonalComplement(Mat6x(distal.Pcut.leftCols(ck.nu)));
  }
  const Vec3 cp = cut.parentBody >= 0 ? kin.com[cut.parentBody] : Vec3::Zero();
  ck.S = Shift(kin.com[cut.joint] - cp);
}

void addCutJointLoad(const Model& m, const model::CutJoint& cut, const CutKinematics& ck, AppliedLoads& loads)
{
  const Mat6x P = ck.P.leftCols(ck.nu);
  const Eigen::Map<const Eigen::VectorXd> tau(loads.tau.data() + m.vAdr(cut.joint), ck.nu);
  const Vec6 F = ck.nu == 1 ? Vec6(ck.P.col(0) * (tau[0] / ck.P.col(0).squaredNorm()))
                            : Vec6(P * (P.transpose() * P).ldlt().solve(tau));
  loads.R[cut.joint] += F;
  if (cut.parentBody >= 0) loads.R[cut.parentBody] -= ck.S.shiftForce(F);
}

void cutJointShares(const CutKinematics& ck, const Vec6* childAcceleration, const Vec6* parentAcceleration,
                    Eigen::Matrix<double, 6, 1>& child, Eigen::Matrix<double, 6, 1>& parent)
{
  if (ck.nu == 1) {
    // one free direction: the least squares of P x = a is P.a / P.P
    const double pp = ck.P.col(0).squaredNorm();
    if (childAcceleration) child[0] = ck.P.col(0).dot(*childAcceleration - ck.kappa) / pp;
    if (parentAcceleration) parent[0] = ck.P.col(0).dot(-ck.S.shiftMotion(*parentAcceleration)) / pp;
    return;
  }
  const Mat6x P = ck.P.leftCols(ck.nu);
  const auto ls = (P.transpose() * P).ldlt();
  if (childAcceleration) child.head(ck.nu) = ls.solve(P.transpose() * (*childAcceleration - ck.kappa));
  if (parentAcceleration) parent.head(ck.nu) = ls.solve(P.transpose() * -ck.S.shiftMotion(*parentAcceleration));
}

}  // namespace catena::dynamics
