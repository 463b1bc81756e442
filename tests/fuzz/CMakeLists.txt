# The deck reader under fuzzing (docs/reliability.md).
#
# catena-fuzz-deck (CATENA_FUZZ=ON, clang++ only): a libFuzzer target over
# Fuzz_Deck.cpp; scripts/run-fuzz.sh builds it in build-fuzz and runs it. It
# needs catena_decks and the packages below it, nothing of Tpetra.
#
# fuzz_deck_replay (every build with tests): the same entry point under an
# ordinary main, run by CTest on the seed decks and on regressions/ (inputs
# that once crashed the reader, fixed since).
file(GLOB catena_fuzz_seeds ${PROJECT_SOURCE_DIR}/input-decks/*.xml)

if(CATENA_BUILD_TESTS)
  add_executable(fuzz_deck_replay Fuzz_Deck.cpp Fuzz_Replay.cpp)
  target_link_libraries(fuzz_deck_replay PRIVATE catena_decks catena_teuchos)
  file(GLOB catena_fuzz_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*)
  add_test(NAME fuzz_deck_replay COMMAND fuzz_deck_replay ${catena_fuzz_seeds} ${catena_fuzz_regressions})
  set_tests_properties(fuzz_deck_replay PROPERTIES LABELS "unit" TIMEOUT 120)
  catena_sanitize_tests()
endif()

if(CATENA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CATENA_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ (scripts/run-fuzz.sh)")
  endif()
  add_executable(catena-fuzz-deck Fuzz_Deck.cpp)
  target_link_libraries(catena-fuzz-deck PRIVATE catena_decks catena_teuchos)
  target_link_options(catena-fuzz-deck PRIVATE -fsanitize=fuzzer)
  # the seed corpus: every example deck, copied here when CMake runs
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/seed-corpus)
  file(COPY ${catena_fuzz_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/seed-corpus)
endif()
