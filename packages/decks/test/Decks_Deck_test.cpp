#include <gtest/gtest.h>

#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"

using namespace catena;
using decks::DeckError;
using decks::parseDeck;

namespace {

const char* kPendulum = R"X(
<ParameterList name="Catena">
  <Parameter name="Title" type="string" value="pendulum"/>
  <ParameterList name="Model">
    <Parameter name="Gravity" type="Array(double)" value="{0, -9.81, 0}"/>
    <ParameterList name="Bodies">
      <ParameterList name="bob">
        <Parameter name="Mass" type="double" value="2"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, -0.5, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.1, 0.1, 0.1, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="pivot">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="bob"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.5}"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">
    <Parameter name="Final Time" type="double" value="2"/>
  </ParameterList>
</ParameterList>
)X";

std::string errorOf(const std::string& xml)
{
  try {
    parseDeck(xml, "test.xml");
  } catch (const DeckError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to)
{
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(Deck, ReadsAHandBuiltModel)
{
  const decks::Deck d = parseDeck(kPendulum, "pendulum.xml");
  EXPECT_EQ(d.title, "pendulum");
  ASSERT_EQ(d.model.nbody(), 1);
  EXPECT_DOUBLE_EQ(d.model.body(0).mass, 2.0);
  EXPECT_DOUBLE_EQ(d.model.gravity().y(), -9.81);
  EXPECT_DOUBLE_EQ(d.q0[0], 0.5);
  EXPECT_DOUBLE_EQ(d.finalTime, 2.0);
  EXPECT_EQ(d.output.file, "pendulum.h5");
  EXPECT_EQ(d.integration.method, dynamics::IntegratorOptions::Method::DormandPrince5);
}

TEST(Deck, MisspelledParameterIsNamedWithItsPathAndASuggestion)
{
  const std::string e = errorOf(replaced(kPendulum, "\"Mass\"", "\"Masss\""));
  EXPECT_NE(e.find("test.xml: Catena/Model/Bodies/bob: unknown parameter 'Masss'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'Mass'"), std::string::npos) << e;
}

TEST(Deck, WrongTypeSaysWhatWasExpected)
{
  const std::string e = errorOf(replaced(kPendulum, R"X(type="double" value="2")X", R"X(type="string" value="two")X"));
  EXPECT_NE(e.find("Catena/Model/Bodies/bob: 'Mass' has type string, expected double"), std::string::npos) << e;
}

TEST(Deck, IntegerStandsForDouble)
{
  const decks::Deck d = parseDeck(replaced(kPendulum, R"X(type="double" value="2")X", R"X(type="int" value="3")X"), "t.xml");
  EXPECT_DOUBLE_EQ(d.model.body(0).mass, 3.0);
}

TEST(Deck, MissingBodyIsNamed)
{
  const std::string e = errorOf(replaced(kPendulum, R"X(name="Child" type="string" value="bob")X",
                                         R"X(name="Child" type="string" value="bobb")X"));
  EXPECT_NE(e.find("Catena/Model/Joints/pivot: 'Child' names body 'bobb', which is not defined"),
            std::string::npos) << e;
}

TEST(Deck, CycleIsReported)
{
  const char* deck = R"X(
<ParameterList name="Catena">
  <ParameterList name="Model">
    <ParameterList name="Bodies">
      <ParameterList name="a"/> <ParameterList name="b"/>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="ab"><Parameter name="Parent" type="string" value="a"/><Parameter name="Child" type="string" value="b"/></ParameterList>
      <ParameterList name="ba"><Parameter name="Parent" type="string" value="b"/><Parameter name="Child" type="string" value="a"/></ParameterList>
    </ParameterList>
  </ParameterList>
</ParameterList>)X";
  const std::string e = errorOf(deck);
  EXPECT_NE(e.find("test.xml: Catena/Model: joints"), std::string::npos) << e;
  EXPECT_NE(e.find("form a cycle"), std::string::npos) << e;
}

TEST(Deck, BadXmlAndMissingFileFailClearly)
{
  EXPECT_NE(errorOf("<ParameterList name=\"Catena\"><Parameter name=").find("test.xml: not a valid"),
            std::string::npos);
  try {
    decks::readDeck("/nonexistent/deck.xml");
    FAIL();
  } catch (const DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/deck.xml: cannot open"), std::string::npos);
  }
}

TEST(Deck, BadChoiceListsTheChoices)
{
  const std::string e = errorOf(replaced(kPendulum, R"X(<Parameter name="Final Time" type="double" value="2"/>)X",
                                         R"X(<Parameter name="Method" type="string" value="Euler"/>)X"));
  EXPECT_NE(e.find("Catena/Time Integration: 'Method'"), std::string::npos) << e;
  EXPECT_NE(e.find("Runge-Kutta 4"), std::string::npos) << e;
}

TEST(Deck, GeneratorsBuildLargeSystemsInAFewLines)
{
  const char* deck = R"X(
<ParameterList name="Catena">
  <ParameterList name="Model">
    <ParameterList name="Generators">
      <ParameterList name="chain">
        <Parameter name="Kind" type="string" value="Chain"/>
        <Parameter name="Bodies" type="int" value="4096"/>
        <Parameter name="Axis Pattern" type="string" value="Random"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.1}"/>
        <Parameter name="Initial Position Pattern" type="string" value="Alternating"/>
      </ParameterList>
      <ParameterList name="tree">
        <Parameter name="Kind" type="string" value="Tree"/>
        <Parameter name="Bodies" type="int" value="15"/>
        <Parameter name="Branching" type="int" value="2"/>
        <Parameter name="Attach To" type="string" value="chain1"/>
      </ParameterList>
      <ParameterList name="star">
        <Parameter name="Kind" type="string" value="Star"/>
        <Parameter name="Bodies" type="int" value="9"/>
        <Parameter name="Hub Joint Type" type="string" value="Free"/>
        <Parameter name="Joint Type" type="string" value="Spherical"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
</ParameterList>)X";
  const decks::Deck d = parseDeck(deck, "gen.xml");
  EXPECT_EQ(d.model.nbody(), 4096 + 15 + 9);
  const int c2 = d.model.jointIndex("chain-joint2"), c3 = d.model.jointIndex("chain-joint3");
  EXPECT_DOUBLE_EQ(d.q0[d.model.qAdr(c2)], -0.1);
  EXPECT_DOUBLE_EQ(d.q0[d.model.qAdr(c3)], 0.1);
  // the binary tree: body 15's parent is body 7 (breadth-first numbering)
  EXPECT_EQ(d.model.body(d.model.parent(d.model.bodyIndex("tree15"))).name, "tree7");
  EXPECT_EQ(d.model.body(d.model.parent(d.model.bodyIndex("tree1"))).name, "chain1");
  // the star: eight satellites on the hub
  EXPECT_EQ(d.model.children(d.model.bodyIndex("star1")).size(), 8u);
  EXPECT_EQ(d.model.joint(d.model.bodyIndex("star1")).type, model::JointType::Free);
}

TEST(Deck, LoadsAndSpecifiedMotion)
{
  std::string deck = replaced(kPendulum, "</ParameterList>\n  </ParameterList>\n  <ParameterList name=\"Time Integration\">",
    R"X(</ParameterList>
    <ParameterList name="Loads">
      <ParameterList name="Point-to-Point">
        <ParameterList name="spring">
          <Parameter name="Body B" type="string" value="bob"/>
          <Parameter name="Stiffness" type="double" value="10"/>
        </ParameterList>
      </ParameterList>
      <ParameterList name="Body Loads">
        <ParameterList name="push">
          <Parameter name="Body" type="string" value="bob"/>
          <Parameter name="Force" type="Array(double)" value="{1, 0, 0}"/>
          <Parameter name="Frame" type="string" value="Body"/>
        </ParameterList>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">)X");
  deck = replaced(deck, R"X(<Parameter name="Initial Position" type="Array(double)" value="{0.5}"/>)X",
                  R"X(<ParameterList name="Specified Motion"><ParameterList name="q0">
                       <Parameter name="Polynomial" type="Array(double)" value="{0.2, 1.5}"/>
                     </ParameterList></ParameterList>)X");
  const decks::Deck d = parseDeck(deck, "t.xml");
  ASSERT_EQ(d.model.pointToPoint().size(), 1u);
  EXPECT_DOUBLE_EQ(d.model.pointToPoint()[0].stiffness, 10.0);
  ASSERT_EQ(d.model.bodyLoads().size(), 1u);
  EXPECT_FALSE(d.model.bodyLoads()[0].inWorldFrame);
  EXPECT_TRUE(d.model.isPrescribed(0));
  EXPECT_DOUBLE_EQ(d.q0[0], 0.2);  // starts on its motion
  EXPECT_DOUBLE_EQ(d.v0[0], 1.5);
}

namespace {

// the pendulum with a second pendulum beside it, the two bobs joined by a loop joint
std::string withLoop(const std::string& loopJoint)
{
  std::string xml = replaced(kPendulum, R"X(    </ParameterList>
    <ParameterList name="Joints">)X", R"X(      <ParameterList name="bob2">
        <Parameter name="Mass" type="double" value="1"/>
        <Parameter name="Center of Mass" type="Array(double)" value="{0, -0.5, 0}"/>
        <Parameter name="Inertia" type="Array(double)" value="{0.1, 0.1, 0.1, 0, 0, 0}"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="Joints">
      <ParameterList name="pivot2">
        <Parameter name="Type" type="string" value="Revolute"/>
        <Parameter name="Child" type="string" value="bob2"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{1, 0, 0}"/>
        <Parameter name="Initial Position" type="Array(double)" value="{0.3}"/>
      </ParameterList>)X");
  return replaced(xml, R"X(    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">)X", R"X(    </ParameterList>
    <ParameterList name="Loop Joints">)X" + loopJoint + R"X(    </ParameterList>
  </ParameterList>
  <ParameterList name="Time Integration">)X");
}

// a coupler bar would need a body; here the bobs' tips meet at a spherical joint
const char* kTipsJoined = R"X(
      <ParameterList name="link">
        <Parameter name="Type" type="string" value="Spherical"/>
        <Parameter name="Parent" type="string" value="bob"/>
        <Parameter name="Child" type="string" value="bob2"/>
        <Parameter name="Position in Parent" type="Array(double)" value="{0.5, -1, 0}"/>
        <Parameter name="Position in Child" type="Array(double)" value="{-0.5, -1, 0}"/>
      </ParameterList>
)X";

}  // namespace

TEST(Deck, LoopJointsAreReadAndTheInitialStateAssembled)
{
  const decks::Deck d = parseDeck(withLoop(kTipsJoined), "loop.xml");
  ASSERT_EQ(d.model.loopJoints().size(), 1u);
  EXPECT_EQ(d.model.loopJoints()[0].joint.name, "link");
  EXPECT_EQ(d.model.loopJoints()[0].joint.type, model::JointType::Spherical);
  // the two pendulums were started at 0.5 and 0.3 rad: the loop makes them swing together
  const int a = d.model.jointIndex("pivot"), b = d.model.jointIndex("pivot2");
  EXPECT_NEAR(d.q0[d.model.qAdr(a)], d.q0[d.model.qAdr(b)], 1e-9);
  EXPECT_NE(d.q0[d.model.qAdr(a)], 0.5);
}

TEST(Deck, LoopJointErrorsNameTheParameter)
{
  EXPECT_NE(errorOf(withLoop(replaced(kTipsJoined, "Position in Child", "Position in Kid")))
                .find("test.xml: Catena/Model/Loop Joints/link: unknown parameter 'Position in Kid' (did you mean "
                      "'Position in Child'?)"),
            std::string::npos);
  EXPECT_NE(errorOf(withLoop(replaced(kTipsJoined, R"X(value="bob2")X", R"X(value="bob3")X")))
                .find("'Child' names body 'bob3'"),
            std::string::npos);
  // a loop joint may not carry state
  const std::string withState = replaced(kTipsJoined, "      </ParameterList>",
                                         R"X(        <Parameter name="Initial Position" type="Array(double)" value="{1, 0, 0, 0}"/>
      </ParameterList>)X");
  EXPECT_NE(errorOf(withLoop(withState)).find("'Initial Position'"), std::string::npos);
  EXPECT_NE(errorOf(withLoop(replaced(kTipsJoined, "Spherical", "Free"))).find("it would constrain nothing"),
            std::string::npos);
  // frames that cannot meet: the tips 10 m apart
  const std::string apart = replaced(kTipsJoined, "{-0.5, -1, 0}", "{-10, -1, 0}");
  const std::string e = errorOf(withLoop(apart));
  EXPECT_NE(e.find("test.xml: Catena/Model/Loop Joints: the initial state cannot be put on the loop constraints"),
            std::string::npos) << e;
  // the same name for a joint and a loop joint
  EXPECT_NE(errorOf(withLoop(replaced(kTipsJoined, R"X(name="link")X", R"X(name="pivot2")X"))).find("defined twice"),
            std::string::npos);
}

TEST(Deck, KrylovToleranceFollowsTheIntegratorsWithLoopJoints)
{
  const auto tolerance = [](const std::string& xml) {
    return parseDeck(xml, "t.xml").linearSolver->get<double>("Convergence Tolerance");
  };
  const auto integrated = [](std::string xml, const std::string& tolerances) {
    return replaced(xml, R"X(<Parameter name="Final Time" type="double" value="2"/>)X",
                    R"X(<Parameter name="Final Time" type="double" value="2"/>)X" + tolerances);
  };
  const std::string loop = withLoop(kTipsJoined);
  const auto both = [](const std::string& abs, const std::string& rel) {
    return R"X(<Parameter name="Absolute Tolerance" type="double" value=")X" + abs +
           R"X("/><Parameter name="Relative Tolerance" type="double" value=")X" + rel + R"X("/>)X";
  };
  // Dormand-Prince's defaults (1e-8): 1e-4 of them
  EXPECT_DOUBLE_EQ(tolerance(loop), 1e-12);
  // the tighter of the two decides; never looser than 1e-10, never under 1e-12
  EXPECT_DOUBLE_EQ(tolerance(integrated(loop, both("1e-3", "1e-7"))), 1e-11);
  EXPECT_DOUBLE_EQ(tolerance(integrated(loop, both("1e-5", "1e-5"))), 1e-10);
  EXPECT_DOUBLE_EQ(tolerance(integrated(loop, both("1e-5", "1e-11"))), 1e-12);
  // a fixed step has no tolerance to follow; a tree has no singular positions
  EXPECT_DOUBLE_EQ(tolerance(integrated(loop, R"X(<Parameter name="Method" type="string" value="Runge-Kutta 4"/>)X")),
                   1e-10);
  EXPECT_DOUBLE_EQ(tolerance(kPendulum), 1e-10);
  // the deck's own value is kept
  EXPECT_DOUBLE_EQ(tolerance(replaced(loop, R"X(  <ParameterList name="Time Integration">)X",
                                      R"X(  <ParameterList name="Linear Solver">
    <Parameter name="Convergence Tolerance" type="double" value="3e-9"/>
  </ParameterList>
  <ParameterList name="Time Integration">)X")),
                   3e-9);
}
