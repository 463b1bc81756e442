# Deck-driven regression tests and the shared test support library.
add_library(catena_test_support STATIC support/Support_RandomModel.cpp)
target_include_directories(catena_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(catena_test_support PUBLIC catena_model)
