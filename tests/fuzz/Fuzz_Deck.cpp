// libFuzzer target: the deck reader and its validation (XML text in, a Deck
// or a DeckError out). Built with -DCATENA_FUZZ=ON and clang++
// (scripts/run-fuzz.sh, docs/reliability.md). An error is a correct answer
// to a bad deck; a crash, a sanitizer report, a hang (-timeout) or unbounded
// memory (-rss_limit_mb) is a finding.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "Decks_Deck.hpp"
#include "Decks_Validation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const catena::decks::Deck deck = catena::decks::parseDeck(text, "fuzz.xml");
    (void)deck;
  } catch (const catena::decks::DeckError&) {
    // a bad deck, reported: the expected outcome for most inputs
  } catch (const std::exception&) {
    // an error from below the reader (Teuchos, the model): still an error out
  }
  return 0;
}
