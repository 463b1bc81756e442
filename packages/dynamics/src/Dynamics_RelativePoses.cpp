#include "Dynamics_RelativePoses.hpp"

#include "Dynamics_Recursive.hpp"

namespace catena::dynamics {

void computeRelativePoses(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& rel)
{
  // the base is the frame: at its origin, unturned, held still
  const int k0 = d.body[0];
  rel.R[k0].setIdentity();
  rel.com[k0].setZero();
  rel.o[k0] = -m.comInJointFrame(k0);
  rel.V[k0].setZero();
  computeKinematics(m, q, v, d, rel, kFormPoses | kTwists, -1, 1);
}

void relativeToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, const Vec3& wb,
                     const Vec3& vb, BodyKinematics& world)
{
  const Vec3 r = rel.com[k];
  const Vec3 w = wb + rel.V[k].head<3>(), v = vb + wb.cross(r) + rel.V[k].tail<3>();
  world.R[k].noalias() = Rb * rel.R[k];
  world.o[k] = comb + Rb * rel.o[k];
  world.com[k] = comb + Rb * r;
  world.V[k].head<3>() = Rb * w;
  world.V[k].tail<3>() = Rb * v;
}

void baseFrameToWorld(const SubchainData& d, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb,
                      BodyKinematics& world)
{
  for (int j = 1; j < d.nbody; ++j) relativeToWorld(d.body[j], rel, Rb, comb, Vec3::Zero(), Vec3::Zero(), world);
}

}  // namespace catena::dynamics
