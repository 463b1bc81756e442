#include <cmath>
#include <sstream>

#include <Teuchos_Array.hpp>

#include "Decks_Sections.hpp"

namespace catena::decks {

using model::Mat3;
using model::Vec3;
using Teuchos::Array;
using Teuchos::ParameterList;

namespace {

/// a value as a message shows it
std::string shown(double x)
{
  std::ostringstream os;
  os << x;
  return os.str();
}

Vec3 vec3(const ParameterList& pl, const std::string& name, const DeckPath& where)
{
  const std::vector<double> a = getArray(pl, name, 3, where);
  return Vec3(a[0], a[1], a[2]);
}

const ParameterList& validBody()
{
  static ParameterList pl = [] {
    ParameterList v("Body");
    v.set("Mass", 1.0, "mass [kg], positive");
    v.set("Center of Mass", doubles({0.0, 0.0, 0.0}), "mass center in the body frame [m]");
    v.set("Inertia", doubles({1.0, 1.0, 1.0, 0.0, 0.0, 0.0}),
          "central inertia {Ixx, Iyy, Izz, Ixy, Ixz, Iyz} in body axes [kg m^2]");
    v.set("Visual Size", doubles({}),
          "edges of the box drawn at the mass center in the results' geometry (XDMF, catena render), "
          "body axes [m]: one value (a cube) or three; empty: from the body's joint offsets");
    return v;
  }();
  return pl;
}

const ParameterList& validJoint()
{
  static ParameterList pl = [] {
    ParameterList v("Joint");
    v.set("Type", std::string("Revolute"),
          "Revolute, Prismatic, Cylindrical, Universal, Spherical, Planar, Free or Weld");
    v.set("Parent", std::string("ground"), "parent body name, or ground");
    v.set("Child", std::string(""), "child body name");
    v.set("Axis", doubles({0.0, 0.0, 1.0}), "axis of axial joints, in the parent joint frame");
    v.set("Position in Parent", doubles({0.0, 0.0, 0.0}), "joint frame origin in the parent frame [m]");
    v.set("Rotation in Parent", doubles({0.0, 0.0, 0.0}), "joint frame rotation vector in the parent frame [rad]");
    v.set("Position in Child", doubles({0.0, 0.0, 0.0}), "joint frame origin in the child frame [m]");
    v.set("Rotation in Child", doubles({0.0, 0.0, 0.0}), "joint frame rotation vector in the child frame [rad]");
    v.set("Initial Position", doubles({}), "initial coordinates (empty: neutral)");
    v.set("Initial Velocity", doubles({}), "initial generalized speeds (empty: zero)");
    v.set("Stiffness", 0.0, "joint spring stiffness per coordinate");
    v.set("Damping", 0.0, "joint damping per speed");
    v.set("Rest Position", doubles({}), "spring rest coordinates (empty: zero)");
    v.set("Force", doubles({}), "constant generalized force per speed");
    ParameterList& table = v.sublist("Force Table");
    table.set("Times", doubles({}), "increasing times [s]");
    table.set("Values", doubles({}), "generalized forces, one row of nu values per time");
    v.sublist("Specified Motion");  // user-named sublists q0, q1, ...
    ParameterList& limits = v.sublist("Limits", false, "joint limits kept with the model (from URDF), not enforced");
    limits.set("Lower", 0.0, "lowest coordinate [m, rad] (metadata)");
    limits.set("Upper", 0.0, "highest coordinate [m, rad] (metadata)");
    limits.set("Effort", 0.0, "largest force or torque [N, N m] (metadata)");
    limits.set("Velocity", 0.0, "largest speed [m/s, rad/s] (metadata)");
    return v;
  }();
  return pl;
}

/// A loop-closing joint: a joint's type and frames, no state and no loads.
const ParameterList& validLoopJoint()
{
  static ParameterList pl = [] {
    ParameterList v("Loop Joint");
    const ParameterList& joint = validJoint();
    for (const char* key : {"Type", "Parent", "Child", "Axis", "Position in Parent", "Rotation in Parent",
                            "Position in Child", "Rotation in Child"})
      v.setEntry(key, joint.getEntry(key));
    return v;
  }();
  return pl;
}

const ParameterList& validMotion()
{
  static ParameterList pl = [] {
    ParameterList v("Coordinate");
    v.set("Polynomial", doubles({}), "coefficients of 1, t, t^2, ...");
    v.set("Amplitude", 0.0, "sine amplitude");
    v.set("Frequency", 0.0, "sine frequency [Hz]");
    v.set("Phase", 0.0, "sine phase [rad]");
    return v;
  }();
  return pl;
}

const ParameterList& validBodyLoad()
{
  static ParameterList pl = [] {
    ParameterList v("Body Load");
    v.set("Body", std::string(""), "body name");
    v.set("Force", doubles({0.0, 0.0, 0.0}), "force [N]");
    v.set("Torque", doubles({0.0, 0.0, 0.0}), "torque [N m]");
    v.set("Point", doubles({0.0, 0.0, 0.0}), "application point in the body frame [m]");
    v.set("Frame", std::string("World"), "components in the World or Body frame");
    return v;
  }();
  return pl;
}

const ParameterList& validElement()
{
  static ParameterList pl = [] {
    ParameterList v("Point-to-Point");
    v.set("Body A", std::string("ground"), "body name or ground");
    v.set("Point A", doubles({0.0, 0.0, 0.0}), "point in body A's frame (world for ground) [m]");
    v.set("Body B", std::string(""), "body name or ground");
    v.set("Point B", doubles({0.0, 0.0, 0.0}), "point in body B's frame [m]");
    v.set("Free Length", 0.0, "[m]");
    v.set("Stiffness", 0.0, "[N/m]");
    v.set("Damping", 0.0, "[N s/m]");
    v.set("Force", 0.0, "constant tension [N]");
    return v;
  }();
  return pl;
}

int bodyByName(const ModelInput& in, const std::string& name, const std::string& param,
               const DeckPath& where, bool groundAllowed)
{
  if (name == "ground" && groundAllowed) return -1;
  const int b = in.builder.bodyIndex(name);
  if (b < 0)
    where.fail("'" + param + "' names body '" + name + "', which is not defined in Model/Bodies" +
               (groundAllowed ? " (or use ground)" : ""));
  return b;
}

model::TimeFunction readMotion(ParameterList& pl, const DeckPath& where)
{
  validateAndSetDefaults(pl, validMotion(), where);
  model::TimeFunction f;
  f.polynomial = getArray(pl, "Polynomial", -1, where);
  f.amplitude = pl.get<double>("Amplitude");
  f.frequency = pl.get<double>("Frequency");
  f.phase = pl.get<double>("Phase");
  return f;
}

/// Type, bodies and frames of a joint sublist already validated.
model::Joint readJointGeometry(const ParameterList& pl, const std::string& name, const DeckPath& here,
                               const ModelInput& in)
{
  model::Joint j;
  j.name = name;
  try {
    j.type = model::jointTypeFromName(pl.get<std::string>("Type"));
  } catch (const std::invalid_argument& e) {
    here.fail(std::string("'Type': ") + e.what());
  }
  const std::string child = pl.get<std::string>("Child");
  if (child.empty()) here.fail("'Child' is required: the name of the body this joint carries");
  j.child = bodyByName(in, child, "Child", here, false);
  j.parent = bodyByName(in, pl.get<std::string>("Parent"), "Parent", here, true);
  j.inParent.p = vec3(pl, "Position in Parent", here);
  j.inParent.R = rotationFromVector(getArray(pl, "Rotation in Parent", 3, here));
  j.inChild.p = vec3(pl, "Position in Child", here);
  j.inChild.R = rotationFromVector(getArray(pl, "Rotation in Child", 3, here));
  return j;
}

}  // namespace

Mat3 rotationFromVector(const std::vector<double>& r)
{
  const Vec3 v(r[0], r[1], r[2]);
  const double angle = v.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

int ModelInput::addJoint(const model::Joint& j, const Vec3& axis, std::vector<double> q,
                         std::vector<double> v)
{
  const int idx = builder.addJoint(j, axis);
  q0.push_back(std::move(q));
  v0.push_back(std::move(v));
  return idx;
}

void readBodies(ParameterList& bodies, const DeckPath& where, ModelInput& in)
{
  for (auto it = bodies.begin(); it != bodies.end(); ++it) {
    const std::string name = bodies.name(it);
    const DeckPath here = where.sub(name);
    if (!bodies.entry(it).isList()) here.fail("each body is a sublist named after the body");
    ParameterList& pl = bodies.sublist(name);
    validateAndSetDefaults(pl, validBody(), here);
    model::Body b;
    b.name = name;
    b.mass = pl.get<double>("Mass");
    b.com = vec3(pl, "Center of Mass", here);
    const std::vector<double> I = getArray(pl, "Inertia", 6, here);
    b.inertia << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
    const std::vector<double> visual = getArray(pl, "Visual Size", -1, here);
    if (visual.size() == 1 || visual.size() == 3) {
      const Vec3 size = visual.size() == 1 ? Vec3::Constant(visual[0]) : Vec3(visual[0], visual[1], visual[2]);
      if (!(size.minCoeff() > 0.0)) here.fail("'Visual Size' must be positive, got " + shown(size.minCoeff()));
      in.visualSize.emplace_back(name, size);
    } else if (!visual.empty()) {
      here.fail("'Visual Size' needs one value (a cube) or three (box edges in body axes), got " +
                std::to_string(visual.size()));
    }
    try {
      in.builder.addBody(b);
    } catch (const std::invalid_argument& e) {
      here.fail(e.what());
    }
  }
}

void readJoints(ParameterList& joints, const DeckPath& where, ModelInput& in)
{
  for (auto it = joints.begin(); it != joints.end(); ++it) {
    const std::string name = joints.name(it);
    const DeckPath here = where.sub(name);
    if (!joints.entry(it).isList()) here.fail("each joint is a sublist named after the joint");
    ParameterList& pl = joints.sublist(name);
    validateAndSetDefaults(pl, validJoint(), here);
    const model::Joint j = readJointGeometry(pl, name, here, in);
    const int nq = model::coordinateCount(j.type), nv = model::speedCount(j.type);
    std::vector<double> q = getArray(pl, "Initial Position", -1, here);
    std::vector<double> v = getArray(pl, "Initial Velocity", -1, here);
    if (!q.empty() && static_cast<int>(q.size()) != nq)
      here.fail("'Initial Position' needs " + std::to_string(nq) + " values for a " +
                model::jointTypeName(j.type) + " joint, got " + std::to_string(q.size()));
    if (!v.empty() && static_cast<int>(v.size()) != nv)
      here.fail("'Initial Velocity' needs " + std::to_string(nv) + " values for a " +
                model::jointTypeName(j.type) + " joint, got " + std::to_string(v.size()));
    int idx = -1;
    try {
      idx = in.addJoint(j, vec3(pl, "Axis", here), q, v);
    } catch (const std::invalid_argument& e) {
      here.fail(e.what());
    }

    model::JointLoad load;
    load.stiffness = pl.get<double>("Stiffness");
    load.damping = pl.get<double>("Damping");
    load.restPosition = getArray(pl, "Rest Position", -1, here);
    load.constant = getArray(pl, "Force", -1, here);
    const ParameterList& table = pl.sublist("Force Table");
    load.table.times = getArray(table, "Times", -1, here.sub("Force Table"));
    const std::vector<double> values = getArray(table, "Values", -1, here.sub("Force Table"));
    if (values.size() != load.table.times.size() * static_cast<std::size_t>(nv))
      here.sub("Force Table").fail("'Values' needs " + std::to_string(nv) + " values per time (" +
                                   std::to_string(load.table.times.size() * nv) + " in all), got " +
                                   std::to_string(values.size()));
    for (std::size_t r = 0; r < load.table.times.size(); ++r)
      load.table.values.emplace_back(values.begin() + r * nv, values.begin() + (r + 1) * nv);
    in.builder.setJointLoad(idx, load);

    const ParameterList& limits = pl.sublist("Limits");
    if (limits.get<double>("Lower") > limits.get<double>("Upper"))
      here.sub("Limits").fail("'Lower' = " + shown(limits.get<double>("Lower")) + " is above 'Upper' = " +
                              shown(limits.get<double>("Upper")));
    if (limits.get<double>("Effort") < 0.0 || limits.get<double>("Velocity") < 0.0)
      here.sub("Limits").fail("'Effort' and 'Velocity' must be >= 0");

    ParameterList& motion = pl.sublist("Specified Motion");
    if (motion.numParams() > 0) {
      model::PrescribedMotion pm;
      for (int i = 0; i < nq; ++i) {
        const std::string c = "q" + std::to_string(i);
        if (!motion.isSublist(c))
          here.sub("Specified Motion").fail("needs a sublist '" + c + "' for each of the " +
                                            std::to_string(nq) + " coordinates");
        pm.coordinate.push_back(readMotion(motion.sublist(c), here.sub("Specified Motion").sub(c)));
      }
      if (motion.numParams() != nq)
        here.sub("Specified Motion").fail("has " + std::to_string(motion.numParams()) +
                                          " entries; expected exactly q0..q" + std::to_string(nq - 1));
      try {
        in.builder.setPrescribedMotion(idx, pm);
      } catch (const std::invalid_argument& e) {
        here.fail(e.what());
      }
    }
  }
}

void readLoopJoints(ParameterList& joints, const DeckPath& where, ModelInput& in)
{
  for (auto it = joints.begin(); it != joints.end(); ++it) {
    const std::string name = joints.name(it);
    const DeckPath here = where.sub(name);
    if (!joints.entry(it).isList()) here.fail("each loop-closing joint is a sublist named after the joint");
    ParameterList& pl = joints.sublist(name);
    validateAndSetDefaults(pl, validLoopJoint(), here);
    const model::Joint j = readJointGeometry(pl, name, here, in);
    try {
      in.builder.addLoopJoint(j, vec3(pl, "Axis", here));
    } catch (const std::invalid_argument& e) {
      here.fail(e.what());
    }
  }
}

void readLoads(ParameterList& loads, const DeckPath& where, ModelInput& in)
{
  ParameterList& bodyLoads = loads.sublist("Body Loads");
  for (auto it = bodyLoads.begin(); it != bodyLoads.end(); ++it) {
    const std::string name = bodyLoads.name(it);
    const DeckPath here = where.sub("Body Loads").sub(name);
    ParameterList& pl = bodyLoads.sublist(name);
    validateAndSetDefaults(pl, validBodyLoad(), here);
    model::BodyLoad l;
    l.body = bodyByName(in, pl.get<std::string>("Body"), "Body", here, false);
    l.force = vec3(pl, "Force", here);
    l.torque = vec3(pl, "Torque", here);
    l.point = vec3(pl, "Point", here);
    l.inWorldFrame = getChoice(pl, "Frame", {"World", "Body"}, here) == "World";
    in.builder.addBodyLoad(l);
  }
  ParameterList& elements = loads.sublist("Point-to-Point");
  for (auto it = elements.begin(); it != elements.end(); ++it) {
    const std::string name = elements.name(it);
    const DeckPath here = where.sub("Point-to-Point").sub(name);
    ParameterList& pl = elements.sublist(name);
    validateAndSetDefaults(pl, validElement(), here);
    model::PointToPointElement e;
    e.name = name;
    e.bodyA = bodyByName(in, pl.get<std::string>("Body A"), "Body A", here, true);
    e.bodyB = bodyByName(in, pl.get<std::string>("Body B"), "Body B", here, true);
    if (e.bodyA == e.bodyB) here.fail("'Body A' and 'Body B' are the same");
    e.pointA = vec3(pl, "Point A", here);
    e.pointB = vec3(pl, "Point B", here);
    e.freeLength = pl.get<double>("Free Length");
    e.stiffness = pl.get<double>("Stiffness");
    e.damping = pl.get<double>("Damping");
    e.force = pl.get<double>("Force");
    if (e.freeLength < 0.0) here.fail("'Free Length' must be >= 0");
    in.builder.addPointToPoint(e);
  }
}

}  // namespace catena::decks
