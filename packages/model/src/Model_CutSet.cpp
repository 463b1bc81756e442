#include "Model_CutSet.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/cuthill_mckee_ordering.hpp>

namespace catena::model {

CutSet CutSet::none(const Model& m)
{
  CutSet s;
  s.build(m, std::vector<bool>(m.nbody(), false));
  return s;
}

CutSet CutSet::all(const Model& m)
{
  CutSet s;
  std::vector<bool> cut(m.nbody(), true);
  for (int k = 0; k < m.nbody(); ++k) cut[k] = !m.isPrescribed(k);
  s.build(m, cut);
  return s;
}

CutSet CutSet::joints(const Model& m, std::vector<int> list)
{
  std::vector<bool> cut(m.nbody(), false);
  for (int k : list) {
    if (k < 0 || k >= m.nbody()) throw std::invalid_argument("cut joint index " + std::to_string(k) + " is out of range");
    if (m.isPrescribed(k))
      throw std::invalid_argument("joint '" + m.joint(k).name +
                                  "' has specified motion and cannot be a cut joint");
    cut[k] = true;
  }
  CutSet s;
  s.build(m, cut);
  return s;
}

CutSet CutSet::balanced(const Model& m, int subchains, double handleCost, double poseCost)
{
  const int n = m.nbody();
  if (subchains < 1) throw std::invalid_argument("the number of subchains must be at least 1");
  subchains = std::min(subchains, n);
  // work of a body: its own sweep plus its joint's speeds
  std::vector<double> w(n);
  double total = 0.0;
  for (int k = 0; k < n; ++k) total += (w[k] = 1.0 + m.vNum(k) / 6.0);
  // bodies from the root to each body's parent: the path a subchain based
  // there forms its base's parent's state along (parents come first)
  std::vector<double> above(n, 0.0);
  for (int k = 0; k < n; ++k) above[k] = m.parent(k) < 0 ? 0.0 : above[m.parent(k)] + 1.0;
  int roots = 0;
  for (int k = 0; k < n; ++k) roots += m.parent(k) < 0 ? 1 : 0;
  const int wanted = std::max(0, subchains - roots);
  // The work of a subchain: its bodies' work, times (1 + handleCost) if it
  // has distal cuts (its handle pass), plus poseCost per proximal body. A
  // greedy tip-to-base sweep cuts a subtree off once its work reaches the
  // goal; the goal is bisected until the subchains left at the roots carry
  // as much as the cut ones.
  std::vector<bool> cut;
  std::vector<double> acc;
  std::vector<char> below;  // a cut inside the body's uncut subtree
  auto work = [&](int k) { return acc[k] * (1.0 + (below[k] ? handleCost : 0.0)) + poseCost * above[k]; };
  auto sweep = [&](double goal) {
    cut.assign(n, false);
    acc = w;
    below.assign(n, 0);
    int made = 0;
    for (int k = n - 1; k >= 0; --k) {
      const int p = m.parent(k);
      if (p < 0) continue;
      if (made < wanted && work(k) >= goal && !m.isPrescribed(k)) {
        cut[k] = true;
        below[p] = 1;
        ++made;
      } else {
        acc[p] += acc[k];
        below[p] = below[p] || below[k];
      }
    }
    double rootWork = 0.0;
    for (int k = 0; k < n; ++k)
      if (m.parent(k) < 0) rootWork = std::max(rootWork, work(k));
    return std::make_pair(made, rootWork);
  };
  double lo = 0.0, hi = total * (1.0 + handleCost) + poseCost * n;
  for (int it = 0; it < 60 && wanted > 0; ++it) {
    const double goal = 0.5 * (lo + hi);
    const auto [made, rootWork] = sweep(goal);
    // too few cuts: the goal is too large; too much left at the roots: too small
    if (made < wanted || rootWork < goal)
      hi = goal;
    else
      lo = goal;
  }
  sweep(wanted > 0 ? lo : hi);
  CutSet s;
  s.build(m, cut);
  return s;
}

void CutSet::build(const Model& m, const std::vector<bool>& isCut)
{
  const int n = m.nbody();
  subchain_of_.assign(n, -1);
  cut_at_.assign(n, -1);
  subchains_.clear();
  cuts_.clear();
  for (int k = 0; k < n; ++k) {
    const int p = m.parent(k);
    if (isCut[k]) {
      CutJoint c;
      c.joint = k;
      c.parentBody = p;
      c.proximal = p >= 0 ? subchain_of_[p] : -1;
      c.distal = static_cast<int>(subchains_.size());
      c.child = k;
      c.rows = 6 - m.vNum(k);
      c.name = m.joint(k).name;
      cut_at_[k] = static_cast<int>(cuts_.size());
      subchains_.emplace_back();
      subchains_.back().baseCut = cut_at_[k];
      if (c.proximal >= 0) subchains_[c.proximal].distalCuts.push_back(cut_at_[k]);
      cuts_.push_back(c);
      subchain_of_[k] = c.distal;
    } else if (p >= 0) {
      subchain_of_[k] = subchain_of_[p];
    } else {
      // each tree on ground is a grounded subchain of its own
      subchain_of_[k] = static_cast<int>(subchains_.size());
      subchains_.emplace_back();
    }
    subchains_[subchain_of_[k]].bodies.push_back(k);
  }
  // loop-closing joints: always cut, touching the subchains of both bodies
  loop_cut_at_.clear();
  for (std::size_t l = 0; l < m.loopJoints().size(); ++l) {
    const Joint& j = m.loopJoints()[l].joint;
    CutJoint c;
    c.loop = static_cast<int>(l);
    c.child = j.child;
    c.parentBody = j.parent;
    c.distal = subchain_of_[j.child];
    c.proximal = j.parent >= 0 ? subchain_of_[j.parent] : -1;
    c.rows = m.loopJoints()[l].rows;  // 6 - nu, or a planar loop's in-plane rows (Model_PlanarLoops.hpp)
    c.name = j.name;
    const int index = static_cast<int>(cuts_.size());
    loop_cut_at_.push_back(index);
    subchains_[c.distal].loopCuts.push_back(index);
    if (c.proximal >= 0 && c.proximal != c.distal) subchains_[c.proximal].loopCuts.push_back(index);
    cuts_.push_back(c);
  }
  numberRows();
}

void CutSet::numberRows()
{
  rows_ = 0;
  for (CutJoint& c : cuts_) {
    c.rowAdr = rows_;
    rows_ += c.rows;
  }
}

std::vector<std::vector<int>> CutSet::couplings() const
{
  // cuts touching a subchain couple with each other through its handles (eq. 34)
  std::vector<std::vector<int>> adj(cuts_.size());
  for (const Subchain& s : subchains_) {
    std::vector<int> touching = s.distalCuts;
    touching.insert(touching.end(), s.loopCuts.begin(), s.loopCuts.end());
    if (s.baseCut >= 0) touching.push_back(s.baseCut);
    for (int a : touching)
      for (int b : touching) adj[a].push_back(b);
  }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return adj;
}

void CutSet::orderReverseCuthillMcKee()
{
  const int nc = static_cast<int>(cuts_.size());
  if (nc < 3) return;
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  Graph g(nc);
  const auto adj = couplings();
  for (int a = 0; a < nc; ++a)
    for (int b : adj[a])
      if (b > a) boost::add_edge(a, b, g);
  std::vector<Graph::vertex_descriptor> order(nc);
  boost::cuthill_mckee_ordering(g, order.rbegin());  // reversed: RCM
  std::vector<int> newIndex(nc);
  std::vector<CutJoint> renumbered(nc);
  for (int i = 0; i < nc; ++i) {
    renumbered[i] = cuts_[order[i]];
    newIndex[order[i]] = i;
  }
  cuts_ = renumbered;
  for (Subchain& s : subchains_) {
    if (s.baseCut >= 0) s.baseCut = newIndex[s.baseCut];
    for (int& c : s.distalCuts) c = newIndex[c];
    for (int& c : s.loopCuts) c = newIndex[c];
  }
  for (int& c : cut_at_)
    if (c >= 0) c = newIndex[c];
  for (int& c : loop_cut_at_) c = newIndex[c];
  numberRows();
}

int CutSet::bandwidth() const
{
  const auto adj = couplings();
  int bw = 0;
  for (int a = 0; a < static_cast<int>(cuts_.size()); ++a)
    for (int b : adj[a]) {
      // farthest entry of the block pair from the diagonal
      const int lo = std::min(cuts_[a].rowAdr, cuts_[b].rowAdr);
      const int hi = std::max(cuts_[a].rowAdr + cuts_[a].rows, cuts_[b].rowAdr + cuts_[b].rows) - 1;
      bw = std::max(bw, hi - lo);
    }
  return bw;
}

int CutSet::blockCount() const
{
  int n = 0;
  for (const auto& a : couplings()) n += static_cast<int>(a.size());
  return n;
}

}  // namespace catena::model
