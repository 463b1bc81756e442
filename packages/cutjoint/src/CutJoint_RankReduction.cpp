#include "CutJoint_RankReduction.hpp"

#include <mpi.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Teuchos_DefaultMpiComm.hpp>

namespace catena::cutjoint::detail {

namespace {

/// Every cut's block is padded to 6 rows (the padding's diagonal 1, its
/// loads 0), so that an element and a merge are fixed-size matrices.
constexpr int kRows = 6;
using Mat6 = Eigen::Matrix<double, kRows, kRows>;
using Mat12 = Eigen::Matrix<double, 2 * kRows, 2 * kRows>;
using Mat6x12 = Eigen::Matrix<double, kRows, 2 * kRows>;
using Vec6 = Eigen::Matrix<double, kRows, 1>;
using Vec12 = Eigen::Matrix<double, 2 * kRows, 1>;
constexpr int kElementDoubles = 2 + 2 * kRows * 2 * kRows + 2 * kRows;
constexpr int kDownTag = 1000;

/// Gamma's part on two interface cuts (either may be -1: none), after the
/// rest was eliminated: S over [left's 6 rows; right's 6 rows] and its right side g.
struct Element {
  int left = -1, right = -1;
  Mat12 S = Mat12::Identity();
  Vec12 g = Vec12::Zero();
};

/// One merge this rank made, at `level` with the rank `partner`: the load of
/// the shared cut from those of the outer ones, lambda_s = y - X [lambda_left; lambda_right].
struct Node {
  int level = 0, partner = 0, shared = -1;
  Mat6x12 X;
  Vec6 y;
};

template <class M>
Eigen::LLT<M> factor(const M& D, int cut)
{
  Eigen::LLT<M> llt(D);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error("Linear Solver: Gamma is not positive definite (the direct solve's elimination over the "
                             "ranks found a non-positive pivot at cut joint " + std::to_string(cut) + ")");
  return llt;
}

/// X <- D^-1 X with D = L L^T, row by row (speed only: 2.5 times Eigen's
/// fixed-size LLT::solve on 6 x 12 here)
template <int kCols>
void cholSolve(const Mat6& L, Eigen::Matrix<double, kRows, kCols>& X)
{
  for (int i = 0; i < kRows; ++i) {
    for (int k = 0; k < i; ++k) X.row(i) -= L(i, k) * X.row(k);
    X.row(i) *= 1.0 / L(i, i);
  }
  for (int i = kRows - 1; i >= 0; --i) {
    for (int k = i + 1; k < kRows; ++k) X.row(i) -= L(k, i) * X.row(k);
    X.row(i) *= 1.0 / L(i, i);
  }
}

}  // namespace

struct RankReduction::Impl {
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, size = 1;
  int left = -1, right = -1;  ///< the cuts shared with rank - 1 and rank + 1
  std::vector<int> local;     ///< the cuts this rank touches: its own ones, then left and right
  std::vector<int> where;     ///< per cut: its row offset in the local matrix, -1 if not touched here
  int interiorRows = 0, localRows = 0;
  std::vector<Node> nodes;
  ~Impl()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (comm != MPI_COMM_NULL && !finalized) MPI_Comm_free(&comm);
  }

  void send(const Element& e, int to, int level) const
  {
    double buf[kElementDoubles];
    buf[0] = e.left;
    buf[1] = e.right;
    std::copy_n(e.S.data(), 4 * kRows * kRows, buf + 2);
    std::copy_n(e.g.data(), 2 * kRows, buf + 2 + 4 * kRows * kRows);
    MPI_Send(buf, kElementDoubles, MPI_DOUBLE, to, level, comm);
  }
  Element receive(int from, int level) const
  {
    double buf[kElementDoubles];
    MPI_Recv(buf, kElementDoubles, MPI_DOUBLE, from, level, comm, MPI_STATUS_IGNORE);
    Element e;
    e.left = static_cast<int>(buf[0]);
    e.right = static_cast<int>(buf[1]);
    std::copy_n(buf + 2, 4 * kRows * kRows, e.S.data());
    std::copy_n(buf + 2 + 4 * kRows * kRows, 2 * kRows, e.g.data());
    return e;
  }
  /// a on [a.left, s], b on [s, b.right]: their sum with s eliminated
  Element merge(const Element& a, const Element& b, int level, int partner)
  {
    if (a.right != b.left) throw std::logic_error("RankReduction: neighbouring elements share no interface");
    constexpr int r = kRows;
    Node node;
    node.level = level;
    node.partner = partner;
    node.shared = a.right;
    // the shared cut's block, its coupling to the outer cuts [left, right], theirs
    const Mat6 Mss = a.S.bottomRightCorner<r, r>() + b.S.topLeftCorner<r, r>();
    Mat6x12 Mso;
    Mso.leftCols<r>() = a.S.bottomLeftCorner<r, r>();
    Mso.rightCols<r>() = b.S.topRightCorner<r, r>();
    Mat12 Moo = Mat12::Zero();
    Moo.topLeftCorner<r, r>() = a.S.topLeftCorner<r, r>();
    Moo.bottomRightCorner<r, r>() = b.S.bottomRightCorner<r, r>();
    const Vec6 gs = a.g.tail<r>() + b.g.head<r>();
    Vec12 go;
    go.head<r>() = a.g.head<r>();
    go.tail<r>() = b.g.tail<r>();
    Element e;
    e.left = a.left;
    e.right = b.right;
    const Mat6 L = factor(Mss, a.right).matrixL();
    node.X = Mso;
    node.y = gs;
    cholSolve(L, node.X);
    cholSolve(L, node.y);
    e.S.noalias() = Moo - Mso.transpose() * node.X;
    e.g.noalias() = go - Mso.transpose() * node.y;
    nodes.push_back(node);
    return e;
  }
};

RankReduction::RankReduction(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RankReduction::~RankReduction() = default;

std::unique_ptr<RankReduction> RankReduction::plan(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                                                   const Teuchos::RCP<const Teuchos::Comm<int>>& comm)
{
  const int size = comm->getSize();
  const auto mpi = Teuchos::rcp_dynamic_cast<const Teuchos::MpiComm<int>>(comm);
  if (size == 1 || mpi.is_null() || cuts.hasLoops()) return nullptr;
  const MPI_Comm raw = *mpi->getRawMpiComm();
  // the cuts each rank touches, known to all
  std::vector<int> mine;
  for (const auto& b : values.gamma) mine.insert(mine.end(), {b.rowCut, b.colCut});
  for (const auto& p : values.psi) mine.push_back(p.cut);
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, raw);
  for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<int> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, MPI_INT, all.data(), counts.data(), displs.data(), MPI_INT, raw);
  const int nc = static_cast<int>(cuts.cuts().size());
  std::vector<std::vector<int>> touchers(nc);
  for (int r = 0; r < size; ++r)
    for (int i = 0; i < counts[r]; ++i) touchers.at(all[displs[r] + i]).push_back(r);
  // every cut on one rank, or on two neighbours, each rank sharing at most
  // one cut with each neighbour (the same decision on every rank)
  std::vector<int> left(size, -1), right(size, -1);
  bool ok = true;
  for (int c = 0; c < nc && ok; ++c) {
    const std::vector<int>& t = touchers[c];
    if (t.empty() || t.size() > 2 || cuts.cuts()[c].rows > kRows) ok = false;
    else if (t.size() == 2) {
      if (t[1] != t[0] + 1 || right[t[0]] >= 0 || left[t[1]] >= 0) ok = false;
      else right[t[0]] = left[t[1]] = c;
    }
  }
  if (!ok) return nullptr;
  auto impl = std::make_unique<Impl>();
  impl->rank = comm->getRank();
  impl->size = size;
  impl->left = left[impl->rank];
  impl->right = right[impl->rank];
  for (int c : mine)
    if (c != impl->left && c != impl->right) impl->local.push_back(c);
  for (int c : {impl->left, impl->right})
    if (c >= 0) impl->local.push_back(c);
  impl->where.assign(nc, -1);
  for (int c : impl->local) {
    if (c != impl->left && c != impl->right) impl->interiorRows += cuts.cuts()[c].rows;
    impl->where[c] = impl->localRows;
    impl->localRows += cuts.cuts()[c].rows;
  }
  MPI_Comm_dup(raw, &impl->comm);
  return std::unique_ptr<RankReduction>(new RankReduction(std::move(impl)));
}

void RankReduction::solve(const model::CutSet& cuts, const dynamics::CutSystemValues& values,
                          std::vector<double>& lambda)
{
  Impl& d = *impl_;
  // this rank's element: its blocks, the cuts it touches alone eliminated
  const int n = d.localRows, ni = d.interiorRows, nb = n - ni;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(n);
  for (const auto& b : values.gamma) {
    const int rr = cuts.cuts()[b.rowCut].rows, rc = cuts.cuts()[b.colCut].rows;
    const double* v = values.value(b);
    for (int i = 0; i < rr; ++i)
      for (int j = 0; j < rc; ++j) K(d.where[b.rowCut] + i, d.where[b.colCut] + j) += *v++;
  }
  for (const auto& p : values.psi) psi.segment(d.where[p.cut], cuts.cuts()[p.cut].rows) += p.value.head(cuts.cuts()[p.cut].rows);
  Eigen::MatrixXd Xi, Sb;
  Eigen::VectorXd yi, gb;
  if (ni > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt = factor(Eigen::MatrixXd(K.topLeftCorner(ni, ni)), d.local[0]);
    // (Eigen's triangular solve binds a reference to the data of an empty
    // right-hand side: UBSan's report; a rank without boundary rows has one)
    Xi = nb > 0 ? Eigen::MatrixXd(llt.solve(K.topRightCorner(ni, nb))) : Eigen::MatrixXd(ni, 0);
    yi = llt.solve(psi.head(ni));
    Sb = K.bottomRightCorner(nb, nb) - K.bottomLeftCorner(nb, ni) * Xi;
    gb = psi.tail(nb) - K.bottomLeftCorner(nb, ni) * yi;
  } else {
    Sb = K;
    gb = psi;
  }
  // [left; right], each padded to 6 rows
  Element e;
  e.left = d.left;
  e.right = d.right;
  const int nl = d.left >= 0 ? cuts.cuts()[d.left].rows : 0, nr = nb - nl;
  e.S.block(0, 0, nl, nl) = Sb.topLeftCorner(nl, nl);
  e.S.block(0, kRows, nl, nr) = Sb.topRightCorner(nl, nr);
  e.S.block(kRows, 0, nr, nl) = Sb.bottomLeftCorner(nr, nl);
  e.S.block(kRows, kRows, nr, nr) = Sb.bottomRightCorner(nr, nr);
  e.g.segment(0, nl) = gb.head(nl);
  e.g.segment(kRows, nr) = gb.tail(nr);
  // up the tree of ranks: at stride s, rank r (a multiple of 2s) takes in
  // the element of rank r + s, which then waits for its interface's loads
  d.nodes.clear();
  int sentAt = -1, level = 0;
  for (int stride = 1; stride < d.size; stride *= 2, ++level) {
    if (d.rank % (2 * stride) == stride) {
      d.send(e, d.rank - stride, level);
      sentAt = level;
      break;
    }
    if (d.rank + stride < d.size) e = d.merge(e, d.receive(d.rank + stride, level), level, d.rank + stride);
  }
  if (sentAt < 0 && (e.left >= 0 || e.right >= 0)) throw std::logic_error("RankReduction: the root keeps interface cuts");
  // and down: each merge's shared cut from its outer ones
  Vec12 outer = Vec12::Zero();
  if (sentAt >= 0)
    MPI_Recv(outer.data(), 2 * kRows, MPI_DOUBLE, d.rank - (1 << sentAt), kDownTag + sentAt, d.comm, MPI_STATUS_IGNORE);
  for (auto it = d.nodes.rbegin(); it != d.nodes.rend(); ++it) {
    const Node& nd = *it;
    const Vec6 shared = nd.y - nd.X * outer;
    Vec12 toPartner;
    toPartner.head<kRows>() = shared;
    toPartner.tail<kRows>() = outer.tail<kRows>();
    MPI_Send(toPartner.data(), 2 * kRows, MPI_DOUBLE, nd.partner, kDownTag + nd.level, d.comm);
    outer.tail<kRows>() = shared;
  }
  // the rank's own cuts
  Eigen::VectorXd xb(nb), x(n);
  xb << outer.head(nl), outer.segment(kRows, nr);
  if (ni > 0) x.head(ni) = yi - Xi * xb;
  x.tail(nb) = xb;
  for (int c : d.local)
    std::copy_n(x.data() + d.where[c], cuts.cuts()[c].rows, lambda.begin() + cuts.cuts()[c].rowAdr);
}

}  // namespace catena::cutjoint::detail
