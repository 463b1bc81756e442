#include "Decks_Urdf.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>

#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"
#include "Model_Model.hpp"
#include "Model_Text.hpp"

#ifdef CATENA_HAVE_URDFDOM
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#endif

namespace catena::decks {

using model::Mat3;
using model::Vec3;

namespace {

std::string num(double x)
{
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x == 0.0 ? 0.0 : x);  // no "-0"
  return buf;
}

/// a value as a message shows it
std::string shown(double x)
{
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string array(std::initializer_list<double> v)
{
  std::string s = "{";
  for (double x : v) s += (s.size() > 1 ? ", " : "") + num(x);
  return s + "}";
}

std::string vec(const Vec3& v) { return array({v[0], v[1], v[2]}); }

/// Rotation vector (axis times angle) of R.
Vec3 rotationVector(const Mat3& R)
{
  const Eigen::AngleAxisd a(R);
  const Vec3 v = a.axis() * a.angle();
  return v.norm() < 1e-15 ? Vec3::Zero() : v;
}

struct Param {
  std::string name, type, value;
};

void writeParams(std::ostringstream& out, const std::vector<Param>& ps, const std::string& indent)
{
  for (const Param& p : ps)
    out << indent << "<Parameter name=\"" << p.name << "\" type=\"" << p.type << "\" value=\"" << model::xmlEscaped(p.value)
        << "\"/>\n";
}

}  // namespace

#ifdef CATENA_HAVE_URDFDOM

namespace {

/// urdfdom's messages (console_bridge), kept instead of printed
class Collect : public console_bridge::OutputHandler {
public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override
  {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

struct Transform {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Transform then(const Transform& b) const { return {R * b.R, p + R * b.p}; }
};

Transform pose(const urdf::Pose& u)
{
  Transform t;
  const Eigen::Quaterniond q(u.rotation.w, u.rotation.x, u.rotation.y, u.rotation.z);
  t.R = q.normalized().toRotationMatrix();
  t.p = Vec3(u.position.x, u.position.y, u.position.z);
  return t;
}

class Converter {
public:
  Converter(const std::string& path, const urdf::ModelInterface& robot) : path_(path), robot_(robot) {}

  [[noreturn]] void fail(const std::string& what) const { throw DeckError(path_ + ": URDF: " + what); }

  std::string run()
  {
    const urdf::LinkConstSharedPtr root = robot_.getRoot();
    if (!root) fail("<robot name=\"" + robot_.getName() + "\"> has no root link");
    // the root link is ground; its children hang from the world frame
    visited_.push_back(root->name);
    children(*root, "ground", Transform{});
    std::string unreached;
    for (const auto& [name, link] : robot_.links_)
      if (std::find(visited_.begin(), visited_.end(), name) == visited_.end())
        unreached += (unreached.empty() ? "" : ", ") + name;
    if (!unreached.empty())
      fail("links not reached from the root link '" + root->name + "' by its joints: " + unreached +
           " (a loop of joints, or a second tree)");
    if (joints_.tellp() == 0) fail("<robot name=\"" + robot_.getName() + "\"> has no joint to a link with mass below its root link '" + root->name + "'");
    std::ostringstream out;
    out << "<ParameterList name=\"Model\">\n";
    out << "  <!-- from the URDF robot '" << model::xmlEscaped(robot_.getName()) << "' (" << model::xmlEscaped(path_)
        << "); the root link '" << model::xmlEscaped(root->name) << "' is ground -->\n";
    out << "  <ParameterList name=\"Bodies\">\n" << bodies_.str() << "  </ParameterList>\n";
    out << "  <ParameterList name=\"Joints\">\n" << joints_.str() << "  </ParameterList>\n";
    out << "</ParameterList>\n";
    return out.str();
  }

private:
  static bool hasMass(const urdf::Link& l) { return l.inertial && l.inertial->mass > 0.0; }

  /// The joints below `link`, whose frame is `inBody` in the frame of the body
  /// (or ground) named `body` that carries it.
  void children(const urdf::Link& link, const std::string& body, const Transform& inBody)
  {
    std::vector<urdf::JointSharedPtr> js = link.child_joints;
    std::sort(js.begin(), js.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointSharedPtr& j : js) joint(*j, body, inBody);
  }

  void joint(const urdf::Joint& j, const std::string& parentBody, const Transform& parentInBody)
  {
    const std::string where = "<joint name=\"" + j.name + "\">";
    const urdf::LinkConstSharedPtr child = robot_.getLink(j.child_link_name);
    if (!child) fail(where + ": its child link '" + j.child_link_name + "' is not defined");
    const Transform origin = parentInBody.then(pose(j.parent_to_joint_origin_transform));
    if (!origin.p.allFinite() || !origin.R.allFinite()) fail(where + ": <origin> has a value that is not finite");
    visited_.push_back(child->name);
    if (!hasMass(*child)) {
      if (j.type != urdf::Joint::FIXED)
        fail(where + ": its child <link name=\"" + child->name + "\"> " +
             (child->inertial ? "has <mass value=\"" + shown(child->inertial->mass) + "\">" : std::string("has no <inertial>")) +
             "; a link that moves needs a positive mass (only links joined by fixed joints may be massless: they "
             "merge into their parent)");
      children(*child, parentBody, origin);  // a massless frame: merged into the parent
      return;
    }
    addBody(*child);
    std::string type;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: type = "Revolute"; break;
      case urdf::Joint::PRISMATIC: type = "Prismatic"; break;
      case urdf::Joint::FIXED: type = "Weld"; break;
      case urdf::Joint::FLOATING: type = "Free"; break;
      case urdf::Joint::PLANAR: type = "Planar"; break;
      default: fail(where + ": type unknown to Catena");
    }
    Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    const bool axial = type == "Revolute" || type == "Prismatic" || type == "Planar";
    if (axial) {
      if (!(axis.norm() > 1e-12) || !axis.allFinite()) fail(where + ": <axis xyz> is zero");
      axis.normalize();
    }
    // Catena's planar joint moves in the xy plane of its frames: they are
    // turned so that z is the URDF plane normal (the child frame stays the link's)
    Mat3 align = Mat3::Identity();
    if (type == "Planar") align = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
    std::vector<Param> ps = {
        {"Type", "string", type},
        {"Parent", "string", parentBody},
        {"Child", "string", child->name},
        {"Position in Parent", "Array(double)", vec(origin.p)},
        {"Rotation in Parent", "Array(double)", vec(rotationVector(origin.R * align))},
    };
    if (type == "Planar") ps.push_back({"Rotation in Child", "Array(double)", vec(rotationVector(align))});
    if (type == "Revolute" || type == "Prismatic") ps.push_back({"Axis", "Array(double)", vec(axis)});
    if (j.dynamics && j.dynamics->damping != 0.0 && type != "Weld") {
      if (!(j.dynamics->damping >= 0.0)) fail(where + ": <dynamics damping> must be >= 0");
      ps.push_back({"Damping", "double", num(j.dynamics->damping)});
    }
    joints_ << "    <ParameterList name=\"" << model::xmlEscaped(j.name) << "\">\n";
    writeParams(joints_, ps, "      ");
    if (j.limits && (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC ||
                     j.type == urdf::Joint::CONTINUOUS)) {
      const urdf::JointLimits& l = *j.limits;
      if (j.type != urdf::Joint::CONTINUOUS && l.lower > l.upper)
        fail(where + ": <limit lower=\"" + shown(l.lower) + "\"> is above upper=\"" + shown(l.upper) + "\"");
      std::vector<Param> lim;
      if (j.type != urdf::Joint::CONTINUOUS)
        lim = {{"Lower", "double", num(l.lower)}, {"Upper", "double", num(l.upper)}};
      lim.push_back({"Effort", "double", num(l.effort)});
      lim.push_back({"Velocity", "double", num(l.velocity)});
      joints_ << "      <ParameterList name=\"Limits\">\n";
      writeParams(joints_, lim, "        ");
      joints_ << "      </ParameterList>\n";
    }
    joints_ << "    </ParameterList>\n";
    children(*child, child->name, Transform{});
  }

  void addBody(const urdf::Link& l)
  {
    const urdf::Inertial& in = *l.inertial;
    const std::string where = "<link name=\"" + l.name + "\">";
    Mat3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite() || !std::isfinite(in.mass)) fail(where + ": <inertial> has a value that is not finite");
    const Transform c = pose(in.origin);
    if (!c.p.allFinite() || !c.R.allFinite()) fail(where + ": <inertial><origin> has a value that is not finite");
    const Mat3 Ib = c.R * I * c.R.transpose();  // central inertia in the link's axes
    bodies_ << "    <ParameterList name=\"" << model::xmlEscaped(l.name) << "\">\n";
    writeParams(bodies_,
                {{"Mass", "double", num(in.mass)},
                 {"Center of Mass", "Array(double)", vec(c.p)},
                 {"Inertia", "Array(double)", array({Ib(0, 0), Ib(1, 1), Ib(2, 2), Ib(0, 1), Ib(0, 2), Ib(1, 2)})}},
                "      ");
    bodies_ << "    </ParameterList>\n";
  }

  const std::string& path_;
  const urdf::ModelInterface& robot_;
  std::ostringstream bodies_, joints_;
  std::vector<std::string> visited_;  ///< links reached from the root
};

}  // namespace

bool urdfSupported() { return true; }

std::string urdfModelXml(const std::string& path)
{
  // a regular file of at most a deck's size: a device or a FIFO would be
  // read without end (the checks of readDeckText)
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw DeckError(path + ": cannot read the URDF file");
  if (!S_ISREG(st.st_mode)) throw DeckError(path + ": not a regular file (a URDF file is a file of text)");
  if (static_cast<unsigned long long>(st.st_size) > kMaxDeckBytes)
    throw DeckError(path + ": the URDF file is " + std::to_string(st.st_size) + " bytes, more than it may be (" +
                    std::to_string(kMaxDeckBytes) + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeckError(path + ": cannot read the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  Collect collect;
  console_bridge::useOutputHandler(&collect);
  urdf::ModelInterfaceSharedPtr robot;
  // urdfdom's links hold their children by shared_ptr: a URDF whose joints
  // close a loop (refused by the converter) makes a cycle of them that
  // would never be freed; the children are let go when the model is
  struct BreakCycles {
    urdf::ModelInterfaceSharedPtr& model;
    ~BreakCycles()
    {
      if (!model) return;
      for (auto& named : model->links_)
        if (named.second) {
          named.second->child_links.clear();
          named.second->child_joints.clear();
        }
    }
  } breakCycles{robot};
  try {
    robot = urdf::parseURDF(text.str());
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    throw DeckError(path + ": URDF: " + e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!robot) {
    std::string why = collect.errors.empty() ? "not a URDF robot" : collect.errors.front();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw DeckError(path + ": URDF: " + why);
  }
  return Converter(path, *robot).run();
}

#else

bool urdfSupported() { return false; }

std::string urdfModelXml(const std::string& path)
{
  throw DeckError(path + ": URDF: this Catena was built without liburdfdom (Debian liburdfdom-dev)");
}

#endif

std::string urdfDeckXml(const std::string& path, const double gravity[3], const std::string& title)
{
  std::string model = urdfModelXml(path);
  // indent the Model list and put the gravity in it
  const std::string head = "<ParameterList name=\"Model\">\n";
  model.insert(head.size(), "  <Parameter name=\"Gravity\" type=\"Array(double)\" value=\"" +
                                array({gravity[0], gravity[1], gravity[2]}) + "\"/>\n");
  std::ostringstream out;
  out << "<ParameterList name=\"Catena\">\n";
  writeParams(out, {{"Title", "string", title}}, "  ");
  std::istringstream lines(model);
  for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  out << "  <ParameterList name=\"Time Integration\">\n";
  writeParams(out, {{"Method", "string", "Dormand-Prince 5"}, {"Final Time", "double", "1"}}, "    ");
  out << "  </ParameterList>\n";
  out << "  <ParameterList name=\"Output\">\n";
  writeParams(out, {{"Interval", "double", "0.01"}}, "    ");
  out << "  </ParameterList>\n</ParameterList>\n";
  return out.str();
}

}  // namespace catena::decks
