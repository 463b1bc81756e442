#pragma once
/// \file Bench_Systems.hpp
/// The systems of the paper's section III, from the deck generators: N
/// identical unit bodies (mass 1, principal moments 1, length 1) with
/// randomly oriented revolute joints, at random joint angles (+-0.3 rad) and
/// speeds (+-`speed` rad/s). A Chain is the
/// Fig. 4 chain; a Star hangs bodies 2..N on body 1 (section III.C); a Tree
/// is a complete k-ary tree numbered breadth first.
#include <string>

#include "Decks_Deck.hpp"

namespace catena::bench {

inline decks::Deck generatedSystem(const std::string& kind, int n, int branching = 2, double speed = 0.5)
{
  const std::string xml = R"X(<ParameterList name="Catena"><ParameterList name="Model"><ParameterList name="Generators">
    <ParameterList name="system">
      <Parameter name="Kind" type="string" value=")X" + kind + R"X("/>
      <Parameter name="Bodies" type="int" value=")X" + std::to_string(n) + R"X("/>
      <Parameter name="Branching" type="int" value=")X" + std::to_string(branching) + R"X("/>
      <Parameter name="Axis Pattern" type="string" value="Random"/>
      <Parameter name="Initial Position" type="Array(double)" value="{0.3}"/>
      <Parameter name="Initial Position Pattern" type="string" value="Random"/>
      <Parameter name="Initial Velocity" type="Array(double)" value="{)X" + std::to_string(speed) + R"X(}"/>
      <Parameter name="Initial Velocity Pattern" type="string" value="Random"/>
    </ParameterList></ParameterList></ParameterList></ParameterList>)X";
  return decks::parseDeck(xml, kind + "-" + std::to_string(n));
}

/// The paper's Fig. 4 chain.
inline decks::Deck fig4Chain(int n, double speed = 0.5) { return generatedSystem("Chain", n, 2, speed); }

/// Trajectories start from rest at the random angles and fall under gravity:
/// with random speeds a chain of 2048 bodies moves so fast that RK4 at 1e-3 s
/// diverges within 0.1 s.
constexpr double kReleasedFromRest = 0.0;

}  // namespace catena::bench
