#include "Catena_Poses.hpp"

#include <algorithm>

#include <Eigen/Geometry>

namespace catena::component {

using model::Mat3;
using model::Vec3;

namespace {

/// (w, x, y, z) of R, w >= 0
void quaternion(const Mat3& R, double* out)
{
  Eigen::Quaterniond q(R);
  q.normalize();
  const double s = q.w() < 0.0 ? -1.0 : 1.0;
  out[0] = s * q.w();
  out[1] = s * q.x();
  out[2] = s * q.y();
  out[3] = s * q.z();
}

constexpr int kLine = 2, kHexahedron = 9;  // XDMF's Mixed topology codes

}  // namespace

PoseOutput::PoseOutput(const model::Model& m, const model::CutSet* cuts, const std::vector<Vec3>& visualSize)
    : m_(m)
{
  const int n = m.nbody();
  // frames of the cut joints (tree and loop) of a hybrid run, else of the loop joints
  auto addLoop = [&](const model::LoopJoint& l) {
    frameNames_.push_back(l.joint.name);
    jointFrames_.push_back({l.joint.parent, l.parentFrame});
    jointFrames_.push_back({l.joint.child, l.childFrame});
  };
  if (cuts) {
    for (const model::CutJoint& c : cuts->cuts()) {
      if (c.isLoop()) {
        addLoop(m.loopJoints()[c.loop]);
      } else {
        frameNames_.push_back(c.name);
        jointFrames_.push_back({m.parent(c.joint), m.treePose(c.joint)});
        jointFrames_.push_back({c.joint, model::Pose{}});
      }
    }
  } else {
    for (const model::LoopJoint& l : m.loopJoints()) addLoop(l);
  }
  for (int k = 0; k < n; ++k)
    if (m.parent(k) >= 0) childJoints_.push_back({m.parent(k), m.treePose(k)});

  // box sizes: the deck's, else 0.2 of the body's largest offset (joints, mass center)
  std::vector<double> reach(n, 0.0);
  for (int k = 0; k < n; ++k) {
    reach[k] = m.comInJointFrame(k).norm();
    for (int c : m.children(k)) reach[k] = std::max(reach[k], m.treePose(c).p.norm());
  }
  for (const model::LoopJoint& l : m.loopJoints()) {
    if (l.joint.parent >= 0) reach[l.joint.parent] = std::max(reach[l.joint.parent], l.parentFrame.p.norm());
    reach[l.joint.child] = std::max(reach[l.joint.child], l.childFrame.p.norm());
  }
  double sum = 0.0;
  int positive = 0;
  for (double r : reach)
    if (r > 0.0) sum += r, ++positive;
  const double fallback = positive > 0 ? sum / positive : 0.5;
  half_.resize(n);
  for (int k = 0; k < n; ++k) {
    const bool given = k < static_cast<int>(visualSize.size()) && visualSize[k].minCoeff() > 0.0;
    half_[k] = given ? Vec3(0.5 * visualSize[k]) : Vec3::Constant(0.1 * (reach[k] > 0.0 ? reach[k] : fallback));
  }
  npoints_ = 2 * n + static_cast<int>(childJoints_.size() + jointFrames_.size()) + 8 * n;
}

Vec3 PoseOutput::framePosition(const Frame& f, const dynamics::BodyKinematics& kin) const
{
  return f.body < 0 ? f.pose.p : Vec3(kin.o[f.body] + kin.R[f.body] * f.pose.p);
}

Mat3 PoseOutput::frameRotation(const Frame& f, const dynamics::BodyKinematics& kin) const
{
  return f.body < 0 ? f.pose.R : Mat3(kin.R[f.body] * f.pose.R);
}

void PoseOutput::define(results::ResultsWriter& w)
{
  using results::Layout;
  const int n = m_.nbody(), nf = static_cast<int>(frameNames_.size());
  position_ = w.defineSeries("poses/position", 3 * n, "world position of each body frame's origin, body k in columns 3k..3k+2 (model order)", "m", Layout::Matrix);
  orientation_ = w.defineSeries("poses/orientation", 4 * n, "orientation of each body frame in the world, unit quaternion (w, x, y, z), w >= 0, body k in columns 4k..4k+3", "", Layout::Matrix);
  com_ = w.defineSeries("poses/com", 3 * n, "world position of each body's mass center, body k in columns 3k..3k+2", "m", Layout::Matrix);
  if (nf > 0) {
    framePos_ = w.defineSeries("poses/joint_frames/position", 6 * nf, "world origins of the parent frame Jp and the child frame Jc of each joint of /poses/joint_frames/names: joint i in columns 6i..6i+2 (Jp), 6i+3..6i+5 (Jc)", "m", Layout::Matrix);
    frameRot_ = w.defineSeries("poses/joint_frames/orientation", 8 * nf, "orientations of Jp and Jc in the world, unit quaternions (w, x, y, z): joint i in columns 8i..8i+3 (Jp), 8i+4..8i+7 (Jc)", "", Layout::Matrix);
    w.writeLabels("poses/joint_frames/names", frameNames_, "the cut joints and loop-closing joints whose frames are in /poses/joint_frames");
  }
  points_ = w.defineSeries("visual/points", 3 * npoints_, "points of the geometry of /visual/topology, world, point i in columns 3i..3i+2", "m", Layout::Matrix);

  // topology: XDMF Mixed cells, lines {2, 2, a, b} and hexahedra {9, eight points}
  const int o = 0, com = n, jp = 2 * n, frames = jp + static_cast<int>(childJoints_.size()),
            box = frames + static_cast<int>(jointFrames_.size());
  std::vector<int> topology, cellBody;
  auto line = [&](int a, int b, int body) {
    topology.insert(topology.end(), {kLine, 2, a, b});
    cellBody.push_back(body);
  };
  int childJoint = 0;
  std::vector<int> jpOf(n, -1);
  for (int k = 0; k < n; ++k)
    if (m_.parent(k) >= 0) jpOf[k] = jp + childJoint++;
  for (int k = 0; k < n; ++k) {
    for (int c : m_.children(k)) line(o + k, jpOf[c], k);
    if (m_.children(k).empty()) line(o + k, com + k, k);
  }
  for (std::size_t f = 0; f < jointFrames_.size(); ++f)
    if (jointFrames_[f].body >= 0) line(o + jointFrames_[f].body, frames + static_cast<int>(f), jointFrames_[f].body);
  for (int k = 0; k < n; ++k) {
    topology.push_back(kHexahedron);
    for (int c = 0; c < 8; ++c) topology.push_back(box + 8 * k + c);
    cellBody.push_back(k);
  }
  const auto cells = static_cast<unsigned long long>(cellBody.size());
  w.writeTable("visual/topology", topology, {topology.size()},
               "XDMF Mixed topology of the geometry: per cell its type (2 line, then its point count; 9 "
               "hexahedron) and its points in /visual/points; " + std::to_string(cells) + " cells");
  w.writeTable("visual/cell_body", cellBody, {cells}, "model body index of each cell of /visual/topology");
  std::vector<double> size;
  for (const Vec3& h : half_) size.insert(size.end(), {2 * h[0], 2 * h[1], 2 * h[2]});
  w.writeTable("visual/box_size", size, {static_cast<unsigned long long>(n), 3},
               "edges of the box at each body's mass center, body axes");
}

void PoseOutput::set(results::ResultsWriter& w, const dynamics::BodyKinematics& kin)
{
  const int n = m_.nbody();
  buf_.resize(std::max({4 * n, 3 * npoints_, 8 * static_cast<int>(frameNames_.size())}));
  for (int k = 0; k < n; ++k) {
    const Vec3 x = kin.pointPosition(m_, k, Vec3::Zero());
    std::copy(x.data(), x.data() + 3, buf_.begin() + 3 * k);
  }
  w.set(position_, buf_.data());
  for (int k = 0; k < n; ++k) quaternion(kin.bodyRotation(m_, k), buf_.data() + 4 * k);
  w.set(orientation_, buf_.data());
  for (int k = 0; k < n; ++k) std::copy(kin.com[k].data(), kin.com[k].data() + 3, buf_.begin() + 3 * k);
  w.set(com_, buf_.data());
  if (framePos_ >= 0) {
    const std::size_t nf = frameNames_.size();
    for (std::size_t i = 0; i < 2 * nf; ++i) {
      const Vec3 x = framePosition(jointFrames_[i], kin);
      std::copy(x.data(), x.data() + 3, buf_.begin() + 3 * i);
    }
    w.set(framePos_, buf_.data());
    for (std::size_t i = 0; i < 2 * nf; ++i) quaternion(frameRotation(jointFrames_[i], kin), buf_.data() + 4 * i);
    w.set(frameRot_, buf_.data());
  }

  // the geometry's points, in the order of define()
  double* p = buf_.data();
  auto put = [&](const Vec3& x) {
    p[0] = x[0], p[1] = x[1], p[2] = x[2];
    p += 3;
  };
  for (int k = 0; k < n; ++k) put(kin.o[k]);
  for (int k = 0; k < n; ++k) put(kin.com[k]);
  for (const Frame& f : childJoints_) put(framePosition(f, kin));
  for (const Frame& f : jointFrames_) put(framePosition(f, kin));
  static const double corner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                      {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int k = 0; k < n; ++k) {
    const Mat3 R = kin.bodyRotation(m_, k);
    for (const auto& c : corner) put(kin.com[k] + R * Vec3(c[0] * half_[k][0], c[1] * half_[k][1], c[2] * half_[k][2]));
  }
  w.set(points_, buf_.data());
}

}  // namespace catena::component
