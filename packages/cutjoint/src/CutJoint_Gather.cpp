#include "CutJoint_Gather.hpp"

#include <algorithm>

#include "Dynamics_StatePartition.hpp"

namespace catena::cutjoint {

void gatherShares(const ParallelSession& session, const model::Model& m, const model::CutSet& cuts,
                  const std::vector<int>& ownedBodies, const std::vector<int>& ownedRowCuts, SharedInstant& x)
{
  if (session.size() == 1) return;
  // a rank's packet: [bodies, their ids, [q; v] share, qdd share, driving
  // force share, row cuts, per cut its id and rows]
  const dynamics::StatePartition share(m, ownedBodies);
  std::vector<double> mine(2 + ownedBodies.size() + share.size() + 2 * share.nv());
  double* p = mine.data();
  *p++ = static_cast<double>(ownedBodies.size());
  for (int k : share.bodies()) *p++ = k;
  share.gather(x.q.data(), x.v.data(), p);
  p += share.size();
  share.gatherSpeeds(x.qdd.data(), p);
  p += share.nv();
  share.gatherSpeeds(x.drive.data(), p);
  p += share.nv();
  *p = static_cast<double>(ownedRowCuts.size());
  for (int c : ownedRowCuts) {
    const model::CutJoint& cut = cuts.cuts()[c];
    mine.push_back(c);
    mine.insert(mine.end(), x.lambda.begin() + cut.rowAdr, x.lambda.begin() + cut.rowAdr + cut.rows);
  }
  std::vector<double> all;
  session.gatherToRoot(mine, all);
  if (session.rank() != 0) return;
  for (const double* c = all.data(); c < all.data() + all.size();) {
    const int nb = static_cast<int>(*c++);
    const dynamics::StatePartition theirs(m, std::vector<int>(c, c + nb));
    c += nb;
    theirs.scatter(c, x.q.data(), x.v.data());
    c += theirs.size();
    theirs.scatterSpeeds(c, x.qdd.data());
    c += theirs.nv();
    theirs.scatterSpeeds(c, x.drive.data());
    c += theirs.nv();
    const int ncut = static_cast<int>(*c++);
    for (int i = 0; i < ncut; ++i) {
      const model::CutJoint& cut = cuts.cuts()[static_cast<int>(*c++)];
      std::copy(c, c + cut.rows, x.lambda.begin() + cut.rowAdr);
      c += cut.rows;
    }
  }
}

}  // namespace catena::cutjoint
