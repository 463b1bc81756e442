// MuJoCo (Debian libmujoco-dev 2.2.2): the model as MJCF, one <body> per
// body with a hinge about its frame's z axis, the mass properties in
// <inertial>. One evaluation is mj_forward, which forms and factors the
// joint-space mass matrix (sparse LDL over the tree; dense for a chain).
//
// Debian's tinyxml2 rejects XML nested deeper than about 100 elements, so a
// deep tree is written as pieces: where a file's nesting reaches
// kBodiesPerFile, the child subtree moves to its own file, pulled in with
// <include> (nested includes are allowed; each file is included once).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <mujoco/mujoco.h>

#include "Peer_Engine.hpp"

namespace catena::bench::peers {

namespace {

constexpr int kBodiesPerFile = 40;

// unit quaternion (w, x, y, z) of a rotation matrix
std::array<double, 4> quaternionOf(const Mat3d& R)
{
  auto r = [&](int i, int j) { return R[3 * i + j]; };
  const double tr = r(0, 0) + r(1, 1) + r(2, 2);
  std::array<double, 4> q;
  if (tr > 0.0) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q = {0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s};
  } else if (r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));
    q = {(r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s};
  } else if (r(1, 1) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(1, 1) - r(0, 0) - r(2, 2));
    q = {(r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r(2, 2) - r(0, 0) - r(1, 1));
    q = {(r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s};
  }
  return q;
}

// writes the MJCF of a model as main.xml plus include pieces in one folder
class MjcfWriter {
public:
  MjcfWriter(const PeerModel& model, std::filesystem::path dir) : model_(model), dir_(std::move(dir))
  {
    children_.resize(model.nbody());
    for (int k = 0; k < model.nbody(); ++k)
      if (model.bodies[k].parent >= 0) children_[model.bodies[k].parent].push_back(k);
  }

  std::filesystem::path write()
  {
    std::ostringstream os;
    os.precision(17);
    const Vec3d& g = model_.gravity;
    os << "<mujoco model=\"catena-peer\">\n"
       << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
       << "<option gravity=\"" << g[0] << ' ' << g[1] << ' ' << g[2] << "\">"
       << "<flag contact=\"disable\"/></option>\n<worldbody>\n";
    for (int k = 0; k < model_.nbody(); ++k)
      if (model_.bodies[k].parent < 0) body(k, 0, os);
    os << "</worldbody>\n</mujoco>\n";
    return save("main.xml", os.str());
  }

private:
  void body(int k, int depth, std::ostream& os)
  {
    const PeerBody& b = model_.bodies[k];
    const std::array<double, 4> quat = quaternionOf(b.jointR);
    // at q = 0 the body frame is the joint frame Jp
    os << "<body name=\"b" << k << "\" pos=\"" << b.jointP[0] << ' ' << b.jointP[1] << ' ' << b.jointP[2]
       << "\" quat=\"" << quat[0] << ' ' << quat[1] << ' ' << quat[2] << ' ' << quat[3] << "\">\n"
       << "<joint name=\"j" << k << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\"/>\n"
       << "<inertial pos=\"" << b.com[0] << ' ' << b.com[1] << ' ' << b.com[2] << "\" mass=\"" << b.mass
       << "\" fullinertia=\"" << b.inertia[0] << ' ' << b.inertia[4] << ' ' << b.inertia[8] << ' '
       << b.inertia[1] << ' ' << b.inertia[2] << ' ' << b.inertia[5] << "\"/>\n";
    for (int c : children_[k]) {
      if (depth + 1 < kBodiesPerFile) {
        body(c, depth + 1, os);
        continue;
      }
      // too deep for one file: the subtree of c goes to its own piece
      std::ostringstream piece;
      piece.precision(17);
      piece << "<mujoco>\n";
      body(c, 0, piece);
      piece << "</mujoco>\n";
      const std::string name = "piece" + std::to_string(c) + ".xml";
      save(name, piece.str());
      os << "<include file=\"" << name << "\"/>\n";
    }
    os << "</body>\n";
  }

  std::filesystem::path save(const std::string& name, const std::string& text)
  {
    const std::filesystem::path path = dir_ / name;
    std::ofstream f(path);
    f << text;
    if (!f) throw std::runtime_error("MuJoCo peer: cannot write " + path.string());
    return path;
  }

  const PeerModel& model_;
  std::filesystem::path dir_;
  std::vector<std::vector<int>> children_;
};

class MuJoCoPeer : public PeerEngine {
public:
  explicit MuJoCoPeer(const PeerModel& model)
  {
    char tmpl[] = "/tmp/catena-mujoco-XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("MuJoCo peer: cannot create a folder in /tmp");
    const std::filesystem::path dir(tmpl);
    char error[1000] = "";
    const std::filesystem::path main = MjcfWriter(model, dir).write();
    m_ = mj_loadXML(main.c_str(), nullptr, error, sizeof error);
    std::filesystem::remove_all(dir);
    if (!m_) throw std::runtime_error(std::string("MuJoCo peer: mj_loadXML: ") + error);
    d_ = mj_makeData(m_);
    // Catena body k -> MuJoCo coordinate and speed of joint "j<k>"
    for (int k = 0; k < model.nbody(); ++k) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, ("j" + std::to_string(k)).c_str());
      if (j < 0) throw std::runtime_error("MuJoCo peer: joint j" + std::to_string(k) + " missing");
      qadr_.push_back(m_->jnt_qposadr[j]);
      vadr_.push_back(m_->jnt_dofadr[j]);
    }
  }
  MuJoCoPeer(const MuJoCoPeer&) = delete;
  MuJoCoPeer& operator=(const MuJoCoPeer&) = delete;
  ~MuJoCoPeer() override
  {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }

  void setState(const double* q, const double* qdot) override
  {
    for (size_t k = 0; k < qadr_.size(); ++k) {
      d_->qpos[qadr_[k]] = q[k];
      d_->qvel[vadr_[k]] = qdot[k];
    }
  }

  void forwardDynamics(double* qdd) override
  {
    mj_forward(m_, d_);
    for (size_t k = 0; k < vadr_.size(); ++k) qdd[k] = d_->qacc[vadr_[k]];
  }

private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> qadr_, vadr_;
};

}  // namespace

std::unique_ptr<PeerEngine> makeMuJoCoPeer(const PeerModel& model)
{
  return std::make_unique<MuJoCoPeer>(model);
}

}  // namespace catena::bench::peers
