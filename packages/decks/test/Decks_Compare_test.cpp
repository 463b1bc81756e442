#include <gtest/gtest.h>

#include <Teuchos_ParameterList.hpp>

#include "Decks_Compare.hpp"
#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"

using namespace catena;
using decks::CutOptions;
using decks::DeckError;
using decks::parseDeck;

namespace {

// an 8-body chain cut into 2 balanced subchains, solved directly; the
// Compare list goes where COMPARE is
const std::string kDeck = R"X(
<ParameterList name="Catena">
  <ParameterList name="Model">
    <ParameterList name="Generators">
      <ParameterList name="link">
        <Parameter name="Bodies" type="int" value="8"/>
      </ParameterList>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="File" type="string" value="out/chain.h5"/>
  </ParameterList>
  <ParameterList name="Cut Joints">
    <Parameter name="Method" type="string" value="Balanced"/>
    <Parameter name="Subchains" type="int" value="2"/>
  </ParameterList>
  <ParameterList name="Linear Solver">
    <Parameter name="Solver Type" type="string" value="Direct"/>
  </ParameterList>
  <ParameterList name="Preconditioner">
    <Parameter name="Type" type="string" value="ILUT"/>
  </ParameterList>
  COMPARE
</ParameterList>
)X";

std::string withCompare(const std::string& compare)
{
  std::string s = kDeck;
  return s.replace(s.find("COMPARE"), 7, "<ParameterList name=\"Compare\">" + compare + "</ParameterList>");
}

std::string errorOf(const std::string& compare)
{
  try {
    parseDeck(withCompare(compare), "c.xml");
  } catch (const DeckError& e) {
    return e.what();
  }
  return "";
}

const char* kTwoConfigurations = R"X(
  <ParameterList name="Configurations">
    <ParameterList name="cg-all">
      <ParameterList name="Linear Solver">
        <Parameter name="Solver Type" type="string" value="Pseudo Block CG"/>
        <Parameter name="Hold Order" type="int" value="2"/>
      </ParameterList>
      <ParameterList name="Preconditioner">
        <Parameter name="Type" type="string" value="RELAXATION"/>
        <Parameter name="relaxation: type" type="string" value="Symmetric Gauss-Seidel"/>
      </ParameterList>
      <ParameterList name="Cut Joints">
        <Parameter name="Method" type="string" value="All"/>
      </ParameterList>
    </ParameterList>
    <ParameterList name="deck-lists"/>
  </ParameterList>)X";

}  // namespace

TEST(Compare, ADeckWithoutCompareHasNoConfigurations)
{
  const decks::Deck d = parseDeck(withCompare(""), "c.xml");
  ASSERT_TRUE(d.compare);
  EXPECT_TRUE(d.compare->configurations.empty());
  // the outputs lie next to the results file
  EXPECT_EQ(d.compare->file, "out/chain-compare.csv");
  EXPECT_EQ(d.compare->plotFile, "out/chain-compare.png");
  EXPECT_TRUE(d.compare->plot);
}

TEST(Compare, ConfigurationsHaveTheirOwnListsOrTheDecks)
{
  const decks::Deck d = parseDeck(withCompare(kTwoConfigurations), "c.xml");
  const auto& c = d.compare->configurations;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "cg-all");
  EXPECT_EQ(c[0].path, "Catena/Compare/Configurations/cg-all");
  EXPECT_EQ(c[0].cuts.method, CutOptions::Method::All);
  EXPECT_EQ(c[0].solver, "Pseudo Block CG");
  EXPECT_EQ(c[0].preconditionerName, "Symmetric Gauss-Seidel");
  EXPECT_EQ(c[0].holdOrder, 2);
  EXPECT_EQ(c[0].cutMethod, "All");
  // Catena's defaults fill the configuration's Linear Solver as the deck's
  EXPECT_DOUBLE_EQ(c[0].linearSolver->get<double>("Convergence Tolerance"), 1e-10);
  // a configuration without lists takes the deck's: a direct solve on 2 balanced subchains
  EXPECT_EQ(c[1].cuts.method, CutOptions::Method::Balanced);
  EXPECT_EQ(c[1].cuts.subchains, 2);
  EXPECT_EQ(c[1].solver, "Direct (Sparse LDLT)");
  EXPECT_EQ(c[1].preconditionerName, "-");
  EXPECT_FALSE(c[1].iterative());
  EXPECT_EQ(c[1].cutMethod, "Balanced (2)");
}

TEST(Compare, SweepIsTheCartesianProductWithOneDirectSolvePerCutSet)
{
  const decks::Deck d = parseDeck(withCompare(R"X(
    <ParameterList name="Sweep">
      <Parameter name="Solver Types" type="Array(string)" value="{GMRES, Direct, MINRES}"/>
      <Parameter name="Preconditioner Types" type="Array(string)" value="{Jacobi, ilut}"/>
      <Parameter name="Hold Orders" type="Array(int)" value="{0, 2}"/>
      <Parameter name="Cut Methods" type="Array(string)" value="{All, Balanced}"/>
      <ParameterList name="Linear Solver">
        <Parameter name="Maximum Iterations" type="int" value="77"/>
      </ParameterList>
      <ParameterList name="Preconditioners">
        <ParameterList name="ilut">
          <Parameter name="fact: ilut level-of-fill" type="double" value="2.0"/>
        </ParameterList>
      </ParameterList>
    </ParameterList>)X"), "c.xml");
  const auto& c = d.compare->configurations;
  // per cut method: 2 iterative solvers x 2 preconditioners x 2 holds + 1 direct
  ASSERT_EQ(c.size(), 2u * (2 * 2 * 2 + 1));
  EXPECT_EQ(c[0].name, "GMRES/Jacobi/h0/All");
  EXPECT_EQ(c[1].name, "GMRES/Jacobi/h2/All");
  EXPECT_EQ(c[2].name, "GMRES/ILUT/h0/All");  // the Ifpack2 name
  EXPECT_EQ(c[4].name, "Direct/All");
  EXPECT_EQ(c[9].name, "GMRES/Jacobi/h0/Balanced");
  EXPECT_EQ(c[9].cuts.method, CutOptions::Method::Balanced);
  EXPECT_EQ(c[9].cuts.subchains, 2);  // the deck's Cut Joints options, method swept
  EXPECT_EQ(c[0].preconditioner->get<std::string>("Type"), "RELAXATION");
  EXPECT_EQ(c[0].preconditioner->get<std::string>("relaxation: type"), "Jacobi");
  EXPECT_EQ(c[2].preconditioner->get<std::string>("Type"), "ILUT");
  EXPECT_DOUBLE_EQ(c[2].preconditioner->get<double>("fact: ilut level-of-fill"), 2.0);
  EXPECT_EQ(c[3].linearSolver->get<int>("Hold Order"), 2);
  EXPECT_EQ(c[3].linearSolver->get<int>("Maximum Iterations"), 77);
  EXPECT_EQ(c[4].linearSolver->get<std::string>("Solver Type"), "Direct");
  EXPECT_FALSE(c[4].iterative());
}

TEST(Compare, SweepDefaultsToTheDecksPreconditionerAndCuts)
{
  const decks::Deck d = parseDeck(withCompare(R"X(
    <ParameterList name="Sweep">
      <Parameter name="Solver Types" type="Array(string)" value="{Pseudo Block CG}"/>
    </ParameterList>)X"), "c.xml");
  const auto& c = d.compare->configurations;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "Pseudo Block CG/ILUT/h1/Balanced");
  EXPECT_EQ(c[0].cuts.subchains, 2);
}

TEST(Compare, MistakesAreNamedWithTheirPath)
{
  std::string e = errorOf(R"X(<Parameter name="Fille" type="string" value="x.csv"/>)X");
  EXPECT_NE(e.find("c.xml: Catena/Compare: unknown parameter 'Fille' (did you mean 'File'?)"), std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Configurations"><ParameterList name="a"><ParameterList name="Linear Solvr"/></ParameterList></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare/Configurations/a: unknown parameter 'Linear Solvr' (did you mean 'Linear Solver'?)"),
            std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Configurations"><ParameterList name="a"><ParameterList name="Cut Joints">
                    <Parameter name="Method" type="string" value="List"/></ParameterList></ParameterList></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare/Configurations/a/Cut Joints: 'Method' = 'List' needs the joints"), std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Configurations"><Parameter name="a" type="int" value="1"/></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare/Configurations: 'a' must be a sublist"), std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Sweep"><Parameter name="Hold Orders" type="Array(int)" value="{1}"/></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare/Sweep: 'Solver Types' lists no solver"), std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Sweep"><Parameter name="Solver Types" type="Array(string)" value="{GMRES}"/>
                    <Parameter name="Hold Orders" type="Array(int)" value="{1, 3}"/></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare/Sweep/Linear Solver: 'Hold Order' must be 0, 1 or 2, got 3"), std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Sweep"><Parameter name="Solver Types" type="Array(string)" value="{GMRES}"/>
                    <Parameter name="Preconditioner Types" type="Array(string)" value="{ILUT}"/>
                    <ParameterList name="Preconditioners"><ParameterList name="ILU"/></ParameterList></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare/Sweep/Preconditioners: 'ILU' is not an entry of 'Preconditioner Types'"),
            std::string::npos) << e;
  e = errorOf(R"X(<ParameterList name="Sweep"><Parameter name="Solver Types" type="Array(string)" value="{GMRES, GMRES}"/></ParameterList>)X");
  EXPECT_NE(e.find("Catena/Compare: two configurations are named 'GMRES/ILUT/h1/Balanced'"), std::string::npos) << e;
}

TEST(Compare, TheReferenceIsADirectSolveOnTheDecksCutsOrTheRecursion)
{
  const decks::Deck direct = parseDeck(withCompare(""), "c.xml");
  EXPECT_FALSE(direct.compare->recursiveReference);
  EXPECT_EQ(direct.compare->reference.cuts.method, CutOptions::Method::Balanced);
  EXPECT_EQ(direct.compare->reference.solver, "Direct (Sparse LDLT)");
  const decks::Deck recursive =
      parseDeck(withCompare(R"X(<Parameter name="Reference" type="string" value="Recursive"/>)X"), "c.xml");
  EXPECT_TRUE(recursive.compare->recursiveReference);
  // a deck that cuts nothing has only the recursion to offer
  std::string uncut = withCompare("");
  uncut.replace(uncut.find("\"Balanced\""), 10, "\"None\"");
  EXPECT_TRUE(parseDeck(uncut, "c.xml").compare->recursiveReference);
  EXPECT_NE(errorOf(R"X(<Parameter name="Reference" type="string" value="Exact"/>)X").find(
                "Catena/Compare: 'Reference' = 'Exact' is not one of 'Direct', 'Recursive'"),
            std::string::npos);
}
