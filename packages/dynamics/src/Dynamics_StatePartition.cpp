#include "Dynamics_StatePartition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace catena::dynamics {

StatePartition::StatePartition(const model::Model& m) : StatePartition(m, [&] {
  std::vector<int> all(m.nbody());
  std::iota(all.begin(), all.end(), 0);
  return all;
}())
{
}

StatePartition::StatePartition(const model::Model& m, std::vector<int> bodies) : bodies_(std::move(bodies))
{
  std::sort(bodies_.begin(), bodies_.end());
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i] < 0 || bodies_[i] >= m.nbody() || (i > 0 && bodies_[i] == bodies_[i - 1]))
      throw std::invalid_argument("StatePartition: body " + std::to_string(bodies_[i]) +
                                  " is out of range or listed twice");
  for (int k : bodies_) {
    qAdr_.push_back(nq_);
    vAdr_.push_back(nv_);
    addRun(qRuns_, m.qAdr(k), nq_, m.qNum(k));
    addRun(vRuns_, m.vAdr(k), nv_, m.vNum(k));
    nq_ += m.qNum(k);
    nv_ += m.vNum(k);
  }
  whole_ = nq_ == m.nq() && nv_ == m.nv() && qRuns_.size() <= 1 && vRuns_.size() <= 1;
}

void StatePartition::addRun(std::vector<Run>& runs, int model, int share, int n)
{
  if (n == 0) return;
  if (!runs.empty() && runs.back().model + runs.back().n == model) {
    runs.back().n += n;
    return;
  }
  runs.push_back({model, share, n});
}

void StatePartition::gather(const double* q, const double* v, double* x) const
{
  for (const Run& r : qRuns_) std::copy(q + r.model, q + r.model + r.n, x + r.share);
  gatherSpeeds(v, x + nq_);
}

void StatePartition::scatter(const double* x, double* q, double* v) const
{
  for (const Run& r : qRuns_) std::copy(x + r.share, x + r.share + r.n, q + r.model);
  scatterSpeeds(x + nq_, v);
}

void StatePartition::gatherSpeeds(const double* modelSpeeds, double* out) const
{
  for (const Run& r : vRuns_) std::copy(modelSpeeds + r.model, modelSpeeds + r.model + r.n, out + r.share);
}

void StatePartition::scatterSpeeds(const double* speeds, double* modelSpeeds) const
{
  for (const Run& r : vRuns_) std::copy(speeds + r.share, speeds + r.share + r.n, modelSpeeds + r.model);
}

}  // namespace catena::dynamics
