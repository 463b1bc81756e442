# Spatial algebra: 6x6 shift operator, rotations. Header-only, Eigen only.
add_library(catena_spatial INTERFACE)
target_include_directories(catena_spatial INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(catena_spatial INTERFACE Eigen3::Eigen)

if(CATENA_BUILD_TESTS)
  add_executable(spatial_test test/Spatial_test.cpp)
  target_link_libraries(spatial_test PRIVATE catena_spatial GTest::gtest_main)
  gtest_discover_tests(spatial_test PROPERTIES LABELS unit)
endif()
