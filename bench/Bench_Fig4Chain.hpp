#pragma once
/// \file Bench_Fig4Chain.hpp
/// The paper's Fig. 4 chain: N identical unit bodies with randomly oriented
/// revolute joints, at a random state.
#include <string>

#include "Decks_Deck.hpp"

namespace catena::bench {

inline decks::Deck fig4Chain(int n)
{
  const std::string xml = R"X(<ParameterList name="Catena"><ParameterList name="Model"><ParameterList name="Generators">
    <ParameterList name="chain">
      <Parameter name="Kind" type="string" value="Chain"/>
      <Parameter name="Bodies" type="int" value=")X" + std::to_string(n) + R"X("/>
      <Parameter name="Axis Pattern" type="string" value="Random"/>
      <Parameter name="Initial Position" type="Array(double)" value="{0.3}"/>
      <Parameter name="Initial Position Pattern" type="string" value="Random"/>
      <Parameter name="Initial Velocity" type="Array(double)" value="{0.5}"/>
      <Parameter name="Initial Velocity Pattern" type="string" value="Random"/>
    </ParameterList></ParameterList></ParameterList></ParameterList>)X";
  return decks::parseDeck(xml, "fig4-chain");
}

}  // namespace catena::bench
