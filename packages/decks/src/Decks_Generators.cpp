// Generator sublists: large systems of identical bodies in a few deck lines.
//
// Every generated body has its frame origin at its inboard joint, its mass
// center at (L/2, 0, 0) and its outboard attachment at (L, 0, 0), L being the
// 'Link Length': the paper's Fig. 4 chain is a Chain of unit bodies (mass 1,
// principal moments 1, L = 1) with 'Axis Pattern' = Random.
#include <cmath>
#include <random>

#include <Teuchos_Array.hpp>

#include "Decks_Sections.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::decks {

namespace {
/// The most bodies one generator makes (refused before anything is allocated).
constexpr int kMaxGeneratedBodies = 1000000;
}  // namespace

using model::JointType;
using model::Mat3;
using model::Vec3;
using Teuchos::Array;
using Teuchos::ParameterList;

namespace {

constexpr double kPi = 3.14159265358979323846;

const ParameterList& validGenerator()
{
  static ParameterList pl = [] {
    ParameterList v("Generator");
    v.set("Kind", std::string("Chain"), "Chain, Star or Tree");
    v.set("Bodies", 8, "number of bodies, >= 1");
    v.set("Name Prefix", std::string(""), "body/joint names are <prefix><i> and <prefix>-joint<i> (default: generator name)");
    v.set("Attach To", std::string("ground"), "body the first body hangs from");
    v.set("Attach Point", doubles({0.0, 0.0, 0.0}), "first joint's position in that body's frame [m]");
    v.set("Joint Type", std::string("Revolute"), "joint type between generated bodies");
    v.set("Hub Joint Type", std::string(""), "Star: joint of the hub (default: 'Joint Type')");
    v.set("Axis", doubles({0.0, 0.0, 1.0}), "axis of axial joints for 'Fixed'");
    v.set("Axis Pattern", std::string("Fixed"), "Fixed, Alternating (x, y, z in turn) or Random (unit vectors)");
    v.set("Seed", 1, "seed of the Random patterns");
    v.set("Link Length", 1.0, "distance between a body's joints [m]");
    v.set("Mass", 1.0, "mass of each body [kg]");
    v.set("Principal Moments", doubles({1.0, 1.0, 1.0}), "central principal inertia [kg m^2]");
    v.set("Branching", 2, "Tree: children per body");
    v.set("Damping", 0.0, "joint damping of every joint");
    v.set("Initial Position", doubles({}), "coordinates of each joint (one value broadcasts over scalar coordinates; empty: neutral)");
    v.set("Initial Position Pattern", std::string("Constant"), "Constant, Alternating (sign flips) or Random (uniform in +-value)");
    v.set("Initial Velocity", doubles({}), "speeds of each joint (one value broadcasts; empty: zero)");
    v.set("Initial Velocity Pattern", std::string("Constant"), "Constant, Alternating or Random");
    return v;
  }();
  return pl;
}

// value of joint i's coordinates from a per-joint pattern
std::vector<double> patterned(const std::vector<double>& base, int n, int i,
                              const std::string& pattern, std::mt19937& rng,
                              const DeckPath& where, const std::string& param)
{
  if (base.empty()) return {};
  std::vector<double> x(n);
  if (base.size() == 1)
    std::fill(x.begin(), x.end(), base[0]);
  else if (static_cast<int>(base.size()) == n)
    x = base;
  else
    where.fail("'" + param + "' needs 1 or " + std::to_string(n) + " values, got " +
               std::to_string(base.size()));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& xi : x) {
    if (pattern == "Alternating" && i % 2 == 1) xi = -xi;
    if (pattern == "Random") xi *= u(rng);
  }
  return x;
}

/// One generator's parameters, checked.
struct GeneratorSpec {
  std::string kind, prefix, axisPattern, qPattern, vPattern;
  int n = 0, branching = 1, attach = -1;
  double L = 1.0, mass = 1.0, damping = 0.0;
  JointType type{}, hubType{};
  std::vector<double> ax, pm, ap, q0, v0;
  unsigned seed = 0;
};

GeneratorSpec readGenerator(ParameterList& pl, const std::string& gname, const DeckPath& here, const ModelInput& in)
{
  GeneratorSpec g;
  g.kind = getChoice(pl, "Kind", {"Chain", "Star", "Tree"}, here);
  g.n = pl.get<int>("Bodies");
  if (g.n < 1) here.fail("'Bodies' must be at least 1, got " + std::to_string(g.n));
  if (g.n > kMaxGeneratedBodies)
    here.fail("'Bodies' = " + std::to_string(g.n) + " is more than a generator makes (" +
              std::to_string(kMaxGeneratedBodies) + ")");
  g.branching = pl.get<int>("Branching");
  if (g.kind == "Tree" && g.branching < 1) here.fail("'Branching' must be at least 1");
  g.prefix = pl.get<std::string>("Name Prefix");
  if (g.prefix.empty()) g.prefix = gname;
  g.L = pl.get<double>("Link Length");
  try {
    g.type = model::jointTypeFromName(pl.get<std::string>("Joint Type"));
    const std::string hub = pl.get<std::string>("Hub Joint Type");
    g.hubType = hub.empty() ? g.type : model::jointTypeFromName(hub);
  } catch (const std::invalid_argument& e) {
    here.fail(e.what());
  }
  g.axisPattern = getChoice(pl, "Axis Pattern", {"Fixed", "Alternating", "Random"}, here);
  g.ax = getArray(pl, "Axis", 3, here);
  g.pm = getArray(pl, "Principal Moments", 3, here);
  g.ap = getArray(pl, "Attach Point", 3, here);
  g.q0 = getArray(pl, "Initial Position", -1, here);
  g.v0 = getArray(pl, "Initial Velocity", -1, here);
  g.qPattern = getChoice(pl, "Initial Position Pattern", {"Constant", "Alternating", "Random"}, here);
  g.vPattern = getChoice(pl, "Initial Velocity Pattern", {"Constant", "Alternating", "Random"}, here);
  const std::string attachTo = pl.get<std::string>("Attach To");
  if (attachTo != "ground") {
    g.attach = in.builder.bodyIndex(attachTo);
    if (g.attach < 0) here.fail("'Attach To' names body '" + attachTo + "', which is not defined before this generator");
  }
  g.seed = static_cast<unsigned>(pl.get<int>("Seed"));
  g.mass = pl.get<double>("Mass");
  g.damping = pl.get<double>("Damping");
  return g;
}

/// Where generated body i (builder index first + i) hangs: a chain's
/// previous body, a star's hub (satellites on a ring around its mass center,
/// pointing outward), a k-ary tree's parent in breadth-first numbering; the
/// first at the attach point.
void placeJoint(const GeneratorSpec& g, int i, int first, model::Joint& j)
{
  const double L = g.L;
  if (g.kind == "Chain") {
    j.parent = i == 0 ? g.attach : first + i - 1;
    if (i > 0) j.inParent.p = Vec3(L, 0.0, 0.0);
  } else if (g.kind == "Star") {
    j.parent = i == 0 ? g.attach : first;
    if (i > 0) {
      const double phi = 2.0 * kPi * (i - 1) / std::max(1, g.n - 1);
      j.inParent.p = Vec3(0.5 * L, 0.0, 0.0) + 0.5 * L * Vec3(std::cos(phi), std::sin(phi), 0.0);
      j.inParent.R = spatial::rotZ(phi);
    }
  } else {
    const int parent = i == 0 ? -1 : (i - 1) / g.branching;
    const int slot = i == 0 ? 0 : (i - 1) % g.branching;
    j.parent = i == 0 ? g.attach : first + parent;
    if (i > 0) j.inParent.p = Vec3(L, (slot - 0.5 * (g.branching - 1)) * 0.5 * L, 0.0);
  }
  if (i == 0) j.inParent.p = Vec3(g.ap[0], g.ap[1], g.ap[2]);
}

/// The generator's bodies and joints, with their initial state and damping.
void generate(const GeneratorSpec& g, const DeckPath& here, ModelInput& in)
{
  std::mt19937 rng(g.seed);
  std::mt19937 rngState(g.seed + 1000u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int first = in.builder.bodyCount();
  for (int i = 0; i < g.n; ++i) {
    model::Body b;
    b.name = g.prefix + std::to_string(i + 1);
    b.mass = g.mass;
    b.com = Vec3(0.5 * g.L, 0.0, 0.0);
    b.inertia = Vec3(g.pm[0], g.pm[1], g.pm[2]).asDiagonal();
    try {
      in.builder.addBody(b);
    } catch (const std::invalid_argument& e) {
      here.fail(e.what());
    }
    model::Joint j;
    j.name = g.prefix + "-joint" + std::to_string(i + 1);
    j.type = (g.kind == "Star" && i == 0) ? g.hubType : g.type;
    j.child = first + i;
    placeJoint(g, i, first, j);
    Vec3 axis(g.ax[0], g.ax[1], g.ax[2]);
    if (g.axisPattern == "Alternating") axis = Vec3::Unit(i % 3);
    if (g.axisPattern == "Random") {
      do {
        axis = Vec3(gauss(rng), gauss(rng), gauss(rng));
      } while (axis.norm() < 1e-3);
      axis.normalize();
    }
    const int nq = model::coordinateCount(j.type), nv = model::speedCount(j.type);
    std::vector<double> q = patterned(g.q0, nq, i, g.qPattern, rngState, here, "Initial Position");
    std::vector<double> v = patterned(g.v0, nv, i, g.vPattern, rngState, here, "Initial Velocity");
    if (!q.empty()) model::normalizeCoordinates(j.type, q.data());
    int idx = -1;
    try {
      idx = in.addJoint(j, axis, q, v);
    } catch (const std::invalid_argument& e) {
      here.fail(e.what());
    }
    if (g.damping != 0.0) {
      model::JointLoad load;
      load.damping = g.damping;
      in.builder.setJointLoad(idx, load);
    }
  }
}

}  // namespace

void readGenerators(ParameterList& generators, const DeckPath& where, ModelInput& in)
{
  for (auto it = generators.begin(); it != generators.end(); ++it) {
    const std::string gname = generators.name(it);
    const DeckPath here = where.sub(gname);
    if (!generators.entry(it).isList()) here.fail("each generator is a sublist");
    ParameterList& pl = generators.sublist(gname);
    validateAndSetDefaults(pl, validGenerator(), here);
    generate(readGenerator(pl, gname, here, in), here, in);
  }
}

}  // namespace catena::decks
