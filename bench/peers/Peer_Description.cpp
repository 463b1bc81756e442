#include "Peer_Description.hpp"

#include <Eigen/Eigenvalues>

namespace catena::bench::peers {

namespace {

Vec3d toArray(const model::Vec3& v) { return {v.x(), v.y(), v.z()}; }

Mat3d toArray(const model::Mat3& R)
{
  Mat3d a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[3 * i + j] = R(i, j);
  return a;
}

}  // namespace

PeerModel describeForPeers(const model::Model& m)
{
  PeerModel pm;
  pm.gravity = toArray(m.gravity());
  pm.bodies.resize(m.nbody());
  for (int k = 0; k < m.nbody(); ++k) {
    if (m.joint(k).type != model::JointType::Revolute)
      throw PeerUnsupported("joint '" + m.joint(k).name + "' is " +
                            model::jointTypeName(m.joint(k).type) +
                            "; the peer benchmark translates revolute joints only");
    // revolute: one coordinate per body, in body order
    if (m.qAdr(k) != k || m.vAdr(k) != k)
      throw PeerUnsupported("joint '" + m.joint(k).name + "': coordinates are not in body order");
    PeerBody& b = pm.bodies[k];
    b.parent = m.parent(k);
    b.mass = m.body(k).mass;
    // Catena's computational frame of a body is its child joint frame Jc
    b.com = toArray(m.comInJointFrame(k));
    b.inertia = toArray(m.inertiaInJointFrame(k));
    Eigen::SelfAdjointEigenSolver<model::Mat3> eig(m.inertiaInJointFrame(k));
    model::Mat3 axes = eig.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    b.principalMoments = toArray(model::Vec3(eig.eigenvalues()));
    b.principalAxes = toArray(axes);
    b.jointR = toArray(m.treePose(k).R);
    b.jointP = toArray(m.treePose(k).p);
  }
  return pm;
}

}  // namespace catena::bench::peers
