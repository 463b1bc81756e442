# Input decks: Teuchos ParameterList XML -> Model, initial state, run options.
# Teuchos is seen here and nowhere below.
add_library(catena_decks
  src/Decks_Validation.cpp
  src/Decks_Text.cpp
  src/Decks_ModelSection.cpp
  src/Decks_Generators.cpp
  src/Decks_Deck.cpp
  src/Decks_Compare.cpp
  src/Decks_Urdf.cpp)
catena_package_target(catena_decks decks PRIVATE_HEADERS Decks_Sections.hpp)
# Decks_Validation.hpp and Decks_Deck.hpp name Teuchos types: public
target_link_libraries(catena_decks PUBLIC catena_dynamics catena_teuchos)
# URDF robots (Model/Import, catena import) through Debian's liburdfdom-dev;
# without it a deck that imports a URDF says so. Linked by file, privately.
find_package(urdfdom QUIET)
if(urdfdom_FOUND)
  target_compile_definitions(catena_decks PRIVATE CATENA_HAVE_URDFDOM)
  target_include_directories(catena_decks SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  # imported targets (console_bridge) by their files: a static Catena's
  # exported link interface must not name targets its consumers lack
  set(catena_urdf_libraries)
  foreach(lib ${urdfdom_LIBRARIES})
    if(TARGET ${lib})
      get_target_property(configs ${lib} IMPORTED_CONFIGURATIONS)
      if(configs)
        list(GET configs 0 config)
        string(TOUPPER ${config} config)
        get_target_property(lib ${lib} IMPORTED_LOCATION_${config})
      else()
        get_target_property(lib ${lib} IMPORTED_LOCATION)
      endif()
    endif()
    list(APPEND catena_urdf_libraries ${lib})
  endforeach()
  target_link_libraries(catena_decks PRIVATE ${catena_urdf_libraries})
else()
  message(STATUS "liburdfdom not found: no URDF import (Debian: liburdfdom-dev)")
endif()

if(CATENA_BUILD_TESTS)
  add_executable(decks_test test/Decks_Deck_test.cpp test/Decks_Compare_test.cpp)
  target_link_libraries(decks_test PRIVATE catena_decks catena_teuchos GTest::gtest_main)
  gtest_discover_tests(decks_test PROPERTIES LABELS unit)
  catena_sanitize_tests(GTEST decks_test)
endif()
