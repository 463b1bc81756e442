#pragma once
/// \file Bench_Fig4Chain.hpp
/// The paper's Fig. 4 chain: N identical unit bodies with randomly oriented
/// revolute joints, at a random state; and the star and tree of the same
/// bodies (Decks_Generators.cpp), for the side-by-side benchmarks.
#include <string>

#include "Decks_Deck.hpp"

namespace catena::bench {

/// N unit bodies from the generator `kind` ("Chain", "Star" or "Tree", the
/// tree binary), randomly oriented revolute joints, random q and qdot,
/// gravity {0, 0, -9.81} (the deck default).
inline decks::Deck randomUnitBodies(const std::string& kind, int n)
{
  const std::string xml = R"X(<ParameterList name="Catena"><ParameterList name="Model"><ParameterList name="Generators">
    <ParameterList name="bodies">
      <Parameter name="Kind" type="string" value=")X" + kind + R"X("/>
      <Parameter name="Bodies" type="int" value=")X" + std::to_string(n) + R"X("/>
      <Parameter name="Branching" type="int" value="2"/>
      <Parameter name="Axis Pattern" type="string" value="Random"/>
      <Parameter name="Initial Position" type="Array(double)" value="{0.3}"/>
      <Parameter name="Initial Position Pattern" type="string" value="Random"/>
      <Parameter name="Initial Velocity" type="Array(double)" value="{0.5}"/>
      <Parameter name="Initial Velocity Pattern" type="string" value="Random"/>
    </ParameterList></ParameterList></ParameterList></ParameterList>)X";
  return decks::parseDeck(xml, "random-" + kind);
}

inline decks::Deck fig4Chain(int n) { return randomUnitBodies("Chain", n); }

}  // namespace catena::bench
